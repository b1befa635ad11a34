'use strict';
// Compare: two or more studies on one plot, one series per study (e.g. a gang sweep at two
// fidelities or in two soils), each with its standard errors and provenance in the caption.
let schema = null;

function comparePlot(container, loaded, outputName, axisName) {
  container.replaceChildren();
  window.furrowPlots = [];
  const o = schema.outputs.find((x) => x.name === outputName);
  const all = loaded.flatMap((d) => d.runs);
  const axis = varyingAxes(schema, all).find((a) => a.name === axisName) || varyingAxes(schema, all)[0];
  if (!axis) { container.append(h('p', { class: 'muted' }, 'These studies vary no operating-point or soil axis: nothing to put on an x axis.')); return; }
  const xs = [...new Set(all.map((r) => axisValue(r, axis)))].sort((a, b) => a - b);
  const series = [];
  const captions = [];
  for (const d of loaded) {
    const L = layout(schema, d.runs, axis.name);
    for (const g of L.groups) {
      const y = xs.map(() => null), se = xs.map(() => null);
      g.runs.forEach((r, i) => {
        const v = r && outputValue(r, o);
        if (!v) return;
        const xi = xs.indexOf(L.xAxis ? L.x[i] : axisValue(r, axis));
        y[xi] = v.y; se[xi] = v.se;
      });
      series.push({ label: `${d.study.name} (${d.study.study_id})${g.key ? ' ' + g.key : ''}`, y, se: o.stat ? se : null });
    }
    captions.push(`${d.study.name}: ${provenance(d.runs.filter((r) => r.state === 'RUN_STATE_SUCCEEDED').map((r) => r.summary))}`);
  }
  plot(container, {
    id: `compare:${o.name}`, title: `${o.name} against ${axis.name}: ${loaded.length} studies`,
    xLabel: label(axis.name, axis.unit), yLabel: label(o.name, o.unit), x: xs, series,
    caption: captions.join('. ') + (o.stat ? '. Error bars: ±1 standard error.' : '.'),
  });
}

async function main() {
  nav('/compare');
  const main = document.getElementById('main');
  const ids = param('ids').split(',').filter(Boolean);
  let list, loaded;
  try {
    schema = await contractSchema();
    list = (await api('/api/studies')).studies;
    loaded = await Promise.all(ids.map(async (id) => studyView(schema, await api(`/api/studies/${encodeURIComponent(id)}`))));
  } catch (err) { return showError(main, err); }
  const picker = h('fieldset', { id: 'picker' }, h('legend', {}, 'studies'),
    list.map((s) => h('label', { style: 'display:block' },
      h('input', { type: 'checkbox', value: s.study_id, checked: ids.includes(s.study_id) }),
      ` ${s.name} (${s.study_id}, ${enumText(s.fidelity)}, ${enumText(s.state)})`)),
    h('button', { onclick: () => {
      const chosen = [...main.querySelectorAll('#picker input:checked')].map((e) => e.value);
      location.href = `/compare?ids=${chosen.join(',')}&output=${outSel.value}`;
    } }, 'compare'));
  const measuredOuts = schema.outputs.filter((o) => loaded.some((d) => measured(d.runs, o)));
  const outSel = h('select', { id: 'output' }, (measuredOuts.length ? measuredOuts : schema.outputs).map((o) =>
    h('option', { value: o.name, selected: o.name === param('output') }, label(o.name, o.unit))));
  const allRuns = loaded.flatMap((d) => d.runs);
  const axSel = h('select', { id: 'axis' }, varyingAxes(schema, allRuns).map((a) => h('option', { value: a.name }, a.name)));
  const box = h('div', { class: 'plots', id: 'plots' });
  main.replaceChildren(h('h1', {}, 'Compare studies'), picker,
    loaded.length ? h('p', {}, 'output ', outSel, ' against ', axSel) : h('p', { class: 'muted' }, 'Pick two or more studies.'), box);
  const draw = () => comparePlot(box, loaded, outSel.value, axSel.value);
  outSel.addEventListener('change', draw); axSel.addEventListener('change', draw);
  if (loaded.length) draw();
  document.body.dataset.loaded = String(Date.now());
}
main();
