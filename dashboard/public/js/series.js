'use strict';
// From a study's runs to plot series: which axis the runs vary (the x), how the other varying
// axes split them into series, and each output's means and standard errors. Shared by the study
// and compare pages.

function axisValue(run, axis) {
  const v = run.spec[axis.path[0]] ? run.spec[axis.path[0]][axis.path[1]] : null;
  return v === null || v === undefined ? null : Number(v);
}

// The axes whose value differs between the runs, in the contract's order.
function varyingAxes(schema, runs) {
  return schema.axes.filter((a) => new Set(runs.map((r) => axisValue(r, a))).size > 1);
}

function outputValue(run, output) {
  if (run.state !== 'RUN_STATE_SUCCEEDED' || !run.summary) return null;
  const v = run.summary[output.name];
  if (v === null || v === undefined) return null;
  return output.stat ? { y: v.mean, se: v.standard_error } : { y: v, se: null };
}

// An output is plotted when some run measured it: proto3 leaves an unmeasured double at 0 (the
// disc's vane torques), so all-zero means "not measured".
function measured(runs, output) {
  return runs.some((r) => { const v = outputValue(r, output); return v && v.y !== 0; });
}

function effectsText(model) {
  const e = (model && model.effects) || [];
  return e.length ? e.map((x) => `${x.effect.replace(/^EFFECT_/, '').toLowerCase()}=${fmt(x.value)}`).join(' ') : 'baseline model';
}

function toolText(tool) {
  if (!tool || !tool.kind) return '?';
  return tool.kind === 'hoe' ? `hoe:${tool.hoe.preset || 'custom'}` : tool.kind === 'mesh' ? `mesh:${tool.mesh.name}` : tool.kind;
}

// -> { xAxis (null: categorical by run), xValues (labels when categorical), x: [...],
//      groups: [{ key, runs: [run per x index or null] }] }
function layout(schema, runs, xAxisName) {
  const vary = varyingAxes(schema, runs);
  const xAxis = vary.find((a) => a.name === xAxisName) || vary[0] || null;
  if (!xAxis) {
    // Nothing varies (a comparison of tools at one point): one x slot per run.
    return { xAxis: null, xValues: runs.map((r) => `${r.index}: ${r.spec.label || toolText(r.spec.tool)}`),
             x: runs.map((_, i) => i), groups: [{ key: '', runs }] };
  }
  const others = vary.filter((a) => a !== xAxis);
  // Runs at one point that differ otherwise (a loop's replicate seeds, its effect settings and
  // purposes) are separate series; among those, only what differs between runs names them.
  const extras = [['seed', (r) => `seed ${r.spec.seed}`],
    ['effects', (r) => effectsText(r.spec.model)], ['purpose', (r) => r.loop_purpose || '']]
    .filter(([, f]) => new Set(runs.map(f)).size > 1);
  const xs = [...new Set(runs.map((r) => axisValue(r, xAxis)))].sort((a, b) => a - b);
  const groups = new Map();
  for (const r of runs) {
    const parts = others.map((a) => `${a.name}=${fmt(axisValue(r, a))}${a.unit ? ' ' + a.unit : ''}`)
      .concat(extras.map(([, f]) => f(r)).filter(Boolean));
    const base = parts.join(', ');
    const xi = xs.indexOf(axisValue(r, xAxis));
    // Equal in every respect (a validation dataset's two rows at one point): a second series.
    let key = base;
    for (let n = 2; groups.has(key) && groups.get(key)[xi]; n++) key = `${base}${base ? ' ' : ''}#${n}`;
    if (!groups.has(key)) groups.set(key, xs.map(() => null));
    groups.get(key)[xi] = r;
  }
  return { xAxis, xValues: null, x: xs, groups: [...groups].map(([key, rs]) => ({ key, runs: rs })) };
}
