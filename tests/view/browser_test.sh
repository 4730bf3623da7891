#!/usr/bin/env bash
# CTest `report_browser`: the reports of the default POGO example, of the Greensite vehicle
# at 70 s, of a Greensite sweep, of the scheduled POGO example's sweep and of the default
# example's dispersion, opened in headless Chromium and checked against their
# JSON (tests/view/browser_check.mjs). Skipped (exit 77) only when the browser or Node.js
# cannot be found; scripts/install-report-deps.sh installs both.
#   browser_test.sh LVSTAB_BINARY SOURCE_DIR OUTPUT_DIR
set -euo pipefail
lvstab="$1"; src="$2"; out="$3"
chromium="$(command -v chromium || true)"
if [ -z "$chromium" ] || ! command -v node >/dev/null 2>&1 ||
   [ ! -d "$src/third_party/npm/node_modules/playwright-core" ]; then
  echo "SKIPPED: headless Chromium, Node.js or playwright-core is not installed"
  echo "(run scripts/install-report-deps.sh, which make test runs first)"
  exit 77
fi
mkdir -p "$out"
"$lvstab" report "$src/examples/stage1_60s.yaml" --output "$out/stage1_60s.html" \
  --json "$out/stage1_60s.json"
"$lvstab" report "$src/examples/greensite_lv.yaml" --time 70 --output "$out/greensite_70s.html" \
  --json "$out/greensite_70s.json"
"$lvstab" report "$src/examples/greensite_lv.yaml" --sweep 0:5:150 \
  --output "$out/greensite_sweep.html" --json "$out/greensite_sweep.json"
"$lvstab" report "$src/examples/stage1_pogo_sweep.yaml" --sweep 0:2:150 \
  --output "$out/pogo_sweep.html" --json "$out/pogo_sweep.json"
# The same sweep through `lvstab pogo`: its coalescence events are the stars to be drawn.
"$lvstab" pogo "$src/examples/stage1_pogo_sweep.yaml" --sweep 0:2:150 \
  --json "$out/pogo_sweep_analysis.json" >/dev/null
"$lvstab" report "$src/examples/stage1_60s.yaml" --samples 24 --seed 1 \
  --dispersions "$src/examples/stage1_60s_dispersions.yaml" \
  --output "$out/dispersion.html" --json "$out/dispersion.json"
# Each report has the figures it is there for (the check below draws every figure of the JSON).
node -e '
const fs = require("fs");
const need = {
  stage1_60s: ["pogo-det-map", "pogo-root-map", "pogo-impedance-41", "pogo-margins"],
  greensite_70s: ["flight-bode", "flight-nichols"],
  greensite_sweep: ["flight-sweep-margins", "flight-sweep-poles"],
  pogo_sweep: ["pogo-sweep-frequency", "pogo-sweep-damping", "pogo-sweep-margins"],
  dispersion: ["dispersion-damping-1", "dispersion-min-damping", "dispersion-gain-margin-2",
    "pogo-margins"],
};
const problems = [];
for (const [name, ids] of Object.entries(need)) {
  const r = JSON.parse(fs.readFileSync(`${process.argv[1]}/${name}.json`, "utf8"));
  const have = new Set(r.sections.flatMap((s) => s.figures.map((f) => f.id)));
  for (const id of ids) if (!have.has(id)) problems.push(`${name}: no figure ${id}`);
}
if (problems.length) { console.error(problems.join("\n")); process.exit(1); }
' "$out"
node "$src/tests/view/browser_check.mjs" "$chromium" \
  "$out/stage1_60s.html" "$out/stage1_60s.json" "$out/stage1_60s" \
  "$out/greensite_70s.html" "$out/greensite_70s.json" "$out/greensite_70s" \
  "$out/greensite_sweep.html" "$out/greensite_sweep.json" "$out/greensite_sweep" \
  "$out/pogo_sweep.html" "$out/pogo_sweep.json" "$out/pogo_sweep" \
  "$out/dispersion.html" "$out/dispersion.json" "$out/dispersion" |
  tee "$out/browser_check.jsonl"
# The scheduled example's feed mode crosses a structure mode (near 88.6 s): the frequency
# figure draws one coalescence star per event of `lvstab pogo --sweep --json`, at its closest
# time (the drawn points are the report JSON's, checked above).
node -e '
const fs = require("fs");
const [analysisPath, reportPath, drawnPath] = process.argv.slice(1);
const events = JSON.parse(fs.readFileSync(analysisPath, "utf8")).coalescences;
const report = JSON.parse(fs.readFileSync(reportPath, "utf8"));
const drawn = JSON.parse(fs.readFileSync(drawnPath, "utf8"))["pogo-sweep-frequency"];
const name = "coalescence (closest approach)";
const fig = report.sections.flatMap((s) => s.figures).find((f) => f.id === "pogo-sweep-frequency");
const trace = fig.traces.find((t) => t.name === name);
const star = (drawn || []).find((t) => t.name === name);
const problems = [];
if (events.length === 0) problems.push("pogo sweep: no coalescence event in the analysis");
if (!trace) problems.push("pogo sweep: no coalescence trace in the report JSON");
else if (JSON.stringify(trace.x) !== JSON.stringify(events.map((e) => e.closest_time_s)))
  problems.push(`pogo sweep: stars at ${trace.x}, events closest at ${events.map((e) => e.closest_time_s)}`);
if (!star) problems.push("pogo sweep: no coalescence trace drawn");
else if (star.points !== events.length)
  problems.push(`pogo sweep: ${star.points} coalescence stars drawn, ${events.length} events`);
if (problems.length) { console.error(problems.join("\n")); process.exit(1); }
console.log(`pogo sweep: ${star.points} coalescence star(s) drawn at ${trace.x.join(", ")} s`);
' "$out/pogo_sweep_analysis.json" "$out/pogo_sweep.json" "$out/pogo_sweep-drawn.json"
# The default example's report is under 5 MB. (Its drawing time is printed above as render_ms;
# speed is measured, not asserted, in a test: see docs/report.md.)
node -e '
const lines = require("fs").readFileSync(process.argv[1], "utf8").trim().split("\n");
const r = JSON.parse(lines[0]);
const problems = [];
if (r.bytes >= 5e6) problems.push(`default report is ${r.bytes} bytes (limit 5 MB)`);
if (problems.length) { console.error(problems.join("\n")); process.exit(1); }
' "$out/browser_check.jsonl"
