#!/usr/bin/env bash
# Regenerates the shipped JSON Schema of the model file from the tables the reader uses:
#   scripts/update-schema.sh [path/to/lvstab]      (default: build/lvstab)
# The CTest `schema` (tests/io/schema_test.py) fails while the shipped copy is stale.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
lvstab="${1:-$root/build/lvstab}"
"$lvstab" schema --output "$root/schema/lvstab-model.schema.json"
