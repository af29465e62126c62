#!/usr/bin/env bash
# The main job on the built-in phantom: installs what is missing, builds, then renders the
# phantom with Buffered Surface Rendering to out/bsr.png (and, cut open by a coronal clip
# polygon showing the original intensities, to out/bsr_cut.png) and prints the stage timings.
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/deps.sh
bash scripts/build.sh release
mkdir -p out
./build/bin/bsr-viewer render --phantom --method bsr --size 512x512 --view 30,20 --out out/bsr.png --stats "$@"
./build/bin/bsr-viewer render --phantom --method bsr --size 512x512 --view 30,20 --out out/bsr_cut.png \
  --clip=-120,-10,-120:120,-10,-120:-120,-10,120 --stats "$@"
