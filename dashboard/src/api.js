'use strict';
// The JSON API the pages call: each handler is one or a few gRPC calls made with the visitor's
// token, answered as the contract's own messages (the pages read them with public/js/contract.js,
// as they read the CLI's standalone files). What a page shows is what the server answered to that
// token; the one thing kept between requests is a finished study's analysis (it never changes),
// and it is only looked up for a study the token's own listing returned.
const { httpError } = require('./furrow_client');
const { analysisOf, studyRow, toolName } = require('../public/js/contract');

// The summary's picture arrays are big (particle sections: a point per particle); the study page
// does not draw them, the run page does.
const PICTURE_FIELDS = ['top_view', 'running_section', 'after_section', 'furrow_profile_x_m',
  'furrow_profile_z_m', 'furrow_profile_before_z_m', 'furrow_profile_after_z_m', 'notes'];

const FINISHED = new Set(['STUDY_STATE_SUCCEEDED', 'STUDY_STATE_FAILED', 'STUDY_STATE_CANCELLED']);

function stripPictures(run) {
  if (!run.summary) return run;
  const summary = { ...run.summary };
  for (const f of PICTURE_FIELDS) delete summary[f];
  return { ...run, summary };
}

// A run id names its study: "<study_id>-r<index>" (server/store.cpp). The pages pass the study
// too, so this is only the fallback for a hand-typed address.
function studyOfRun(runId, given) {
  if (given) return given;
  const m = /^(.*)-r\d+$/.exec(runId);
  return m ? m[1] : '';
}

function csvCell(v) {
  const s = v === null || v === undefined ? '' : String(v);
  return /[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

// The study's results as CSV: columns from the contract (schema), numbers at full precision.
function resultsCsv(schema, runs) {
  const pointAxes = schema.axes.filter((a) => a.path[0] === 'point');
  const head = ['run_id', 'label', 'tool', 'state', 'attempts', 'worker',
    ...pointAxes.map((a) => a.name)];
  for (const o of schema.outputs) head.push(o.name, ...(o.stat ? [`${o.name}_se`] : []));
  head.push('fidelity', 'seed', 'model_version');
  const lines = [head.join(',')];
  for (const r of runs) {
    const ok = r.state === 'RUN_STATE_SUCCEEDED' && r.summary;
    const row = [r.run_id, r.spec.label, toolName(r.spec.tool), r.state, r.attempts, r.worker,
      ...pointAxes.map((a) => r.spec.point[a.path[1]])];
    for (const o of schema.outputs) {
      const v = ok ? r.summary[o.name] : null;
      if (o.stat) row.push(v ? v.mean : '', v ? v.standard_error : '');
      else row.push(ok ? v : '');
    }
    row.push(ok ? r.summary.fidelity : '', ok ? r.summary.seed : '', ok ? r.summary.model_version : '');
    lines.push(row.map(csvCell).join(','));
  }
  return lines.join('\n') + '\n';
}

// Every dataset the token may see (the study page overlays the rows at its runs' points).
async function visibleDatasets(client, token) {
  const list = await client.unary('datasets', 'ListDatasets', {}, token);
  const out = [];
  for (const d of list.datasets) out.push(await client.unary('datasets', 'GetDataset', { dataset_id: d.dataset_id }, token));
  return out;
}

function makeApi({ client, schema, contract }) {
  const analysisCache = new Map();
  return {
    contract: async () => contract,

    // ListStudies leaves out analysis_json (it can be large); the list's model versions come from
    // GetStudy of each finished study, once.
    studies: async (token, q) => {
      const list = await client.listStudies(token, { name_contains: q.get('name') || '' });
      const rows = [];
      for (const s of list) {
        const row = studyRow(s);
        if (FINISHED.has(s.state)) {
          const key = `${s.study_id}/${s.state}`;
          if (!analysisCache.has(key)) {
            analysisCache.set(key, analysisOf(await client.unary('studies', 'GetStudy', { study_id: s.study_id }, token)));
          }
          row.model_versions = analysisCache.get(key).model_versions || [];
        }
        rows.push(row);
      }
      return { server: client.address, studies: rows };
    },

    // GetResults (without the pictures: the run page draws them) and the visible datasets.
    study: async (token, q, id) => {
      const { study, runs } = await client.results(id, token);
      return { study, runs: runs.map(stripPictures), datasets: await visibleDatasets(client, token) };
    },

    studyCsv: async (token, q, id) => {
      const { runs } = await client.results(id, token);
      return { csv: resultsCsv(schema, runs), filename: `${id}.csv` };
    },

    run: async (token, q, runId) => {
      const { study, runs } = await client.results(studyOfRun(runId, q.get('study')), token);
      const run = runs.find((r) => r.run_id === runId);
      if (!run) return { status: 404, body: { error: `run ${runId}: not found`, code: 'NOT_FOUND' } };
      return { study, run };
    },

    history: async (token, q, runId) => ({ run_id: runId, chunks: await client.collect('GetHistory', { run_id: runId }, token) }),

    snapshot: async (token, q, runId) => {
      const chunks = await client.collect('GetSnapshot', { run_id: runId }, token);
      const data = Buffer.concat(chunks.map((c) => c.data));
      const format = chunks.length ? chunks[0].format : 'vtp';
      return { bytes: data, filename: `${runId}.${format}` };
    },

    // Queued and running runs of the studies this token may see, and every worker the server has
    // heard from (ListWorkers: idle ones too; other owners' runs counted, not named).
    queue: async (token) => {
      const studies = (await client.listStudies(token)).filter((s) => !FINISHED.has(s.state));
      const runs = [];
      for (const s of studies) {
        const r = await client.results(s.study_id, token);
        for (const run of r.runs) {
          if (run.state !== 'RUN_STATE_QUEUED' && run.state !== 'RUN_STATE_LEASED') continue;
          runs.push({ run_id: run.run_id, study_id: s.study_id, study: s.spec.name, index: run.index,
                      label: run.spec.label, state: run.state, attempts: run.attempts,
                      progress: run.progress, worker: run.worker, error: run.error,
                      fidelity: run.spec.fidelity, seed: run.spec.seed,
                      priority: s.spec.priority });
        }
      }
      const { workers } = await client.unary('studies', 'ListWorkers', {}, token);
      return { at_unix_ms: Date.now(), studies: studies.map(studyRow), runs,
               workers: workers.map((w) => ({ name: w.name, threads: w.threads, capabilities: w.capabilities,
                                              last_seen_unix_ms: Number(w.last_seen_unix_ms),
                                              run_ids: w.run_ids, hidden_runs: w.hidden_runs })) };
    },

    // The token is good when the server answers a listing with it (open mode: also without one).
    check: async (token) => { await client.unary('studies', 'ListStudies', { page_size: 1 }, token); },
  };
}

module.exports = { makeApi, httpError, resultsCsv, FINISHED };
