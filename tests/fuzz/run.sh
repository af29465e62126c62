#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan, fuzzer coverage on the project's own
# code) and runs each for SECONDS (default 600), JOBS targets at a time (default 2), from a
# copy of its seed corpus in tests/fuzz/corpus/ (tests/fuzz/make_corpus.py writes those).
# A finding stops that target with libFuzzer's report; the input is kept in
# build-fuzz/findings/TARGET/ and the script exits non-zero. Not part of CI: an hour of fuzzing.
#   tests/fuzz/run.sh [SECONDS] [JOBS] [TARGET...]
set -euo pipefail
seconds=${1:-600}
jobs=${2:-2}
shift $(( $# > 2 ? 2 : $# )) || true
cd "$(dirname "$0")/../.."
root=$(pwd)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBSR_BUILD_FUZZERS=ON -DBSR_BUILD_TESTS=OFF -DBSR_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer" \
  -DCMAKE_C_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target fuzzers
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=($(cd tests/fuzz/corpus && ls))
fi
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1  # VTK's and Teem's global state
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
cd build-fuzz
run_one() {
  local t=$1
  rm -rf "corpus/$t" && mkdir -p "corpus/$t" "findings/$t" logs
  cp "$root/tests/fuzz/corpus/$t/"* "corpus/$t/"
  if ./bin/"$t" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 -timeout=20 \
      -artifact_prefix="findings/$t/" "corpus/$t" >"logs/$t.log" 2>&1; then
    echo "fuzz: $t: no finding: $(grep -E '^Done [0-9]+ runs' "logs/$t.log" | tail -1 || true)"
  else
    echo "fuzz: $t: FINDING, see build-fuzz/logs/$t.log and build-fuzz/findings/$t/"
    return 1
  fi
}
status=0
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if ((${#pids[@]} >= jobs)); then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
