'use strict';
// Unit tests of the dashboard's contract reading and server side (node --test): the schema read
// from the proto, units from field names, which dataset rows are overlaid, the two spellings of
// a message (proto-loader's and protobuf's JSON, the CLI's standalone files), the CSV, sessions.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const { DASHBOARD } = require('./browser');

const { load, unitOf, PROTO_DIR } = require(path.join(DASHBOARD, 'src', 'proto'));
const contract = require(path.join(DASHBOARD, 'public', 'js', 'contract'));
const { Sessions } = require(path.join(DASHBOARD, 'src', 'sessions'));
const api = require(path.join(DASHBOARD, 'src', 'api'));

const { schema } = load();

test('the plotted outputs are RunSummary\'s measurements, not its size, cost or provenance', () => {
  const names = schema.outputs.map((o) => o.name);
  for (const n of ['draft_n', 'vertical_n', 'lateral_n', 'torque_nm', 'throw_total_m', 'disturbed_area_m2']) {
    assert.ok(names.includes(n), n);
  }
  for (const n of ['particles', 'steps', 'timestep_s', 'bed_seconds', 'run_seconds', 'model_version', 'surface_z_m']) {
    assert.ok(!names.includes(n), n);
  }
  assert.deepEqual(schema.outputs.filter((o) => o.stat).map((o) => o.name), ['draft_n', 'vertical_n', 'lateral_n', 'torque_nm']);
});

test('every output a dataset may measure is one the dashboard plots (so its rows can be overlaid)', () => {
  // The list is the Measurement.output comment of dataset_service.proto.
  const text = fs.readFileSync(path.join(PROTO_DIR, 'furrow', 'v1', 'dataset_service.proto'), 'utf8');
  const comment = /message Measurement \{\s*((?:\/\/.*\n\s*)+)string output/.exec(text)[1];
  const listed = comment.replace(/\/\//g, '').split(/[\s,]+/).filter((w) => /^[a-z_]+$/.test(w));
  assert.ok(listed.length >= 8, `parsed ${listed}`);
  for (const o of listed) assert.ok(schema.outputs.some((x) => x.name === o), o);
});

test('units come from the name suffix, the longest first', () => {
  assert.equal(unitOf('speed_m_s'), 'm/s');
  assert.equal(unitOf('draft_n'), 'N');
  assert.equal(unitOf('torque_nm'), 'N m');
  assert.equal(unitOf('disturbed_area_m2'), 'm²');
  assert.equal(unitOf('gang_angle_deg'), '°');
  assert.equal(unitOf('effective_modulus_pa'), 'Pa');
  assert.equal(unitOf('particle_density_kg_m3'), 'kg/m³');
  assert.equal(unitOf('friction'), '');
  const axes = Object.fromEntries(schema.axes.map((a) => [a.name, a.unit]));
  assert.equal(axes.depth_m, 'm');
  assert.equal(axes['soil.effective_modulus_pa'], 'Pa');
});

const point = (gang, tilt = 0) => ({ gang_angle_deg: gang, tilt_angle_deg: tilt, depth_m: 0.0375, speed_m_s: 2.22 });
const run = (id, tool, p, soil = 'sandy_loam') => ({ run_id: id, spec: { tool, point: p, soil: { preset: soil } } });
const disc = { kind: 'disc', disc: {} };
const pointAxes = ['gang_angle_deg', 'tilt_angle_deg', 'depth_m', 'speed_m_s'];

test('a dataset row is overlaid on the run with its tool, soil and point, and nowhere else', () => {
  const m = (output, value, extra = {}) => ({ output, value, sd: 0, standard_error: 0, count: 0, note: '', ...extra });
  const ds = { dataset_id: 'ds-1', name: 'pfc', soil: { preset: 'sandy_loam' }, rows: [
    { row_id: 'g0', tool: 'disc', soil: '', point: point(0), mean_over: [], measurements: [m('draft_n', 9.38)] },
    { row_id: 'g0t10', tool: 'disc', soil: '', point: point(0, 10), mean_over: [], measurements: [m('draft_n', 1)] },
    { row_id: 'clay', tool: 'disc', soil: 'clay', point: point(10), mean_over: [], measurements: [m('draft_n', 2)] },
    { row_id: 'mean', tool: 'disc', soil: '', point: null, mean_over: [point(0), point(10)], measurements: [m('draft_n', 3)] },
    { row_id: 'g10', tool: 'disc', soil: '', point: point(10), mean_over: [], measurements: [m('vertical_n', 21.25, { sd: 2, count: 4 })] },
    { row_id: 'hoe', tool: 'triple_shoot', soil: '', point: point(10), mean_over: [], measurements: [m('draft_n', 4, { standard_error: 0.5 })] },
  ] };
  const runs = [run('r0', disc, point(0)), run('r1', disc, point(10)),
                run('r2', { kind: 'hoe', hoe: { preset: 'triple_shoot' } }, point(10))];
  const refs = contract.referencesFor([ds], runs, pointAxes);
  const got = refs.map((r) => `${r.run_id}:${r.row_id}:${r.output}:${r.value}:${r.se}`).sort();
  assert.deepEqual(got, ['r0:g0:draft_n:9.38:null', 'r1:g10:vertical_n:21.25:1', 'r2:hoe:draft_n:4:0.5']);
});

test('protobuf\'s JSON (the CLI\'s files) reads as proto-loader\'s objects do: oneofs, absent messages, bytes', () => {
  // One run and one dataset in both spellings: proto-loader (a oneof's `kind`, null for an unset
  // message, bytes as a Buffer) and protobuf's JSON printer (no `kind`, unset messages absent,
  // bytes in base64).
  const point0 = point(0);
  const loader = { study: { study_id: 'st-1', spec: { name: 'n', kind: 'STUDY_KIND_SWEEP' }, analysis_json: '{"model_versions":["m"]}', created_unix_ms: '5' },
    runs: [{ run_id: 'st-1-r0', state: 'RUN_STATE_SUCCEEDED', spec: { tool: { kind: 'hoe', hoe: { preset: 'triple_shoot' }, disc: null }, point: point0, soil: { preset: 'sandy_loam' } },
             summary: { top_view: { top_disturbed: Buffer.from([0, 1, 1]) }, running_section: null } }],
    datasets: [{ dataset_id: 'd', name: 'pfc', soil: null, rows: [{ row_id: 'r', tool: 'triple_shoot', soil: '', point: point0, mean_over: [], measurements: [{ output: 'draft_n', value: 4, sd: 0, count: 0, standard_error: 0.5 }] }] }] };
  const json = { study: { study_id: 'st-1', spec: { name: 'n', kind: 'STUDY_KIND_SWEEP' }, analysis_json: '{"model_versions":["m"]}', created_unix_ms: '5' },
    runs: [{ run_id: 'st-1-r0', state: 'RUN_STATE_SUCCEEDED', spec: { tool: { hoe: { preset: 'triple_shoot' } }, point: point0, soil: { preset: 'sandy_loam' } },
             summary: { top_view: { top_disturbed: Buffer.from([0, 1, 1]).toString('base64') } } }],
    datasets: [{ dataset_id: 'd', name: 'pfc', rows: [{ row_id: 'r', tool: 'triple_shoot', soil: '', point: point0, mean_over: [], measurements: [{ output: 'draft_n', value: 4, sd: 0, count: 0, standard_error: 0.5 }] }] }] };
  // The Buffer as it arrives in a page (JSON.stringify of the dashboard's answer).
  const a = contract.studyView(schema, JSON.parse(JSON.stringify(loader)));
  const b = contract.studyView(schema, json);
  for (const v of [a, b]) {
    assert.equal(contract.toolName(v.runs[0].spec.tool), 'triple_shoot');
    assert.deepEqual(v.runs[0].summary.top_view.top_disturbed, [0, 1, 1]);
    assert.deepEqual(v.study.model_versions, ['m']);
    assert.equal(v.study.created_unix_ms, 5);
    assert.deepEqual(v.references.map((r) => `${r.run_id}:${r.output}:${r.value}:${r.se}`), ['st-1-r0:draft_n:4:0.5']);
  }
  assert.equal(contract.toolName({ disc: {} }), 'disc');
  const hist = contract.historyColumns(schema, { run_id: 'x', chunks: [{ attempt: '2', samples: [{ step: '10', time_s: 0.1, draft_n: 3 }] }, { attempt: '2', samples: [{ step: '20', time_s: 0.2, draft_n: 4 }] }] });
  assert.equal(hist.attempt, 2);
  assert.deepEqual(hist.samples.step, [10, 20]);
  assert.deepEqual(hist.samples.draft_n, [3, 4]);
});

test('a loop report\'s residual plots: every observation against each variable its rows vary, before and after', () => {
  // The free-rolling test loop's stored report (docs/loop.md): gang 0 / 15 / 30 x depth 25 / 50
  // mm, one speed and tilt; draft, vertical and lateral; free_rolling_disc added.
  const report = JSON.parse(fs.readFileSync(path.join(DASHBOARD, '..', 'docs', 'loop', 'free-rolling-test', 'loop-report.json'), 'utf8'));
  const plots = contract.loopResiduals(report);
  assert.deepEqual(plots.map((p) => `${p.output}:${p.variable}`).sort(),
    ['draft_n:depth_m', 'draft_n:gang_deg', 'lateral_n:depth_m', 'lateral_n:gang_deg', 'vertical_n:depth_m', 'vertical_n:gang_deg']);
  for (const p of plots) {
    const obs = report.before.observations.filter((o) => o.output === p.output);
    assert.equal(p.x.length, obs.length, `${p.output}: one point per row`);
    for (let i = 1; i < p.x.length; i++) assert.ok(p.x[i - 1] <= p.x[i], 'x ascending');
    assert.deepEqual([...p.before].sort(), obs.map((o) => o.normalised).sort(), `${p.output}: before`);
    const after = report.after.observations.filter((o) => o.output === p.output).map((o) => o.normalised);
    assert.deepEqual([...p.after].sort(), after.sort(), `${p.output}: after`);
  }
  assert.deepEqual(contract.loopResiduals({ before: report.before }).map((p) => p.after), plots.map(() => null));
});

test('the CSV has every output (and the se of the Stat ones), quotes what needs it, leaves failed runs empty', () => {
  const stat = (mean, se) => ({ mean, standard_error: se, sd: 0, blocks: 0 });
  const summary = { fidelity: 'mini', seed: '1', model_version: 'furrow-x' };
  for (const o of schema.outputs) summary[o.name] = o.stat ? stat(1.5, 0.25) : 0.125;
  const runs = [
    { run_id: 'r0', state: 'RUN_STATE_SUCCEEDED', attempts: 1, worker: 'w', spec: { label: 'gang=0deg, "a"', tool: disc, point: point(0) }, summary },
    { run_id: 'r1', state: 'RUN_STATE_FAILED', attempts: 3, worker: '', spec: { label: 'x', tool: disc, point: point(10) }, summary: null },
  ];
  const csv = api.resultsCsv(schema, runs).trim().split('\n');
  const head = csv[0].split(',');
  assert.ok(head.includes('draft_n_se') && !head.includes('throw_total_m_se'));
  assert.equal(head.length, 6 + 4 + schema.outputs.length + schema.outputs.filter((o) => o.stat).length + 3);
  assert.match(csv[1], /^r0,"gang=0deg, ""a""",disc,RUN_STATE_SUCCEEDED,1,w,0,0,0\.0375,2\.22,1\.5,0\.25,/);
  assert.match(csv[1], /,mini,1,furrow-x$/);
  assert.match(csv[2], /^r1,x,disc,RUN_STATE_FAILED,3,,10,0,0\.0375,2\.22,,,/);
});

test('sessions: the cookie names a token kept in memory; an unknown or missing one logs nobody in', () => {
  const s = new Sessions();
  assert.equal(s.loginNeeded, true);
  const cookie = s.start('secret-token');
  assert.match(cookie, /HttpOnly; SameSite=Strict/);
  assert.ok(!cookie.includes('secret-token'), 'the token itself went into the cookie');
  const sid = /furrow_session=([^;]+)/.exec(cookie)[1];
  assert.equal(s.tokenOf({ headers: { cookie: `a=b; furrow_session=${sid}` } }), 'secret-token');
  assert.equal(s.tokenOf({ headers: { cookie: 'furrow_session=forged' } }), null);
  assert.equal(s.tokenOf({ headers: {} }), null);
  s.end({ headers: { cookie: `furrow_session=${sid}` } });
  assert.equal(s.tokenOf({ headers: { cookie: `furrow_session=${sid}` } }), null);
  const fixed = new Sessions({ fixedToken: '' });
  assert.equal(fixed.loginNeeded, false);
  assert.equal(fixed.tokenOf({ headers: {} }), '');
});
