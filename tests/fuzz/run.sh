#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan, fuzzer coverage on the project's own
# code) and runs each for SECONDS (default 60) from a seed corpus of ../shared/data.
# A finding stops the run with libFuzzer's report and the crashing input in build-fuzz/.
set -euo pipefail
seconds=${1:-60}
cd "$(dirname "$0")/../.."
root=$(pwd)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBSR_BUILD_FUZZERS=ON -DBSR_BUILD_TESTS=OFF -DBSR_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer" \
  -DCMAKE_C_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target fuzz_nrrd fuzz_vtk_legacy
data=$root/../shared/data
mkdir -p build-fuzz/corpus/nrrd build-fuzz/corpus/vtk
for f in "$data"/nrrd/*.nrrd "$data"/nrrd/*.nhdr "$data"/frog/*.nrrd; do
  [ -f "$f" ] && cp "$f" build-fuzz/corpus/nrrd/
done
[ -f "$data/iron_protein_legacy.vtk" ] && cp "$data/iron_protein_legacy.vtk" build-fuzz/corpus/vtk/
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n12345678' \
  > build-fuzz/corpus/nrrd/tiny.nrrd
cd build-fuzz
export ASAN_OPTIONS=detect_leaks=0  # VTK's and Teem's global state
./bin/fuzz_nrrd -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 corpus/nrrd
./bin/fuzz_vtk_legacy -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 corpus/vtk
echo "fuzz: no findings in ${seconds}s per target"
