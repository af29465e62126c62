#!/usr/bin/env bash
# The main job on the built-in phantom: installs what is missing, builds, then renders the
# phantom with Buffered Surface Rendering to out/bsr.png (and, cut open by a coronal clip
# polygon showing the original intensities, to out/bsr_cut.png) with the stage timings, and
# BSR beside VTK's ray cast and VTK's surfaces on one camera to out/compare.png, each view
# captioned with its frame times. With a display it then opens the viewer's window on the
# phantom; without one the VTK views render under xvfb-run and no window opens.
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/deps.sh
bash scripts/build.sh release
mkdir -p out
clip="--clip=-120,-10,-120:120,-10,-120:-120,-10,120"
./build/bin/bsr-viewer render --phantom --method bsr --size 512x512 --view 30,20 --out out/bsr.png --stats "$@"
./build/bin/bsr-viewer render --phantom --method bsr --size 512x512 --view 30,20 --out out/bsr_cut.png \
  "$clip" --stats "$@"
compare=(./build/bin/bsr-viewer compare --phantom --size 512x512 --view 30,20 "$clip" --out out/compare.png "$@")
if [ -n "${DISPLAY:-}" ]; then
  "${compare[@]}"
  echo "run.sh: opening the viewer on the phantom (close the window to finish)"
  ./build/bin/bsr-viewer --phantom
else
  echo "run.sh: no display, so the three views go to out/compare.png (rendered under xvfb-run)"
  xvfb-run -a -s "-screen 0 1920x1080x24" "${compare[@]}"
fi
