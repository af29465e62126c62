#!/bin/sh
# --screenshot of a small anisotropic label map, taken at once after the window opens:
#   screenshot_small_label_map.sh BSR_VIEWER PNG_CHECK OUT_DIR [CHECK_ARGS...]
# A pane's render window has no size until Qt first shows its widget, and this map's views
# were ready before that: the shot read a 0x0 BSR window ("the window has no pixels") for a
# 128x128x16 ball at 0.5/0.5/5 mm (2026-12-25). The ball is written here, a label-2 shell
# round a label-1 core, and the picture checked as the window's other screenshots are.
set -eu
viewer=$1 check=$2 out=$3
shift 3
command -v python3 >/dev/null || { echo 'skipped: no python3'; exit 77; }
mkdir -p "$out"
python3 - "$out/ball.nrrd" <<'PY'
import sys
n = (128, 128, 16)
body = bytearray(n[0] * n[1] * n[2])
for k in range(n[2]):
    for j in range(n[1]):
        for i in range(n[0]):
            d = ((i - 64) / 64) ** 2 + ((j - 64) / 64) ** 2 + ((k - 8) / 8) ** 2
            body[i + n[0] * (j + n[1] * k)] = 1 if d < 0.5 else (2 if d < 0.8 else 0)
head = ("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 128 128 16\n"
        "space: left-posterior-superior\n"
        "space directions: (0.5,0,0) (0,0.5,0) (0,0,5)\nencoding: raw\n\n")
with open(sys.argv[1], "wb") as f:
    f.write(head.encode() + bytes(body))
PY
rm -f "$out/ball.png"
"$viewer" "$out/ball.nrrd" --screenshot "$out/ball.png"
"$check" "$out/ball.png" --panes 3 "$@"
