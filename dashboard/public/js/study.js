'use strict';
// A study: each measured output against the axis its runs vary, with +-1 standard error bars and
// the reference numbers of the visible datasets at the matching points; the runs table (live over
// WatchStudy); the server's analysis (trends, validation, loop); the CSV download; the spec.
let schema = null;
let data = null;
const MAX_SERIES = 8;  // more series than this on one plot are unreadable

function plots(container, xAxisName) {
  const { study, runs, references } = data;
  container.replaceChildren();
  if (study.kind === 'STUDY_KIND_LOOP') {
    container.append(h('p', { class: 'muted' }, 'A loop study\'s runs are the loop\'s evidence (baseline, replicate beds, sensitivity probes, fits): its report is below, each run in the table.'));
    return;
  }
  const L = layout(schema, runs, xAxisName);
  if (L.groups.length > MAX_SERIES) {
    container.append(h('p', { class: 'muted' }, `Against ${L.xAxis.name} the runs fall into ${L.groups.length} series (the other axes they vary): too many for one plot; choose another x axis.`));
    return;
  }
  const succeeded = runs.filter((r) => r.state === 'RUN_STATE_SUCCEEDED').map((r) => r.summary);
  for (const o of schema.outputs) {
    const refs = references.filter((f) => f.output === o.name);
    if (!measured(runs, o) && !refs.length) continue;
    const series = L.groups.map((g) => {
      const vals = g.runs.map((r) => (r ? outputValue(r, o) : null));
      return { label: `furrow${g.key ? ' ' + g.key : ''}`, y: vals.map((v) => (v ? v.y : null)),
               se: o.stat ? vals.map((v) => (v ? v.se : null)) : null, kind: 'furrow' };
    });
    // One reference series per dataset (and per series of runs), at the x of the run each row
    // matches (several runs may match one row: it is drawn once per series). A dataset may give two numbers at one point (the
    // study's two vertical forces at gang 10): the second goes to a second series of it.
    const byDataset = new Map();
    const seen = new Set();
    for (const f of refs) {
      const gi = L.groups.findIndex((g) => g.runs.some((r) => r && r.run_id === f.run_id));
      const xi = L.groups[gi].runs.findIndex((r) => r && r.run_id === f.run_id);
      const id = `${f.dataset_id}|${f.row_id}|${gi}|${xi}|${f.value}`;
      if (seen.has(id)) continue;
      seen.add(id);
      const base = `${f.dataset}${L.groups[gi].key ? ' ' + L.groups[gi].key : ''}`;
      let key = base;
      for (let k = 2; byDataset.has(key) && byDataset.get(key).y[xi] !== null; k++) key = `${base} (${k})`;
      if (!byDataset.has(key)) byDataset.set(key, { y: L.x.map(() => null), se: L.x.map(() => null) });
      byDataset.get(key).y[xi] = f.value;
      byDataset.get(key).se[xi] = f.se;
    }
    for (const [key, s] of byDataset) {
      series.push({ label: `reference: ${key}`, y: s.y, se: s.se, line: false, color: '#000', kind: 'reference' });
    }
    const xl = L.xAxis ? label(L.xAxis.name, L.xAxis.unit) : 'run';
    plot(container, {
      id: `${study.study_id}:${o.name}`, title: `${o.name} against ${L.xAxis ? L.xAxis.name : 'run'}`,
      xLabel: xl, yLabel: label(o.name, o.unit), x: L.x, xValues: L.xValues, series,
      caption: `${study.name}: ${provenance(succeeded)}. ` +
        (o.stat ? 'Error bars: ±1 standard error of the windowed mean (block averages). ' : 'A single value per run (no standard error). ') +
        (byDataset.size ? `Black points: ${[...new Set(refs.map((f) => f.dataset))].join(', ')} (datasets the server holds), ±1 standard error where the dataset gives one.` :
          'No visible dataset has a row at these points.'),
    });
  }
}

// Who ran it: the worker, or for a run completed from the store the run that was simulated.
function workerText(r) {
  return r.worker || (r.reused_from ? `reused from ${r.reused_from}` : '');
}

function runsTable(study, runs) {
  const outs = schema.outputs.filter((o) => measured(runs, o));
  const head = ['run', 'label', 'state', 'progress', 'attempts', 'worker',
    ...outs.map((o) => label(o.name, o.unit)), 'fidelity', 'seed', 'model'];
  const t = h('table', { id: 'runs' }, h('thead', {}, h('tr', {}, head.map((c) => h('th', {}, c)))));
  const body = h('tbody', {});
  for (const r of runs) {
    const s = r.summary;
    const ok = r.state === 'RUN_STATE_SUCCEEDED';
    body.append(h('tr', { 'data-run-id': r.run_id },
      h('td', {}, h('a', { href: `/run?id=${r.run_id}&study=${study.study_id}` }, r.run_id)),
      h('td', {}, r.spec.label), h('td', { class: `state state-${enumText(r.state)}` }, enumText(r.state)),
      h('td', { class: 'num progress' }, `${Math.round(100 * r.progress)} %`),
      h('td', { class: 'num attempts' }, r.attempts), h('td', { class: 'worker' }, workerText(r)),
      outs.map((o) => { const v = outputValue(r, o); return h('td', { class: 'num' }, v ? (o.stat ? `${fmt(v.y)} ± ${fmt(v.se, 2)}` : fmt(v.y)) : ''); }),
      h('td', {}, ok ? s.fidelity : ''), h('td', { class: 'num' }, ok ? s.seed : ''), h('td', {}, ok ? s.model_version : '')));
  }
  t.append(body);
  return t;
}

// Validation: simulated against measured per output, the line where they agree.
function parityPlots(v) {
  const box = h('div', { class: 'plots', id: 'validation-plots' });
  for (const output of [...new Set(v.rows.map((r) => r.output))]) {
    const o = schema.outputs.find((x) => x.name === output) || { name: output, unit: '' };
    const rows = v.rows.filter((r) => r.output === output).sort((a, b) => a.measured - b.measured);
    const x = rows.map((r) => r.measured);
    plot(box, {
      id: `validation:${output}`, title: `${output}: simulated against measured`,
      xLabel: `measured ${label(output, o.unit)}`, yLabel: `simulated ${label(output, o.unit)}`, x,
      series: [{ label: 'furrow', y: rows.map((r) => r.simulated), se: rows.map((r) => r.simulated_se), line: false },
               { label: 'simulated = measured', y: x, color: '#999', dash: [4, 4] }],
      caption: `${v.dataset || v.dataset_id}: fidelity ${v.fidelity} · seed ${v.seed} · model ${(v.model_versions || []).join(', ')}. ` +
        'Error bars: ±1 standard error of the simulated value; a mean row is the mean of its points\' runs.',
    });
  }
  return box;
}

// The loop's normalised residuals against each operating variable the data vary, before and
// after the effect it added (contract.js, loopResiduals): what the effect explained, and where.
function residualPlots(report) {
  const box = h('div', { class: 'plots', id: 'loop-residuals' });
  for (const r of loopResiduals(report)) {
    const series = [{ label: 'before', y: r.before, line: false }];
    if (r.after) series.push({ label: `after (${report.added_effect || 'nothing added'})`, y: r.after, line: false });
    series.push({ label: 'zero', y: r.x.map(() => 0), color: '#999', dash: [4, 4] });
    plot(box, {
      id: `loop:${r.output}:${r.variable}`, title: `${r.output}: residual against ${r.variable}`,
      xLabel: label(r.variable, unitOf(r.variable)), yLabel: 'residual / σ', x: r.x, series,
      caption: `Loop at fidelity ${report.fidelity}, dataset ${report.dataset || ''}: one point per row and output; residual / σ = (measured - model) / σ, σ the row's measurement and model uncertainty together.`,
    });
  }
  return box;
}

// A standalone report's runs (`furrow report`): the force histories and pictures it carries for
// its first runs (the live page has them on each run's page).
function embeddedRuns(runs) {
  if (!window.FURROW_EMBED) return [];
  const out = [];
  for (const r of runs) {
    const hist = window.FURROW_EMBED.answers[`/api/runs/${r.run_id}/history`];
    if (!hist || r.state !== 'RUN_STATE_SUCCEEDED') continue;
    const caption = `run ${r.run_id} (${r.spec.label}): ${provenance([r.summary])}`;
    const box = h('div', { class: 'plots', 'data-run-id': r.run_id });
    histories(box, schema, historyColumns(schema, hist), r, caption, HISTORY_GROUPS.slice(0, 1));
    runPictures(box, r, caption);
    out.push(h('h3', {}, `Run ${r.spec.label || r.run_id}: force history and disturbance pictures`), box);
  }
  if (out.length) out.unshift(h('h2', {}, 'The first runs'));
  return out;
}

function analysisSections(a) {
  const out = [];
  if (a.trends && a.trends.length) {
    out.push(h('h2', {}, 'Trends (the server\'s least-squares fits)'),
      h('p', { class: 'muted' }, `Fitted to the succeeded runs above: fidelity ${a.fidelity} · seed ${a.seed} · model ${(a.model_versions || []).join(', ')}.`),
      table(['output', 'axis', 'at', 'slope (output unit per axis unit)', 'r²', 'n'],
        a.trends.map((t) => [t.output, t.axis, JSON.stringify(t.at), t.linear ? fmt(t.linear.coefficients[1]) : '',
                             t.linear ? fmt(t.linear.r2, 3) : '', t.linear ? t.linear.n : ''])));
  }
  if (a.validation) {
    const v = a.validation;
    out.push(h('h2', {}, `Validation against ${v.dataset || v.dataset_id || ''}`),
      h('p', { class: 'muted' }, `status ${v.status}; fidelity ${v.fidelity} · seed ${v.seed} · model ${(v.model_versions || []).join(', ')}; residual = measured - simulated`));
    if (v.rows && v.rows.length) out.push(parityPlots(v));
    if (v.outputs) out.push(table(['output', 'n', 'rmse', 'mean abs. rel. error', 'χ²/dof'],
      v.outputs.map((o) => [o.output, o.n, fmt(o.rmse), fmt(o.mare, 3), fmt(o.chi2_per_dof, 3)])));
    if (v.rows) out.push(table(['row', 'tool', 'output', 'measured', 'uncertainty (source)', 'simulated ± se', 'residual', 'normalised', 'run'],
      v.rows.map((r) => [r.row_id || r.row, r.tool, r.output, fmt(r.measured), `${fmt(r.uncertainty)} (${r.uncertainty_source})`,
        `${fmt(r.simulated)} ± ${fmt(r.simulated_se, 2)}`, fmt(r.residual), fmt(r.normalised_residual, 3), r.run_id || (r.run_ids || []).join(' ')])));
    if (v.reason) out.push(h('p', { class: 'error' }, v.reason));
  }
  if (a.loop) {
    out.push(h('h2', {}, 'Loop'), h('p', {}, `status ${a.loop.status}${a.loop.batches !== undefined ? `, ${a.loop.batches} batches` : ''}`));
    if (a.loop.reason) out.push(h('p', { class: 'error' }, a.loop.reason));
    if (a.loop.report) out.push(residualPlots(a.loop.report));
    if (a.loop.markdown) out.push(h('pre', { id: 'loop-report' }, a.loop.markdown));
  }
  for (const k of ['calibration', 'rankings']) {
    if (a[k]) out.push(h('h2', {}, k), h('pre', {}, JSON.stringify(a[k], null, 1)));
  }
  return out;
}

function render(main) {
  const { study, runs } = data;
  const vary = varyingAxes(schema, runs);
  const axisSel = h('select', { id: 'x-axis' }, vary.map((a) => h('option', { value: a.name }, a.name)));
  const plotBox = h('div', { class: 'plots', id: 'plots' });
  axisSel.addEventListener('change', () => { window.furrowPlots = []; plots(plotBox, axisSel.value); });
  main.replaceChildren(
    h('h1', {}, study.name),
    h('p', {}, `${study.study_id} · ${enumText(study.kind)} · owner ${study.owner || '(none)'} · created ${when(study.created_unix_ms)} · `,
      h('span', { id: 'study-state', class: `state-${enumText(study.state)}` }, enumText(study.state)),
      ' · ', h('span', { id: 'study-progress' }, `${study.runs_done}/${study.runs_total} runs done`),
      study.runs_failed ? `, ${study.runs_failed} failed` : '',
      study.runs_reused ? `, ${study.runs_reused} reused from the store` : ''),
    h('p', {}, `requested: fidelity ${enumText(study.fidelity)} · seed ${study.seed} · priority ${study.priority}. `,
      window.FURROW_EMBED ? '' : [h('a', { href: `/download/studies/${study.study_id}.csv`, id: 'csv' }, 'results CSV'), ' · ',
        h('a', { href: `/compare?ids=${study.study_id}` }, 'compare with…'), ' · ',
        h('span', { class: 'muted' }, `one file that opens offline: furrow report ${study.study_id} -o ${study.study_id}.html`)]),
    vary.length > 1 && study.kind !== 'STUDY_KIND_LOOP' ? h('p', {}, 'x axis: ', axisSel) : '',
    plotBox,
    h('h2', {}, 'Runs'), runsTable(study, runs),
    ...embeddedRuns(runs),
    ...analysisSections(study.analysis),
    h('h2', {}, 'Spec'), h('details', {}, h('summary', {}, 'the study as submitted (StudySpec)'), h('pre', {}, JSON.stringify(study.spec, null, 1))));
  plots(plotBox, vary[0] && vary[0].name);
}

function live(main, id) {
  if (window.FURROW_EMBED) return;  // a standalone report is a picture of one moment
  const es = new EventSource(`/api/studies/${id}/events`);
  es.addEventListener('run', (ev) => {
    const r = JSON.parse(ev.data);
    const row = main.querySelector(`tr[data-run-id="${r.run_id}"]`);
    if (!row) return;
    row.querySelector('.state').textContent = enumText(r.state);
    row.querySelector('.state').className = `state state-${enumText(r.state)}`;
    row.querySelector('.progress').textContent = `${Math.round(100 * r.progress)} %`;
    row.querySelector('.worker').textContent = workerText(r);
    row.querySelector('.attempts').textContent = r.attempts;
  });
  es.addEventListener('study', async (ev) => {
    const s = JSON.parse(ev.data);
    main.querySelector('#study-progress').textContent = `${s.runs_done}/${s.runs_total} runs done`;
    if (s.state !== data.study.state) {
      // A finished study has its summaries and analysis: reload them.
      data = studyView(schema, await api(`/api/studies/${id}`));
      window.furrowPlots = [];
      render(main);
      document.body.dataset.loaded = String(Date.now());
    }
  });
  es.addEventListener('end', () => es.close());
  es.addEventListener('failure', (ev) => { es.close(); console.warn('watch ended', ev.data); });
}

async function main() {
  nav('');
  const main = document.getElementById('main');
  const id = param('id');
  try {
    schema = await contractSchema();
    data = studyView(schema, await api(`/api/studies/${encodeURIComponent(id)}`));
  } catch (err) { return showError(main, err); }
  render(main);
  document.body.dataset.loaded = String(Date.now());
  live(main, id);
}
main();
