'use strict';
// The furrow contract as the pages read it: what the outputs, axes and states are, and how a
// study, a run and a history look on a page, computed from the contract's own answers. One home
// for three producers of those answers: the dashboard's Node API (proto-loader objects), its
// pages, and the CLI's standalone files (`furrow report`, `furrow export`: protobuf's JSON with
// the proto's field names). Both spellings of a message are read alike here: an unset message is
// null (proto-loader) or absent (protobuf JSON); a oneof is the member that is set (proto-loader
// adds a `kind` naming it, protobuf JSON does not); bytes are a Buffer, an array or base64.
// A browser script (its functions are globals) and a Node module (module.exports, at the end).

// Units from a field name's suffix: the contract's convention ("Names carry units", results.proto;
// "Units are SI unless a field name says otherwise", spec.proto). Longest suffix first.
const UNIT_SUFFIXES = [
  ['_kg_m3', 'kg/m³'], ['_rad_s', 'rad/s'], ['_kg_m2', 'kg m²'], ['_m_s', 'm/s'], ['_m2', 'm²'],
  ['_nm', 'N m'], ['_deg', '°'], ['_rpm', 'rpm'], ['_pa', 'Pa'], ['_mm', 'mm'], ['_n', 'N'],
  ['_m', 'm'], ['_s', 's'],
];
function unitOf(name) {
  for (const [suffix, unit] of UNIT_SUFFIXES) if (name.endsWith(suffix)) return unit;
  return '';
}

// contract: every message and enum of the furrow.v1 package by its name in the package,
// { messages: { RunSummary: [{ name, type: 'TYPE_DOUBLE', message: 'Stat' | '', repeated }] },
//   enums: { StudyState: ['STUDY_STATE_UNSPECIFIED', ...] } } (dashboard/src/proto.js makes it
// from proto-loader's definitions, client/contract_json.cpp from the C++ descriptors).
function fieldsOf(contract, type) {
  const f = contract.messages[type];
  if (!f) throw new Error(`contract: no message furrow.v1.${type}`);
  return f;
}

// What the pages need to know about the contract.
//  outputs: the measured outputs of a run, in the proto's order. RunSummary lists them first: the
//    Stat fields (mean with a block-average standard error: the error bars) and the scalar
//    measurements, up to its first integer field (`particles`), after which come the run's size,
//    cost and provenance. A new measurement added in that block shows up here by itself.
//  axes: the operating point's fields (what a sweep varies), and the soil's numeric fields (what a
//    calibration varies).
function schemaOf(contract) {
  const outputs = [];
  for (const f of fieldsOf(contract, 'RunSummary')) {
    if (f.type === 'TYPE_MESSAGE' && f.message === 'Stat') {
      outputs.push({ name: f.name, unit: unitOf(f.name), stat: true });
    } else if (f.type === 'TYPE_DOUBLE' && !f.repeated) {
      outputs.push({ name: f.name, unit: unitOf(f.name), stat: false });
    } else {
      break;
    }
  }
  const numeric = (f) => f.type === 'TYPE_DOUBLE' && !f.repeated;
  const axes = fieldsOf(contract, 'OperatingPoint').filter(numeric)
    .map((f) => ({ name: f.name, path: ['point', f.name], unit: unitOf(f.name) }));
  const soilAxes = fieldsOf(contract, 'Soil').filter(numeric)
    .map((f) => ({ name: `soil.${f.name}`, path: ['soil', f.name], unit: unitOf(f.name) }));
  const sampleFields = fieldsOf(contract, 'HistorySample').filter((f) => f.type === 'TYPE_DOUBLE')
    .map((f) => ({ name: f.name, unit: unitOf(f.name) }));
  return {
    outputs,
    axes: axes.concat(soilAxes),
    sampleFields,
    studyStates: contract.enums.StudyState,
    runStates: contract.enums.RunState,
    studyKinds: contract.enums.StudyKind,
    fidelities: contract.enums.Fidelity,
  };
}

// The member of Tool's oneof that is set: 'disc', 'hoe', 'blade', 'vane' or 'mesh'.
function toolKind(tool) {
  if (!tool) return '';
  if (tool.kind) return tool.kind;
  return Object.keys(tool).find((k) => tool[k] !== null && typeof tool[k] === 'object') || '';
}

// A tool as datasets name it (Dataset rows' `tool`): the hoe by its preset.
function toolName(tool) {
  const kind = toolKind(tool);
  return kind === 'hoe' ? (tool.hoe.preset || 'hoe') : kind;
}

function analysisOf(study) {
  try { return study.analysis_json ? JSON.parse(study.analysis_json) : {}; } catch { return {}; }
}

// A study as the list shows it: the spec's request and the server's analysis provenance
// (ListStudies leaves analysis_json out: the list fills model_versions from GetStudy).
function studyRow(s) {
  const a = analysisOf(s);
  return {
    study_id: s.study_id, name: s.spec.name, kind: s.spec.kind, owner: s.owner, state: s.state,
    runs_total: s.runs_total, runs_done: s.runs_done, runs_failed: s.runs_failed,
    runs_reused: s.runs_reused,  // completed from the store, not simulated (docs/service.md "Run reuse")
    fidelity: s.spec.fidelity, seed: s.spec.seed, priority: s.spec.priority,
    model_versions: a.model_versions || [], created_unix_ms: Number(s.created_unix_ms),
    loop_stage: s.loop_stage,
  };
}

// bytes as an array of numbers, from a Buffer, its JSON ({ type: 'Buffer', data }) or base64.
function bytesArray(v) {
  if (v === null || v === undefined) return [];
  if (Array.isArray(v)) return v;
  if (typeof v === 'string') {
    const bin = typeof atob === 'function' ? atob(v) : Buffer.from(v, 'base64').toString('binary');
    return Array.from(bin, (c) => c.charCodeAt(0));
  }
  if (Array.isArray(v.data)) return v.data;
  return Array.from(v);
}

// A run with its pictures' bytes fields (the disturbed flags) as arrays of 0/1.
function plainBytes(run) {
  const s = run.summary;
  if (!s) return run;
  for (const k of ['running_section', 'after_section']) if (s[k]) s[k].disturbed = bytesArray(s[k].disturbed);
  if (s.top_view) s.top_view.top_disturbed = bytesArray(s.top_view.top_disturbed);
  return run;
}

const POINT_TOLERANCE = 1e-9;  // the CSV's numbers and the study file's are the same decimals

function samePoint(a, b, axes) {
  return axes.every((ax) => Math.abs((a[ax] || 0) - (b[ax] || 0)) <= POINT_TOLERANCE);
}

// Standard error of a measurement as results.proto states it: standard_error, else sd/sqrt(count).
function measurementSe(m) {
  if (m.standard_error > 0) return m.standard_error;
  if (m.sd > 0 && m.count > 0) return m.sd / Math.sqrt(m.count);
  return null;
}

// The reference numbers a study's plots overlay: the rows of the given datasets (those the
// visitor's token may see: DatasetService, docs/datasets.md, the one home of the study's PFC and
// measured numbers) whose tool, soil and operating point are a run's.
// -> [{ run_id, output, value, se, dataset_id, dataset, row_id, note }]
function referencesFor(datasets, runs, pointAxes) {
  const out = [];
  for (const ds of datasets) {
    const dsSoil = ds.soil ? ds.soil.preset : '';
    for (const row of ds.rows || []) {
      // A row measured as a mean over several points has no single point to put on a plot.
      if (!row.point || (row.mean_over || []).length > 0) continue;
      const rowSoil = row.soil || dsSoil;
      for (const run of runs) {
        const spec = run.spec;
        if (toolName(spec.tool) !== row.tool) continue;
        if (rowSoil && spec.soil && spec.soil.preset && spec.soil.preset !== rowSoil) continue;
        if (!samePoint(spec.point || {}, row.point, pointAxes)) continue;
        for (const m of row.measurements || []) {
          out.push({ run_id: run.run_id, output: m.output, value: m.value, se: measurementSe(m),
                     dataset_id: ds.dataset_id, dataset: ds.name, row_id: row.row_id, note: m.note });
        }
      }
    }
  }
  return out;
}

// A study page's answer ({ study, runs, datasets }: GetResults and the visible datasets) as the
// page draws it.
function studyView(schema, answer) {
  const pointAxes = schema.axes.filter((a) => a.path[0] === 'point').map((a) => a.path[1]);
  const runs = answer.runs.map(plainBytes);
  return { study: { ...studyRow(answer.study), spec: answer.study.spec, analysis: analysisOf(answer.study) },
           runs, references: referencesFor(answer.datasets || [], runs, pointAxes) };
}

// A run's history (GetHistory's chunks) as columns: { run_id, attempt, samples: { step, time_s, ... } }.
function historyColumns(schema, answer) {
  const chunks = answer.chunks || [];
  const cols = { step: [] };
  for (const f of schema.sampleFields) cols[f.name] = [];
  for (const c of chunks) {
    for (const s of c.samples || []) {
      cols.step.push(Number(s.step));
      for (const f of schema.sampleFields) cols[f.name].push(s[f.name] || 0);
    }
  }
  return { run_id: answer.run_id, attempt: chunks.length ? Number(chunks[0].attempt) : null, samples: cols };
}

// A loop report's normalised residuals (analysis_json's loop.report, docs/loop.md "Report")
// against each operating variable its observations vary, per output: before, and after the
// effect it added (matched by row and output; null where the after fit lacks the row).
// -> [{ output, variable, x, before, after (null without an added effect) }], x ascending.
const LOOP_VARIABLES = ['gang_deg', 'tilt_deg', 'depth_m', 'speed_m_s'];
function loopResiduals(report) {
  const before = (report.before && report.before.observations) || [];
  const afterObs = (report.after && report.after.observations) || [];
  const after = new Map(afterObs.map((o) => [`${o.row_id}|${o.output}`, o]));
  const out = [];
  for (const output of [...new Set(before.map((o) => o.output))]) {
    const rows = before.filter((o) => o.output === output);
    for (const variable of LOOP_VARIABLES) {
      if (new Set(rows.map((o) => o[variable])).size < 2) continue;
      const sorted = [...rows].sort((p, q) => p[variable] - q[variable]);
      const a = (o) => after.get(`${o.row_id}|${o.output}`);
      out.push({ output, variable, x: sorted.map((o) => o[variable]), before: sorted.map((o) => o.normalised),
                 after: afterObs.length ? sorted.map((o) => (a(o) ? a(o).normalised : null)) : null });
    }
  }
  return out;
}

if (typeof module !== 'undefined' && module.exports) {
  module.exports = { unitOf, schemaOf, toolKind, toolName, analysisOf, studyRow, bytesArray,
                     plainBytes, referencesFor, measurementSe, studyView, historyColumns, loopResiduals };
}
