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

// Shades the steady window (the steps the summary's means are over) on a history plot.
function windowPlugin(x0, x1) {
  return { hooks: { drawClear: (u) => {
    if (x0 === null) return;
    const a = u.valToPos(x0, 'x', true), b = u.valToPos(x1, 'x', true);
    u.ctx.save(); u.ctx.fillStyle = 'rgba(120, 180, 100, 0.15)';
    u.ctx.fillRect(a, u.bbox.top, b - a, u.bbox.height); u.ctx.restore();
  } } };
}

function histories(container, hist, r, caption) {
  const cols = hist.samples;
  if (!cols.step.length) { container.append(h('p', { class: 'muted' }, 'No stored history (the run has not succeeded, or kept none).')); return; }
  const s = r.summary || {};
  const stepAt = (step) => { const i = cols.step.indexOf(Number(step)); return i < 0 ? null : cols.time_s[i]; };
  const w0 = stepAt(s.window_first_step), w1 = stepAt(s.window_last_step);
  const unit = (n) => (schema.sampleFields.find((f) => f.name === n) || {}).unit;
  // One unit per plot: the forces together, torque and spin apart.
  const groups = [['Forces on the tool', ['draft_n', 'vertical_n', 'lateral_n']], ['Torque on the tool', ['torque_nm']],
                  ['Tool spin', ['spin_rad_s']]];
  for (const [title, names] of groups) {
    const present = names.filter((n) => cols[n] && cols[n].some((v) => v !== 0));
    if (!present.length) continue;
    plot(container, {
      id: `${r.run_id}:history:${names[0]}`, title: `${title} against time (attempt ${hist.attempt})`,
      xLabel: label('time_s', unit('time_s')), dense: true, plugins: [windowPlugin(w0, w1)],
      yLabel: label(present.join(', '), unit(present[0])),
      x: cols.time_s, series: present.map((n) => ({ label: label(n, unit(n)), y: cols[n] })),
      caption: `${caption}. ${cols.step.length} samples; shaded: the steady window the summary's means are over` +
        (w0 === null ? ' (not among the samples)' : ` (${fmt(w0)} .. ${fmt(w1)} s)`) + '. Drag to zoom, double-click to reset.',
    });
  }
}

function profile(container, r, caption) {
  const s = r.summary;
  if (!s || !s.furrow_profile_x_m || !s.furrow_profile_x_m.length) return;
  const mm = (a) => a.map((v) => v * 1000);
  plot(container, {
    id: `${r.run_id}:profile`, title: 'Furrow cross-section: surface before and after',
    xLabel: 'x across travel (mm)', yLabel: 'surface height z (mm)', x: mm(s.furrow_profile_x_m),
    series: [{ label: 'before', y: mm(s.furrow_profile_before_z_m), dash: [5, 4] }, { label: 'after', y: mm(s.furrow_profile_after_z_m) }],
    caption: `${caption}. Averaged over y = ${fmt(s.profile_y_lo_m * 1000)} .. ${fmt(s.profile_y_hi_m * 1000)} mm; the tool path at x = ${fmt(s.tool_path_x_m * 1000)} mm.`,
  });
}

async function main() {
  nav('');
  const main = document.getElementById('main');
  const id = param('id');
  let d, hist;
  try {
    schema = await api('/api/schema');
    d = await api(`/api/runs/${encodeURIComponent(id)}?study=${encodeURIComponent(param('study'))}`);
    hist = await api(`/api/runs/${encodeURIComponent(id)}/history`).catch((err) => ({ error: err }));
  } catch (err) { return showError(main, err); }
  const { study, run } = d;
  const ok = run.state === 'RUN_STATE_SUCCEEDED';
  const caption = `run ${run.run_id} (${run.spec.label}): ${ok ? provenance([run.summary]) : 'not succeeded'}`;
  const plots = h('div', { class: 'plots', id: 'plots' });
  const pictures = h('div', { class: 'plots', id: 'pictures' });
  main.replaceChildren(
    h('h1', {}, `Run ${run.spec.label || run.run_id}`), provenanceTable(study, run),
    h('p', {}, ok && run.summary.has_snapshot ? h('a', { id: 'vtk', href: `/download/runs/${run.run_id}.vtp` }, 'VTK snapshot (.vtp, final particle state)') :
      h('span', { class: 'muted' }, 'No VTK snapshot (the study\'s measure.snapshots was off).')),
    h('h2', {}, 'Force history'), plots, h('h2', {}, 'Disturbance pictures'), pictures,
    h('h2', {}, 'Spec'), h('details', {}, h('summary', {}, 'the run as leased (RunSpec)'), h('pre', {}, JSON.stringify(run.spec, null, 1))),
    ok && run.summary.notes ? h('details', {}, h('summary', {}, 'model notes'), h('pre', {}, run.summary.notes)) : '');
  if (hist.error) showError(plots, hist.error); else histories(plots, hist, run, caption);
  if (ok) {
    profile(pictures, run, caption);
    for (const f of [topView(run, caption),
      section(run, 'running_section', 'Running section along the tool path, tool mid-way', caption),
      section(run, 'after_section', 'Section across the furrow after the pass', caption)]) if (f) pictures.append(f);
  }
  document.body.dataset.loaded = String(Date.now());
}
main();
