// Opens lvstab reports in headless Chromium (Debian `chromium`, driven by the pinned
// playwright-core of third_party/npm) and checks each one against the report's JSON:
// no console error, no page error, no network request, every figure present with the
// expected number of traces and, in each trace, the same number of points as the JSON and
// the same x, y (and z) values.
// Takes a screenshot of the page's top (SHOT_PREFIX.png), of the start of each section
// (SHOT_PREFIX-section-K.png) and of every figure (SHOT_PREFIX-<figure id>.png), writes the
// name and number of points of every drawn trace (SHOT_PREFIX-drawn.json), and measures the
// time from navigation start to the last plot drawn (render_ms: the report's
// window.lvstabRenderMs; the first report's includes the browser's cold start, see
// bench/report_render.mjs for the measurement).
//
//   node browser_check.mjs CHROMIUM REPORT.html REPORT.json SHOT_PREFIX [...]
// (triples after the browser path). Prints one JSON line per report; exit 1 on a failure.
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import fs from 'node:fs';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../../third_party/npm/package.json'));
const { chromium } = require('playwright-core');

const [browserPath, ...rest] = process.argv.slice(2);
if (!browserPath || rest.length === 0 || rest.length % 3 !== 0) {
  console.error('usage: node browser_check.mjs CHROMIUM (REPORT.html REPORT.json SHOT_PREFIX)...');
  process.exit(2);
}

const pointCount = (trace) => {
  if (trace.z !== undefined) return trace.z.length * (trace.z[0] ? trace.z[0].length : 0);
  return trace.x ? trace.x.length : 0;
};

async function checkReport(browser, htmlPath, jsonPath, shotPath) {
  const expected = JSON.parse(fs.readFileSync(jsonPath, 'utf8'));
  const problems = [];
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  const pageUrl = pathToFileURL(path.resolve(htmlPath)).href;
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url === pageUrl) return route.continue();
    problems.push(`network request: ${url}`);
    return route.abort();
  });
  await page.goto(pageUrl, { waitUntil: 'load' });
  await page.waitForFunction(() => window.lvstabRendered === true, null, { timeout: 30000 });
  const renderMs = await page.evaluate(() => window.lvstabRenderMs);
  const figures = expected.sections.flatMap((s) => s.figures);
  // What plotly holds for each trace: its number of points and its x, y, z arrays.
  const drawn = await page.evaluate((ids) => ids.map((id) => {
    const gd = document.getElementById(id);
    if (!gd || !gd.data) return null;
    return gd.data.map((t) => ({
      name: t.name ?? null,
      points: t.z !== undefined ? t.z.length * (t.z[0] ? t.z[0].length : 0) : (t.x ? t.x.length : 0),
      values: JSON.stringify([t.x ?? null, t.y ?? null, t.z ?? null]),
    }));
  }), figures.map((f) => f.id));
  // What was drawn, figure by figure (SHOT_PREFIX-drawn.json): each trace's name and points.
  fs.writeFileSync(`${shotPath}-drawn.json`, JSON.stringify(Object.fromEntries(figures.map((f, k) => [
    f.id, drawn[k] === null ? null : drawn[k].map((t) => ({ name: t.name, points: t.points }))]))));
  let valuesChecked = 0;
  figures.forEach((f, k) => {
    const got = drawn[k];
    if (got === null) { problems.push(`figure ${f.id} missing`); return; }
    if (got.length !== f.traces.length) {
      problems.push(`figure ${f.id}: ${got.length} traces drawn, ${f.traces.length} in the JSON`);
      return;
    }
    f.traces.forEach((t, i) => {
      if (got[i].points !== pointCount(t)) {
        problems.push(`figure ${f.id} trace ${i} (${t.name}): ${got[i].points} points drawn, ${pointCount(t)} in the JSON`);
      }
      // The drawn points are the JSON's: the same x, y (and z) values, in the same order.
      if (got[i].values !== JSON.stringify([t.x ?? null, t.y ?? null, t.z ?? null])) {
        problems.push(`figure ${f.id} trace ${i} (${t.name}): the drawn values differ from the JSON's`);
      }
      valuesChecked += 1;
    });
  });
  await page.screenshot({ path: `${shotPath}.png`, fullPage: false });
  // The start of each section (its title, text and first tables): SHOT_PREFIX-section-K.png.
  const heads = await page.$$('h2');
  for (let k = 0; k < heads.length; k += 1) {
    const y = await heads[k].evaluate((e) => e.getBoundingClientRect().top + window.scrollY);
    await page.screenshot({ path: `${shotPath}-section-${k + 1}.png`, fullPage: true,
                            clip: { x: 0, y: Math.max(0, y - 10), width: 1280, height: 600 } });
  }
  for (const f of figures) {
    const box = await page.$(`#${f.id}`);
    if (box) await box.screenshot({ path: `${shotPath}-${f.id}.png` });
  }
  await context.close();
  const bytes = fs.statSync(htmlPath).size;
  return { report: htmlPath, figures: figures.length, traces_checked: valuesChecked, bytes,
           render_ms: renderMs, problems };
}

const browser = await chromium.launch({
  executablePath: browserPath,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
let failed = false;
try {
  for (let k = 0; k < rest.length; k += 3) {
    const result = await checkReport(browser, rest[k], rest[k + 1], rest[k + 2]);
    console.log(JSON.stringify(result));
    if (result.problems.length > 0 || result.figures === 0) failed = true;
  }
} finally {
  await browser.close();
}
process.exit(failed ? 1 : 0);
