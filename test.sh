#!/usr/bin/env bash
# Every test: installs what is missing, builds the release and the sanitizer presets, runs
# the whole CTest suite on the release build and the `core` and `io` labels under ASan + UBSan.
# Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/deps.sh
bash scripts/build.sh release
run_ctest() {
  # Rendering tests need an X display; xvfb-run provides one where none is set.
  if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then
    xvfb-run -a -s "-screen 0 1280x1024x24" ctest "$@"
  else
    ctest "$@"
  fi
}
run_ctest --preset release
bash scripts/build.sh asan
run_ctest --preset asan
