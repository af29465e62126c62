#!/usr/bin/env bash
# clang-format (check only) and clang-tidy over the project's sources, with the checked-in
# .clang-format and .clang-tidy. Needs a configured build/ (compile_commands.json).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp')
clang-format --dry-run --Werror "${sources[@]}"
mapfile -t units < <(git ls-files 'bsr_core/src/*.cpp' 'vtk_bridge/src/*.cpp' 'vtk_bridge/vtkext/*.cxx' \
  'app/src/*.cpp' 'app/src/model/*.cpp' 'app/src/render/*.cpp' 'app/src/gui/*.cpp' 'tracking/src/*.cpp')
clang-tidy -p build --quiet --warnings-as-errors='*' "${units[@]}"
echo "lint: clean"
