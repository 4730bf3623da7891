// Measures how long headless Chromium takes to draw an lvstab report (docs/report.md, "How
// fast it draws"). One browser is launched; the report is opened RUNS + 1 times, each time in a
// fresh browser context (empty cache, cache disabled through the DevTools protocol). The first
// load is the cold one (the browser has just started: its first renderer, first compilation of
// plotly.js) and is reported on its own; the median and the maximum are those of the RUNS warm
// loads that follow.
//
// The time of a load is read in the page: from navigation start (performance's time origin) to
// the moment every figure's Plotly.newPlot promise has resolved (window.lvstabRenderMs, set by
// the report's script), so the driver's own latency is not in it. The report's script also marks
// each phase (performance.mark: `lvstab:library` when plotly.js has been evaluated,
// `lvstab:data` when the embedded JSON has been parsed, `lvstab:figure:<id>` after each figure);
// the per-phase medians are printed too. With --cpu the main thread's CPU time of each load is
// read from a Chromium trace (category `toplevel`), a figure that depends less on what else
// runs on the machine than the wall time does.
//
// With BASELINE.html (e.g. the same report written by another version of lvstab) both are
// measured in the same run, their loads alternating, and the ratios of the medians printed.
//
//   node bench/report_render.mjs CHROMIUM REPORT.html [BASELINE.html] [--runs N] [--cpu] [--json FILE]
//
// Prints a human summary on stdout (and, with --json, the numbers as one JSON document).
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import fs from 'node:fs';
import os from 'node:os';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../third_party/npm/package.json'));
const { chromium } = require('playwright-core');

const kDefaultRuns = 10;
const kLoadTimeoutMs = 120000;

function parseArgs(argv) {
  const args = { runs: kDefaultRuns, cpu: false, json: null, positional: [] };
  for (let k = 0; k < argv.length; k += 1) {
    const a = argv[k];
    if (a === '--runs') args.runs = Number(argv[++k]);
    else if (a === '--cpu') args.cpu = true;
    else if (a === '--json') args.json = argv[++k];
    else args.positional.push(a);
  }
  if (![2, 3].includes(args.positional.length) || !Number.isInteger(args.runs) || args.runs < 1) {
    console.error('usage: node bench/report_render.mjs CHROMIUM REPORT.html [BASELINE.html] [--runs N >= 1] [--cpu] [--json FILE]');
    process.exit(2);
  }
  return args;
}

const median = (values) => {
  const s = [...values].sort((a, b) => a - b);
  const m = Math.floor(s.length / 2);
  return s.length % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
};

/// Main-thread CPU time (ms) of the renderers in a Chromium trace: the thread durations of
/// their top-level tasks (a task nested in another is counted in it).
function mainThreadCpuMs(traceFile) {
  const trace = JSON.parse(fs.readFileSync(traceFile, 'utf8'));
  const events = trace.traceEvents ?? trace;
  const mains = new Set(events.filter((e) => e.name === 'thread_name' && e.args?.name === 'CrRendererMain')
    .map((e) => `${e.pid}:${e.tid}`));
  const tasks = events.filter((e) => e.ph === 'X' && e.name === 'ThreadControllerImpl::RunTask' &&
                                     e.tdur !== undefined && mains.has(`${e.pid}:${e.tid}`))
    .sort((a, b) => a.ts - b.ts);
  const openUntil = new Map();  // thread -> end of the outermost task running on it
  let us = 0;
  for (const e of tasks) {
    const thread = `${e.pid}:${e.tid}`;
    if (e.ts < (openUntil.get(thread) ?? -Infinity)) continue;
    openUntil.set(thread, e.ts + e.dur);
    us += e.tdur;
  }
  return us / 1000;
}

/// One load of the report in a fresh context: the in-page times (ms from navigation start).
async function loadOnce(browser, url, cpu, traceFile) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  await cdp.send('Network.setCacheDisabled', { cacheDisabled: true });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  if (cpu) await browser.startTracing(page, { path: traceFile, categories: ['toplevel'] });
  await page.goto(url, { waitUntil: 'load', timeout: kLoadTimeoutMs });
  await page.waitForFunction(() => window.lvstabRendered === true, null,
                             { timeout: kLoadTimeoutMs, polling: 20 });
  if (cpu) await browser.stopTracing();
  const times = await page.evaluate(() => {
    const marks = performance.getEntriesByType('mark').filter((m) => m.name.startsWith('lvstab:'));
    return { render_ms: window.lvstabRenderMs,
             marks: Object.fromEntries(marks.map((m) => [m.name, m.startTime])) };
  });
  await context.close();
  if (errors.length) throw new Error(`page error: ${errors.join('; ')}`);
  if (typeof times.render_ms !== 'number') {
    throw new Error('the report does not set window.lvstabRenderMs (written by an older lvstab?)');
  }
  if (cpu) times.cpu_ms = mainThreadCpuMs(traceFile);
  return times;
}

/// Phases of a load from its marks: library, data, each figure (ms each).
function phases(times) {
  const m = times.marks;
  const out = { library_ms: m['lvstab:library'], data_ms: m['lvstab:data'] - m['lvstab:library'] };
  let previous = m['lvstab:data'];
  for (const [name, t] of Object.entries(m)) {
    if (!name.startsWith('lvstab:figure:')) continue;
    out[name.slice('lvstab:'.length)] = t - previous;
    previous = t;
  }
  return out;
}

/// The summary of one report's loads: the first (cold) and the others (warm).
function summarize(htmlPath, loads, launchMs, cpu) {
  const cold = loads[0];
  const warm = loads.slice(1);
  const renders = warm.map((l) => l.render_ms);
  const warmPhases = warm.map(phases);
  const phaseMedians = Object.fromEntries(Object.keys(warmPhases[0])
    .map((k) => [k, median(warmPhases.map((p) => p[k]))]));
  const result = {
    report: htmlPath,
    bytes: fs.statSync(htmlPath).size,
    runs: warm.length,
    launch_ms: launchMs,
    cold_render_ms: cold.render_ms,
    median_render_ms: median(renders),
    max_render_ms: Math.max(...renders),
    min_render_ms: Math.min(...renders),
    render_ms: renders,
    phase_median_ms: phaseMedians,
  };
  if (cpu) {
    result.cold_cpu_ms = cold.cpu_ms;
    result.median_cpu_ms = median(warm.map((l) => l.cpu_ms));
    result.max_cpu_ms = Math.max(...warm.map((l) => l.cpu_ms));
  }
  return result;
}

function print(result, cpu, first) {
  const f0 = (v) => v.toFixed(0);
  console.log(`report ${result.report}: ${(result.bytes / 1e6).toFixed(2)} MB`);
  console.log(`  ${first ? 'cold first load' : 'first load (after the cold one)'}: drawn ${f0(result.cold_render_ms)} ms after navigation start` +
              (cpu ? ` (main thread CPU ${f0(result.cold_cpu_ms)} ms)` : ''));
  console.log(`  ${result.runs} warm loads (fresh context, cache off): median ${f0(result.median_render_ms)} ms, ` +
              `max ${f0(result.max_render_ms)} ms, min ${f0(result.min_render_ms)} ms` +
              (cpu ? `; main thread CPU median ${f0(result.median_cpu_ms)} ms, max ${f0(result.max_cpu_ms)} ms` : ''));
  console.log(`  all: ${result.render_ms.map(f0).join(' ')}`);
  console.log('  median per phase (ms): ' +
              Object.entries(result.phase_median_ms).map(([k, v]) => `${k} ${f0(v)}`).join(', '));
}

const args = parseArgs(process.argv.slice(2));
const [browserPath, ...reports] = args.positional;
const traceFile = path.join(os.tmpdir(), `lvstab-report-render-${process.pid}.json`);

const launchStart = Date.now();
const browser = await chromium.launch({
  executablePath: browserPath,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const launchMs = Date.now() - launchStart;
// The reports' loads alternate (report, baseline, report, ...), so that a change of the
// machine's load during the run affects both alike; the report's first load is the cold one.
const loads = reports.map(() => []);
try {
  for (let k = 0; k <= args.runs; k += 1) {
    for (let r = 0; r < reports.length; r += 1) {
      const url = pathToFileURL(path.resolve(reports[r])).href;
      loads[r].push(await loadOnce(browser, url, args.cpu, traceFile));
    }
  }
} finally {
  await browser.close();
  fs.rmSync(traceFile, { force: true });
}
const results = reports.map((r, k) => summarize(r, loads[k], launchMs, args.cpu));
console.log(`load average ${os.loadavg().map((v) => v.toFixed(2)).join(', ')}; browser launch ${launchMs} ms`);
results.forEach((r, k) => print(r, args.cpu, k === 0));
const out = { load_average: os.loadavg(), report: results[0] };
if (results.length > 1) {
  out.baseline = results[1];
  out.median_render_ratio = results[0].median_render_ms / results[1].median_render_ms;
  console.log(`report / baseline: median render time ${out.median_render_ratio.toFixed(3)}` +
              (args.cpu ? `, median main thread CPU ${(results[0].median_cpu_ms / results[1].median_cpu_ms).toFixed(3)}` : ''));
  if (args.cpu) out.median_cpu_ratio = results[0].median_cpu_ms / results[1].median_cpu_ms;
}
if (args.json) fs.writeFileSync(args.json, `${JSON.stringify(out, null, 2)}\n`);
