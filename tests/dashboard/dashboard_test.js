#!/usr/bin/env node
'use strict';
// e2e: the web dashboard in a real browser (headless Debian Chromium), against a furrow-server
// with tokens and one local worker running real DEM runs at the mini fidelity.
//  - alice (client token) adds the study's PFC dataset and submits two sweeps: A (gang 0 and
//    10 deg, priority 10, VTK snapshots) and B (five gang angles, after A);
//  - alice's reader token logs in: the studies page lists both, B's progress moves on the page
//    as its runs finish, and B's study page follows its runs live (WatchStudy);
//  - A's plots: every plotted point and error bar equals `furrow results A --format csv` (the
//    CLI, not the dashboard), every reference point equals the dataset file's number at that
//    point, and every caption names the fidelity, seed and model version; the same holds in
//    `furrow report A` (the CLI's standalone file of the same page) opened offline, which also
//    draws each run's history (equal to `furrow history`) and pictures; `furrow export`'s run.html
//    offline draws its history.csv; the CSV download agrees with the CLI; the run page's history
//    equals `furrow history`, the VTK download is the snapshot; compare and queue pages load;
//  - bob's reader token sees none of alice's studies (NOT_FOUND on each page and download, and
//    `furrow report` with it fails), and a token the server does not know cannot log in.
// Writes a PNG of each page to --screenshots DIR (docs/dashboards/ holds the committed ones).
// Usage: dashboard_test.js --build BUILD_DIR [--screenshots DIR] [--keep]
const assert = require('node:assert/strict');
const { spawn, execFileSync } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const readline = require('node:readline');
const { parseArgs } = require('node:util');
const { launch, DASHBOARD } = require('./browser');

const SOURCE = path.resolve(__dirname, '..', '..');
const { values: opt } = parseArgs({ options: { build: { type: 'string' },
  screenshots: { type: 'string' }, keep: { type: 'boolean', default: false } } });
if (!opt.build) { console.error('usage: dashboard_test.js --build BUILD_DIR [--screenshots DIR]'); process.exit(2); }
const BUILD = path.resolve(opt.build);
const CLI = path.join(BUILD, 'client', 'furrow');
const TMP = fs.mkdtempSync(path.join(os.tmpdir(), 'furrow-dashboard-test-'));
const REL = 2e-5;  // the CLI prints 6 significant digits (%.6g)
const TOKENS = {
  alice: 'alice-client-0123456789abcdef', worker: 'worker-token-0123456789abcdef',
  aliceReader: 'alice-reader-0123456789abcdef', bobReader: 'bob-reader-0123456789abcdef',
};
const children = [];
const t0 = Date.now();
const log = (m) => console.log(`[${((Date.now() - t0) / 1000).toFixed(1)} s] ${m}`);

// Starts a process and resolves with the first stdout line matching re (its address).
function start(cmd, args, re, name) {
  return new Promise((resolve, reject) => {
    const p = spawn(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, OMP_NUM_THREADS: '1' } });
    children.push(p);
    const out = fs.createWriteStream(path.join(TMP, `${name}.log`));
    p.stderr.pipe(out);
    const timer = setTimeout(() => reject(new Error(`${name} did not start in 20 s (log ${TMP}/${name}.log)`)), 20000);
    readline.createInterface({ input: p.stdout }).on('line', (line) => {
      out.write(line + '\n');
      const m = re.exec(line);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    p.on('exit', (code) => { clearTimeout(timer); reject(new Error(`${name} exited ${code} (log ${TMP}/${name}.log)`)); });
  });
}

function cli(server, token, ...args) {
  return execFileSync(CLI, args, { env: { ...process.env, FURROW_SERVER: server, FURROW_TOKEN: token },
                                   encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

function parseCsv(text) {
  const rows = [];
  for (const line of text.split('\n')) {
    if (!line || line.startsWith('#')) continue;
    const cells = [];
    let cur = '', q = false;
    for (let i = 0; i < line.length; i++) {
      const c = line[i];
      if (q) { if (c === '"' && line[i + 1] === '"') { cur += '"'; i++; } else if (c === '"') q = false; else cur += c; }
      else if (c === '"') q = true; else if (c === ',') { cells.push(cur); cur = ''; } else cur += c;
    }
    cells.push(cur);
    rows.push(cells);
  }
  const [head, ...body] = rows;
  return body.map((r) => Object.fromEntries(head.map((k, i) => [k, r[i]])));
}

function near(a, b, what) {
  const x = Number(a), y = Number(b);
  assert.ok(Number.isFinite(x) && Number.isFinite(y) && Math.abs(x - y) <= REL * Math.max(1e-12, Math.abs(y)) + 1e-9,
            `${what}: the page has ${a}, the store ${b}`);
}

function studyYaml(name, gangs, seed, priority) {
  return ['spec_version: 1', `name: ${name}`, 'kind: STUDY_KIND_SWEEP', 'soil:', '  preset: sandy_loam',
    'tools:', '  - disc: {}', 'grid:', '  base:', '    tilt_angle_deg: 0', '    depth_m: 0.0375',
    '    speed_m_s: 2.22', `  gang_angle_deg: [${gangs.join(', ')}]`, 'fidelity: FIDELITY_MINI',
    `seed: ${seed}`, `priority: ${priority}`, 'measure:', '  history_every_n_steps: 10', '  snapshots: true', ''].join('\n');
}

async function shot(page, name) {
  if (!opt.screenshots) return;
  fs.mkdirSync(opt.screenshots, { recursive: true });
  // Down to the end of the page's content, cut at 1400 px: the docs show the top of long pages,
  // and the files stay small.
  const height = await page.evaluate(() => Math.max(240, Math.ceil(document.getElementById('main').getBoundingClientRect().bottom) + 16));
  await page.screenshot({ path: path.join(opt.screenshots, `${name}.png`),
                          clip: { x: 0, y: 0, width: 1100, height: Math.min(height, 1400) } });
}

async function loaded(page, url) {
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.loaded, null, { timeout: 20000 });
}

async function login(browser, base, token) {
  const context = await browser.newContext({ viewport: { width: 1100, height: 900 } });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${base}/login`);
  await page.fill('input[name=token]', token);
  await Promise.all([page.waitForNavigation(), page.click('button[type=submit]')]);
  return { context, page, errors };
}

async function main() {
  // The browser first: without one the test fails at once, saying how to install it.
  const browser = await launch();
  try { await run(browser); } finally { await browser.close(); }
}

async function run(browser) {
  const tokens = path.join(TMP, 'tokens');
  fs.writeFileSync(tokens, [`${TOKENS.alice} client alice`, `${TOKENS.worker} worker w`,
    `${TOKENS.aliceReader} reader alice`, `${TOKENS.bobReader} reader bob`, ''].join('\n'));
  // Beds are cached by content hash: keep them in the build tree so a rerun skips preparing them.
  const beds = path.join(BUILD, 'tests', 'dashboard', 'beds');
  fs.mkdirSync(beds, { recursive: true });
  const server = await start(path.join(BUILD, 'server', 'furrow-server'),
    ['--db', path.join(TMP, 'furrow.db'), '--port', '0', '--tokens', tokens, '--workers', '1',
     '--worker-arg=--threads=1', '--bed-cache', beds], /^listening on (\S+)/, 'server');
  log(`furrow-server on ${server}`);
  const datasetFile = path.join(SOURCE, 'datasets', 'study_pfc_disc.csv');
  cli(server, TOKENS.alice, 'dataset', 'add', datasetFile);
  fs.writeFileSync(path.join(TMP, 'a.yaml'), studyYaml('dash-test-A', [0, 10], 1, 10));
  fs.writeFileSync(path.join(TMP, 'b.yaml'), studyYaml('dash-test-B', [0, 5, 10, 15, 20], 2, 0));
  const A = cli(server, TOKENS.alice, 'submit', path.join(TMP, 'a.yaml')).trim();
  const B = cli(server, TOKENS.alice, 'submit', path.join(TMP, 'b.yaml')).trim();
  log(`submitted ${A} (finished first) and ${B} (watched while it runs)`);

  const base = await start(process.execPath, [path.join(DASHBOARD, 'src', 'main.js'), '--server', server,
    '--port', '0'], /^dashboard on (http:\/\/\S+?)\/?$/, 'dashboard');
  log(`dashboard on ${base}`);
  // ---- alice's reader token: the studies page, B's progress moving.
  const alice = await login(browser, base, TOKENS.aliceReader);
  const page = alice.page;
  await page.waitForSelector(`tr[data-study-id="${B}"]`, { timeout: 20000 });
  assert.ok(await page.$(`tr[data-study-id="${A}"]`), `studies page: alice's reader does not see ${A}`);
  const done = async () => Number(await page.getAttribute(`tr[data-study-id="${B}"] td.progress`, 'data-done'));
  const total = Number(await page.getAttribute(`tr[data-study-id="${B}"] td.progress`, 'data-total'));
  const first = await done();
  assert.ok(first < total, `B finished (${first}/${total}) before the page could watch its progress`);
  log(`studies page: ${B} at ${first}/${total}; waiting for the page to show it move`);
  await page.waitForFunction(([id, n]) => Number(document.querySelector(`tr[data-study-id="${id}"] td.progress`).dataset.done) > n,
    [B, first], { timeout: 120000 });
  log(`studies page: ${B} moved to ${await done()}/${total} without a reload`);
  await shot(page, 'studies');

  // ---- queue and workers (B still running).
  await loaded(page, `${base}/queue`);
  await page.waitForFunction(() => document.querySelector('#workers') && document.body.innerText.includes('dash-test-B'), null, { timeout: 20000 });
  await page.waitForTimeout(2500);  // a second refresh gives the rate column
  await shot(page, 'queue');

  // ---- B's study page follows its runs live.
  await loaded(page, `${base}/study?id=${B}`);
  const states = () => page.$$eval('#runs td.state', (tds) => tds.map((t) => t.textContent).join(','));
  const before = await states();
  await page.waitForFunction(([id, s]) => [...document.querySelectorAll('#runs td.state')].map((t) => t.textContent).join(',') !== s,
    [B, before], { timeout: 60000 });
  log(`study page of ${B}: run states went from [${before}] to [${await states()}] over WatchStudy`);

  // ---- A: every plotted point against the CLI's numbers.
  cli(server, TOKENS.alice, 'watch', A);
  const stored = parseCsv(cli(server, TOKENS.aliceReader, 'results', A, '--format', 'csv'))
    .sort((a, b) => a.gang_angle_deg - b.gang_angle_deg);
  assert.equal(stored.length, 2); stored.forEach((r) => assert.equal(r.state, 'succeeded', `${r.run_id}: ${r.state}`));
  await loaded(page, `${base}/study?id=${A}`);
  const { plots: nPlots, refPoints } = await checkStudyPlots(page, stored, datasetFile);
  log(`study page of ${A}: ${nPlots} plots; points, error bars and ${refPoints} reference points equal the store`);
  await shot(page, 'study');

  // The CSV download agrees with the CLI.
  const csv = await page.request.get(`${base}/download/studies/${A}.csv`);
  assert.equal(csv.status(), 200);
  const dl = parseCsv(await csv.text()).sort((a, b) => a.gang_angle_deg - b.gang_angle_deg);
  stored.forEach((r, i) => { for (const k of ['draft_n', 'draft_n_se', 'vertical_n', 'lateral_n_se', 'throw_total_m']) near(dl[i][k], r[k], `CSV ${k} of ${r.run_id}`); });

  // `furrow report A` (the CLI: the dashboard's study page as one file) draws the same points
  // offline, from a file with no server, and the first runs' histories and pictures.
  const reportFile = path.join(TMP, `${A}.html`);
  cli(server, TOKENS.aliceReader, 'report', A, '-o', reportFile);
  const offline = await browser.newContext({ offline: true, viewport: { width: 1100, height: 900 } });
  const rpage = await offline.newPage();
  const offlineErrors = [];
  rpage.on('pageerror', (e) => offlineErrors.push(e.message));
  await rpage.goto(`file://${reportFile}`);
  await rpage.waitForFunction(() => document.body.dataset.loaded, null, { timeout: 20000 });
  const inReport = await checkStudyPlots(rpage, stored, datasetFile);
  for (const r of stored) {
    await checkHistory(rpage, r.run_id, parseCsv(cli(server, TOKENS.aliceReader, 'history', r.run_id)));
    const figures = await rpage.$$eval(`div[data-run-id="${r.run_id}"] figure`, (f) => f.length);
    assert.ok(figures >= 5, `furrow report: run ${r.run_id} has ${figures} figures (history, profile, top view, two sections expected)`);
  }
  await shot(rpage, 'report');
  log(`furrow report ${A} (${fs.statSync(reportFile).size} bytes), opened offline: ${inReport.plots} plots equal the store, each run's history and pictures drawn`);

  // `furrow export RUN` writes the dashboard's run page as run.html: the same history, offline.
  const exported = path.join(TMP, 'export');
  cli(server, TOKENS.aliceReader, 'export', stored[0].run_id, '--dir', exported);
  const epage = await offline.newPage();
  epage.on('pageerror', (e) => offlineErrors.push(e.message));
  await epage.goto(`file://${path.join(exported, 'run.html')}`);
  await epage.waitForFunction(() => document.body.dataset.loaded, null, { timeout: 20000 });
  await checkHistory(epage, stored[0].run_id, parseCsv(fs.readFileSync(path.join(exported, 'history.csv'), 'utf8')));
  const exportedPictures = await epage.$$eval('#pictures figure', (f) => f.length);
  assert.ok(exportedPictures >= 4, `furrow export: run.html has ${exportedPictures} pictures`);
  assert.deepEqual(offlineErrors, [], 'script errors in the standalone files');
  await offline.close();
  log(`furrow export ${stored[0].run_id}: run.html opened offline draws history.csv and ${exportedPictures} pictures`);

  // ---- A's first run: history, pictures, VTK.
  const run = stored[0].run_id;
  await loaded(page, `${base}/run?id=${run}&study=${A}`);
  const hist = parseCsv(cli(server, TOKENS.aliceReader, 'history', run));
  await checkHistory(page, run, hist);
  const pictures = await page.$$eval('#pictures figure', (f) => f.length);
  assert.ok(pictures >= 3, `run page: ${pictures} pictures (profile, top view, sections expected)`);
  const vtk = await page.request.get(`${base}/download/runs/${run}.vtp`);
  assert.equal(vtk.status(), 200);
  assert.match((await vtk.text()).slice(0, 200), /<VTKFile type="PolyData"/, 'VTK download');
  log(`run page of ${run}: ${hist.length} history samples equal furrow history; ${pictures} pictures; VTK ${(await vtk.body()).length} bytes`);
  await shot(page, 'run');

  // ---- compare A and B.
  await loaded(page, `${base}/compare?ids=${A},${B}&output=lateral_n`);
  const cmp = await page.evaluate(() => window.furrowPlots.map((p) => ({ data: p.uplot.data, labels: p.series.map((s) => s.label) })));
  assert.equal(cmp.length, 1); assert.equal(cmp[0].labels.length, 2, 'compare: one series per study');
  const ai = cmp[0].labels.findIndex((l) => l.includes(A));
  stored.forEach((r) => near(cmp[0].data[ai + 1][cmp[0].data[0].indexOf(Number(r.gang_angle_deg))], r.lateral_n, `compare: lateral_n of ${r.run_id}`));
  await shot(page, 'compare');
  assert.deepEqual(alice.errors, [], 'script errors in the pages');

  // ---- bob's reader token: nothing of alice's.
  const bob = await login(browser, base, TOKENS.bobReader);
  await loaded(bob.page, `${base}/`);
  assert.equal(await bob.page.$$eval('#studies tbody tr', (r) => r.length), 0, 'bob sees studies on the studies page');
  await loaded(bob.page, `${base}/queue`).catch(() => {});
  assert.ok(!(await bob.page.innerText('body')).includes('dash-test'), 'bob sees alice\'s runs on the queue page');
  for (const url of [`/study?id=${A}`, `/run?id=${run}&study=${A}`, `/compare?ids=${A}`]) {
    await bob.page.goto(`${base}${url}`);
    await bob.page.waitForSelector('[data-error-code]', { timeout: 20000 });
    assert.equal(await bob.page.getAttribute('[data-error-code]', 'data-error-code'), 'NOT_FOUND', `bob on ${url}`);
    if (url.startsWith('/study')) await shot(bob.page, 'no-rights');
  }
  for (const url of [`/api/studies/${A}`, `/download/studies/${A}.csv`, `/download/runs/${run}.vtp`, `/api/runs/${run}/history`]) {
    assert.equal((await bob.page.request.get(`${base}${url}`)).status(), 404, `bob on ${url}`);
  }
  assert.throws(() => cli(server, TOKENS.bobReader, 'report', A, '-o', path.join(TMP, 'bob.html')), /not found/i, 'bob: furrow report');
  assert.ok(!fs.existsSync(path.join(TMP, 'bob.html')), 'bob: furrow report wrote a file');
  log('bob\'s reader token: no studies listed, NOT_FOUND on every page and download of alice\'s');

  // ---- a token the server does not know cannot log in; no token, no API.
  const stranger = await login(browser, base, 'not-a-token-0123456789abcdef');
  assert.match(stranger.page.url(), /\/login\?error=UNAUTHENTICATED/, 'an unknown token logged in');
  assert.equal((await stranger.page.request.get(`${base}/api/studies`)).status(), 401);
  log('an unknown token is refused at login (UNAUTHENTICATED)');
}

// Every plotted point and error bar of a sweep's study page (or its standalone report) against
// the CLI's numbers, every reference point against the dataset file, every caption's provenance.
async function checkStudyPlots(page, stored, datasetFile) {
  // The study's own plots ("STUDY:output"), not its runs' ("RUN:history:...") a report adds.
  const study = stored[0].run_id.replace(/-r\d+$/, '');
  const plots = await page.evaluate((id) => window.furrowPlots.filter((p) => p.id.split(':')[0] === id).map((p) => ({ id: p.id, caption: p.caption,
    data: p.uplot.data, series: p.series, labels: p.uplot.series.map((s) => s.label), axes: p.uplot.axes.map((a) => a.label) })), study);
  const byOutput = Object.fromEntries(plots.map((p) => [p.id.split(':')[1], p]));
  const dataset = parseCsv(fs.readFileSync(datasetFile, 'utf8'));
  let refPoints = 0;
  for (const [out, unit] of [['draft_n', 'N'], ['vertical_n', 'N'], ['lateral_n', 'N'], ['throw_total_m', 'm']]) {
    const p = byOutput[out];
    assert.ok(p, `study page: no plot of ${out} (plots: ${Object.keys(byOutput).join(', ')})`);
    assert.deepEqual(p.data[0], stored.map((r) => Number(r.gang_angle_deg)), `${out}: x values`);
    assert.equal(p.axes[0], 'gang_angle_deg (°)'); assert.equal(p.axes[1], `${out} (${unit})`, `${out}: y label and unit`);
    stored.forEach((r, i) => near(p.data[1][i], r[out], `${out} at gang ${r.gang_angle_deg} deg`));
    if (r0se(stored, out)) stored.forEach((r, i) => near(p.series[0].se[i], r[`${out}_se`], `${out} error bar at gang ${r.gang_angle_deg} deg`));
    const m = stored[0];
    for (const w of [`fidelity ${m.fidelity}`, `seed ${m.seed}`, `model ${m.model_version}`]) {
      assert.ok(p.caption.includes(w), `${out}: caption "${p.caption}" lacks "${w}"`);
    }
    // Reference points: the dataset file's numbers at the study's points (tilt 0, 37.5 mm, 2.22 m/s).
    const want = dataset.filter((d) => d.output === out && Number(d.tilt_deg) === 0 && Number(d.depth_m) === 0.0375 &&
      Number(d.speed_m_s) === 2.22 && stored.some((r) => Number(r.gang_angle_deg) === Number(d.gang_deg)))
      .map((d) => `${Number(d.gang_deg)}:${Number(d.value)}`).sort();
    const got = [];
    p.series.forEach((s, si) => { if (s.kind === 'reference') p.data[si + 1].forEach((y, i) => { if (y !== null) got.push(`${p.data[0][i]}:${y}`); }); });
    assert.deepEqual(got.sort(), want, `${out}: reference points`);
    refPoints += got.length;
  }
  assert.ok(refPoints >= 4, `only ${refPoints} reference points plotted`);
  return { plots: Object.keys(byOutput).length, refPoints };
}

// A run's force history plot (the run page's, or a run's in a standalone file) against the
// stored samples (`furrow history`, or export's history.csv).
async function checkHistory(page, runId, hist) {
  const forces = await page.evaluate((id) => window.furrowPlots.find((p) => p.id === `${id}:history:draft_n`).uplot.data, runId);
  assert.equal(forces[0].length, hist.length, `history of ${runId}: sample count`);
  for (const i of [0, Math.floor(hist.length / 2), hist.length - 1]) {
    near(forces[0][i], hist[i].time_s, `history of ${runId}: time_s[${i}]`);
    near(forces[1][i], hist[i].draft_n, `history of ${runId}: draft_n[${i}]`);
  }
}

function r0se(rows, out) { return rows[0][`${out}_se`] !== undefined; }

// Interrupted (Ctrl-C, a test runner's stop): take the server, its workers and the dashboard along.
for (const sig of ['SIGINT', 'SIGTERM']) {
  process.on(sig, () => { for (const p of children) if (p.exitCode === null) p.kill('SIGTERM'); process.exit(130); });
}

main().then(() => { log('PASS'); }, (err) => {
  console.error(`FAIL: ${err.message}`);
  console.error(`(logs kept in ${TMP})`);
  opt.keep = true;
  process.exitCode = 1;
}).finally(() => {
  for (const p of children) if (p.exitCode === null) p.kill('SIGTERM');
  if (!opt.keep) setTimeout(() => fs.rmSync(TMP, { recursive: true, force: true }), 3000);
});
