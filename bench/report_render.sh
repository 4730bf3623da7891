#!/usr/bin/env bash
# How fast headless Chromium draws the report of the default example (docs/report.md, "How
# fast it draws"): writes it with the built lvstab and opens it RUNS times (default 10) in one
# running browser, each time in a fresh context with the cache off (bench/report_render.mjs);
# prints the cold first load, the median and the maximum of the others, the main thread's CPU
# time and the median time of each phase (plotly.js evaluated, data parsed, each figure).
#   bench/report_render.sh [LVSTAB_BINARY [RUNS [MODEL]]]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
lvstab="${1:-$root/build/lvstab}"
runs="${2:-10}"
model="${3:-$root/examples/stage1_60s.yaml}"
chromium="$(command -v chromium || true)"
if [ -z "$chromium" ] || ! command -v node >/dev/null 2>&1 ||
   [ ! -d "$root/third_party/npm/node_modules/playwright-core" ]; then
  echo "report_render: headless Chromium, Node.js or playwright-core is not installed" >&2
  echo "(run scripts/install-report-deps.sh)" >&2
  exit 1
fi
out="$(dirname "$lvstab")/report_render"
mkdir -p "$out"
name="$(basename "$model" .yaml)"
"$lvstab" report "$model" --output "$out/$name.html" >/dev/null
echo "uptime: $(uptime)"
node "$root/bench/report_render.mjs" "$chromium" "$out/$name.html" --runs "$runs" --cpu \
  --json "$out/$name.render.json"
