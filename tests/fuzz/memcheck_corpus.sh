#!/usr/bin/env bash
# Runs every volume input of the fuzz corpora through the loader harness under valgrind
# memcheck: no uninitialised byte may reach a volume, no invalid access may happen inside a
# library ASan cannot see (MetaIO, VTK's readers), and nothing may be printed raw. Uses the
# corpora tests/fuzz/run.sh grew (build-fuzz/corpus/) where they exist, else the seeds in
# tests/fuzz/corpus/. Each input gets a folder of its own, with copies of itself as a.raw,
# b.raw and slice001.raw beside it, as the fuzz targets write them. Not part of CI.
#   tests/fuzz/memcheck_corpus.sh [HARNESS]   (default build/bin/bsr_load_harness)
set -euo pipefail
cd "$(dirname "$0")/../.."
harness=$(realpath "${1:-build/bin/bsr_load_harness}")
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for spec in fuzz_nrrd:input.seg.nrrd fuzz_nhdr:input.nhdr fuzz_vtk_legacy:input.vtk \
            fuzz_nifti:input.nii fuzz_nifti_gz:input.nii.gz fuzz_metaimage:input.mha \
            fuzz_vti:input.vti; do
  t=${spec%%:*} name=${spec#*:}
  src="$root/build-fuzz/corpus/$t"
  [ -d "$src" ] || src="$root/tests/fuzz/corpus/$t"
  i=0
  for f in "$src"/*; do
    d="$work/$t/$i"
    mkdir -p "$d"
    for n in "$name" a.raw b.raw slice001.raw; do cp "$f" "$d/$n"; done
    i=$((i + 1))
  done
  valgrind -q --error-limit=no --error-exitcode=9 "$harness" "$work/$t"/*/"$name" \
    >"$work/$t.out" 2>"$work/$t.err" || true
  errors=$(grep -c 'uninitialised\|Invalid' "$work/$t.err" || true)
  raw=$(grep -vc '^==' "$work/$t.err" || true)
  echo "memcheck: $t: $i inputs, $(grep -c '^ok' "$work/$t.out" || true) loaded," \
       "$errors memcheck errors, $raw lines printed raw"
  if [ "$errors" != 0 ] || [ "$raw" != 0 ]; then
    sed -n 1,40p "$work/$t.err"
    status=1
  fi
done
exit $status
