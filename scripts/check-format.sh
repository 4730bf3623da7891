#!/usr/bin/env bash
# Fails when a C++ source of the project is not formatted as .clang-format says.
# Fix with: scripts/check-format.sh --fix
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.h' '*.cpp' 2>/dev/null || find include src apps tests bench -name '*.h' -o -name '*.cpp')
if [ ${#files[@]} -eq 0 ]; then echo "check-format: no files"; exit 0; fi
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
clang-format --dry-run --Werror "${files[@]}"
echo "check-format: ${#files[@]} files formatted"
