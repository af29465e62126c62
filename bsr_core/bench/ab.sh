#!/bin/bash
# In-process A/B timing of bsr_core: REV's library (A) against the working tree's (B), both
# built into one program and run in alternating rounds, so that a shared machine's drift
# cancels out of the ratio (separate bench runs minutes apart differ by a third here).
#   bsr_core/bench/ab.sh REV [rounds=16] [threads=2] [mode=0: new view, 1: recomposite, 2: clip move]
# BSR_AB_SCENE=cortex or skin picks another scene than the 256^3 head (bench/ab/ab_variant.cpp).
# Needs only g++ with OpenMP and GLM (scripts/deps.sh installs them). Writes under a temporary
# directory, removed on exit.
set -euo pipefail
rev=${1:?usage: bsr_core/bench/ab.sh REV [rounds] [threads]}
rounds=${2:-16}
threads=${3:-2}
mode=${4:-0}
root=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/a"
# The phantom is its own library (phantom/) since 2026-12-22; before, it was bsr_core's.
git -C "$root" archive "$rev" bsr_core $(git -C "$root" ls-tree --name-only "$rev" phantom) |
  tar -x -C "$tmp/a"
objs=()
build() {  # build VARIANT TREE
  local v=$1 tree=$2
  mkdir -p "$tmp/obj_$v" "$tmp/shim_$v/bsr_phantom"
  local sources=("$tree"/bsr_core/src/*.cpp "$root/bsr_core/bench/ab/ab_variant.cpp")
  if [[ -f "$tree/phantom/src/phantom.cpp" ]]; then
    sources+=("$tree/phantom/src/phantom.cpp")
  else  # the old tree's phantom.cpp is among bsr_core's sources; its header was bsr/phantom.hpp
    echo '#include "bsr/phantom.hpp"' > "$tmp/shim_$v/bsr_phantom/phantom.hpp"
  fi
  for f in "${sources[@]}"; do
    local o="$tmp/obj_$v/$(basename "$f" .cpp).o"
    g++ -std=c++20 -O3 -DNDEBUG -fopenmp -Dbsr="bsr_$v" -I"$tree/bsr_core/include" \
        -I"$tree/bsr_core/src" -I"$tree/phantom/include" -I"$tmp/shim_$v" -c "$f" -o "$o" &
    objs+=("$o")
  done
  wait
}
build a "$tmp/a"
build b "$root"
g++ -std=c++20 -O2 "$root/bsr_core/bench/ab/ab_main.cpp" "${objs[@]}" -fopenmp -o "$tmp/ab"
# OpenMP waits as the program's launcher has it wait (bsr_core/launcher/): with the runtime's
# spinning default, two busy processes made the 256^3 phantom's new view 24-28 ms a frame
# against 13.4 passive (two threads, 2026-12-25), a figure no user sees.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
echo "A: $rev   B: working tree   OMP_WAIT_POLICY=$OMP_WAIT_POLICY"
"$tmp/ab" "$rounds" "$threads" "$mode"
