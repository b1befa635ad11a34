'use strict';
// Plots: uPlot (node_modules/uplot, served by the dashboard: no CDN) with its own nice ticks and
// drag-to-zoom, plus error bars drawn from each series' standard errors. Every plot has units in
// its axis labels and a caption with the fidelity, seed and model version of its numbers.
// window.furrowPlots lists each plot's uPlot instance: the browser test reads the points drawn.

window.furrowPlots = [];
const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];

// Vertical bars of +- se around each point; se arrays ride along in opts.errorBars[seriesIndex].
function errorBarsPlugin(errorBars) {
  return { hooks: { draw: (u) => {
    const ctx = u.ctx;
    ctx.save();
    ctx.lineWidth = 1.5 * devicePixelRatio;
    for (const [si, se] of Object.entries(errorBars)) {
      const s = u.series[si];
      if (!s.show || !se) continue;
      ctx.strokeStyle = s._stroke || s.stroke;
      const xs = u.data[0];
      const ys = u.data[si];
      for (let i = 0; i < xs.length; i++) {
        if (ys[i] === null || ys[i] === undefined || !se[i]) continue;
        const x = u.valToPos(xs[i], 'x', true);
        const y0 = u.valToPos(ys[i] - se[i], s.scale, true);
        const y1 = u.valToPos(ys[i] + se[i], s.scale, true);
        const cap = 4 * devicePixelRatio;
        ctx.beginPath();
        ctx.moveTo(x, y0); ctx.lineTo(x, y1);
        ctx.moveTo(x - cap, y0); ctx.lineTo(x + cap, y0);
        ctx.moveTo(x - cap, y1); ctx.lineTo(x + cap, y1);
        ctx.stroke();
      }
    }
    ctx.restore();
  } } };
}

// spec: { id, title, xLabel, yLabel, caption, x: [...], series: [{ label, y, se, line, dash }] ,
//         xValues: optional tick labels for a categorical x, dense: a long series (no x margin,
//         no point markers), plugins: more uPlot plugins }
function plot(container, spec) {
  const fig = h('figure', { class: 'plot', 'data-plot-id': spec.id });
  const holder = h('div', {});
  fig.append(h('h3', {}, spec.title), holder, h('figcaption', {}, spec.caption));
  container.append(fig);
  const errorBars = {};
  const series = [{ label: spec.xLabel, value: (u, v) => (v === null ? '' : spec.xValues ? spec.xValues[v] ?? v : fmt(v)) }];
  spec.series.forEach((s, i) => {
    const color = s.color || PALETTE[i % PALETTE.length];
    series.push({ label: s.label, stroke: color, width: s.line === false ? 0 : 1.5,
                  dash: s.dash, spanGaps: true, value: (u, v) => fmt(v),
                  points: { show: !spec.dense, size: s.line === false ? 9 : 6, fill: color, stroke: color } });
    if (s.se) errorBars[i + 1] = s.se;
  });
  // Pad the y range so that the error bars fit inside the plot.
  let lo = Infinity, hi = -Infinity;
  spec.series.forEach((s) => s.y.forEach((y, i) => {
    if (y === null || y === undefined) return;
    const e = (s.se && s.se[i]) || 0;
    lo = Math.min(lo, y - e); hi = Math.max(hi, y + e);
  }));
  const yRange = (u, min, max) => {
    if (!Number.isFinite(lo)) return [min, max];
    const pad = (hi - lo) * 0.08 || Math.abs(hi) * 0.1 || 1;
    return uPlot.rangeNum(lo - pad, hi + pad, 0, true);
  };
  // uPlot asks for the x range with the data's extremes (null before it has data); points plots
  // get a margin so that the first and last error bars are not on the frame.
  const finite = spec.x.filter((v) => Number.isFinite(v));
  const xLo = Math.min(...finite), xHi = Math.max(...finite);
  const xRange = (u, min, max) => {
    if (min === null || max === null) { min = xLo; max = xHi; }
    if (min === max) return [min - 1, max + 1];
    const pad = spec.dense ? 0 : (max - min) * 0.05;
    return [min - pad, max + pad];
  };
  const opts = {
    width: 480, height: 280,
    scales: { x: { time: false, range: xRange }, y: { range: yRange } },
    axes: [
      { label: spec.xLabel, values: spec.xValues ? (u, vals) => vals.map((v) => spec.xValues[v] ?? '') : undefined,
        splits: spec.xValues ? () => spec.xValues.map((_, i) => i) : undefined },
      { label: spec.yLabel, size: 70 },
    ],
    series,
    cursor: { drag: { x: true, y: true, uni: 20 } },
    plugins: [errorBarsPlugin(errorBars), ...(spec.plugins || [])],
  };
  const u = new uPlot(opts, [spec.x, ...spec.series.map((s) => s.y)], holder);
  window.furrowPlots.push({ id: spec.id, title: spec.title, caption: spec.caption, uplot: u,
                            series: spec.series.map((s) => ({ label: s.label, se: s.se || null, kind: s.kind || 'furrow' })) });
  return u;
}
