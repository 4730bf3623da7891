#!/usr/bin/env bash
# Runs clang-tidy (configuration in .clang-tidy) over the project's sources, using the
# compile database of the build directory (default: build).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build}"
mapfile -t files < <(git ls-files -- 'src/*.cpp' 'apps/*.cpp')
clang-tidy -p "$build_dir" --quiet --extra-arg=-Wno-unknown-warning-option "${files[@]}"
