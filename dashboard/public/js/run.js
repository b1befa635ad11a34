'use strict';
// A run: its provenance, the force histories (zoom: drag; reset: double-click) with the steady
// window the means are over, the disturbance pictures, the VTK snapshot download and its spec.
let schema = null;

function provenanceTable(study, r) {
  const s = r.summary || {};
  const ok = r.state === 'RUN_STATE_SUCCEEDED';
  const rows = [
    ['study', h('a', { href: `/study?id=${study.study_id}` }, `${study.name} (${study.study_id})`)],
    ['run', `${r.run_id} · index ${r.index} · ${r.spec.label}`],
    ['state', enumText(r.state) + (r.error ? ` (${r.error})` : '')],
    ['progress', `${Math.round(100 * r.progress)} %`],
    ['attempts', r.attempts], ['worker', r.worker || ''],
    ['fidelity', ok ? `${s.fidelity} (requested ${enumText(r.spec.fidelity)})` : enumText(r.spec.fidelity)],
    ['seed', ok ? s.seed : r.spec.seed], ['model version', ok ? s.model_version : ''],
    ['bed hash', ok ? s.bed_hash : ''],
    ['particles · steps · timestep', ok ? `${s.particles} · ${s.steps} · ${fmt(s.timestep_s)} s` : ''],
    ['wall time', ok ? `bed ${fmt(s.bed_seconds, 3)} s, run ${fmt(s.run_seconds, 3)} s` : ''],
    ['steady window', ok ? `steps ${s.window_first_step} .. ${s.window_last_step}` : ''],
    ['latest attempt', Number(r.started_unix_ms)
      ? `leased ${when(r.started_unix_ms)}` + (Number(r.finished_unix_ms) ? `, ended ${when(r.finished_unix_ms)}` : ', not ended')
      : 'not leased yet'],
    ['study created', when(study.created_unix_ms)],
  ];
  if (r.loop_purpose) rows.push(['loop', `${r.loop_purpose}, batch ${r.loop_batch}, request ${r.loop_request_id}`]);
  return table(['provenance', ''], rows, { id: 'provenance' });
}

// The summary's named metrics (the throw rule's sensitivities, the steady window, ...): each with
// the unit its name carries.
function metricsTable(r) {
  return table(['metric', 'value', 'unit'], r.summary.metrics.map((m) => [m.name, fmt(m.value), unitOf(m.name)]), { id: 'metrics' });
}

async function main() {
  nav('');
  const main = document.getElementById('main');
  const id = param('id');
  let d, hist;
  try {
    schema = await contractSchema();
    d = await api(`/api/runs/${encodeURIComponent(id)}?study=${encodeURIComponent(param('study'))}`);
    hist = await api(`/api/runs/${encodeURIComponent(id)}/history`).then((a) => historyColumns(schema, a), (err) => ({ error: err }));
  } catch (err) { return showError(main, err); }
  const study = studyRow(d.study), run = plainBytes(d.run);
  const ok = run.state === 'RUN_STATE_SUCCEEDED';
  const caption = `run ${run.run_id} (${run.spec.label}): ${ok ? provenance([run.summary]) : 'not succeeded'}`;
  const plots = h('div', { class: 'plots', id: 'plots' });
  const pictures = h('div', { class: 'plots', id: 'pictures' });
  main.replaceChildren(
    h('h1', {}, `Run ${run.spec.label || run.run_id}`), provenanceTable(study, run),
    h('p', {}, ok && run.summary.has_snapshot ? h('a', { id: 'vtk', href: `/download/runs/${run.run_id}.vtp` }, 'VTK snapshot (.vtp, final particle state)') :
      h('span', { class: 'muted' }, 'No VTK snapshot (the study\'s measure.snapshots was off).')),
    h('h2', {}, 'Force history'), plots, h('h2', {}, 'Disturbance pictures'), pictures,
    ok && (run.summary.metrics || []).length ? [h('h2', {}, 'Metrics'), metricsTable(run)] : '',
    h('h2', {}, 'Spec'), h('details', {}, h('summary', {}, 'the run as leased (RunSpec)'), h('pre', {}, JSON.stringify(run.spec, null, 1))),
    ok && run.summary.notes ? h('details', {}, h('summary', {}, 'model notes'), h('pre', {}, run.summary.notes)) : '');
  if (hist.error) showError(plots, hist.error); else histories(plots, schema, hist, run, caption);
  if (ok) runPictures(pictures, run, caption);
  document.body.dataset.loaded = String(Date.now());
}
main();
