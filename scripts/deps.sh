#!/usr/bin/env bash
# Installs the Debian 12 packages bsr-viewer builds and tests with, when any is missing.
# Sourced by run.sh and test.sh so that a fresh machine needs nothing else.
set -euo pipefail

BSR_DEBIAN_PACKAGES=(
  build-essential cmake ninja-build pkg-config git clang-format clang-tidy
  libglm-dev libomp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  libvtk9-dev libvtk9-qt-dev qtbase5-dev libqt5opengl5-dev libteem-dev teem-apps libgdcm-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-contrib-dev libhidapi-dev
  libx11-dev xvfb xauth
  zlib1g-dev libbz2-dev valgrind clang
)

missing=()
for pkg in "${BSR_DEBIAN_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done

if ((${#missing[@]})); then
  echo "deps: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi
