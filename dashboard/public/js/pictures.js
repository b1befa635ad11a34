'use strict';
// The disturbance pictures of a run (docs/measurements.md, "Pictures") drawn on canvases: the top
// view of disturbed soil with the tool path, and the particle sections with the tool's outline.
// The furrow cross-section profile is a uPlot line plot (run.js). Axes in mm, as the study's
// figures; every picture captioned with its run's provenance.

const MM = 1000;

function frame(title, caption, width, height) {
  const c = h('canvas', { class: 'picture', width, height });
  const fig = h('figure', { class: 'plot' }, h('h3', {}, title), c, h('figcaption', { style: `max-width:${width}px` }, caption));
  return { fig, ctx: c.getContext('2d') };
}

// World box -> canvas with equal scales on both axes, margins for the tick labels.
function mapper(x0, x1, y0, y1, width, height, margin = 44) {
  const s = Math.min((width - 2 * margin) / (x1 - x0), (height - 2 * margin) / (y1 - y0));
  return { s, X: (x) => margin + (x - x0) * s, Y: (y) => height - margin - (y - y0) * s };
}

function axesMm(ctx, m, x0, x1, y0, y1, xName, yName) {
  ctx.strokeStyle = '#888'; ctx.fillStyle = '#333'; ctx.font = '11px sans-serif';
  ctx.strokeRect(m.X(x0), m.Y(y1), (x1 - x0) * m.s, (y1 - y0) * m.s);
  const ticks = (a, b) => { const st = niceStep((b - a) / 5); const out = []; for (let v = Math.ceil(a / st) * st; v <= b + 1e-12; v += st) out.push(v); return out; };
  for (const v of ticks(x0, x1)) ctx.fillText(String(Math.round(v * MM)), m.X(v) - 8, m.Y(y0) + 14);
  for (const v of ticks(y0, y1)) ctx.fillText(String(Math.round(v * MM)), m.X(x0) - 36, m.Y(v) + 4);
  ctx.fillText(`${xName} (mm)`, m.X((x0 + x1) / 2) - 20, m.Y(y0) + 30);
  ctx.save(); ctx.translate(m.X(x0) - 38, m.Y((y0 + y1) / 2) + 20); ctx.rotate(-Math.PI / 2); ctx.fillText(`${yName} (mm)`, 0, 0); ctx.restore();
}

function niceStep(raw) {
  const p = 10 ** Math.floor(Math.log10(raw));
  for (const k of [1, 2, 2.5, 5, 10]) if (k * p >= raw) return k * p;
  return 10 * p;
}

// Top view: each cell's disturbed fraction (0 white .. 1 dark green), the tool path dashed.
function topView(run, caption) {
  const s = run.summary, t = s.top_view;
  if (!t || !t.nx || !t.ny) return null;
  const x1 = t.x0_m + t.nx * t.cell_m, y1 = t.y0_m + t.ny * t.cell_m;
  const { fig, ctx } = frame('Top view: disturbed fraction of each soil column',
    `${caption}. Cells of ${fmt(t.cell_m * MM)} mm; colour: disturbed / all particles in the column, 0 (white) to 1 (green); dashed: the tool path. Travel along +y.`, 420, 520);
  const m = mapper(t.x0_m, x1, t.y0_m, y1, 420, 520);
  for (let iy = 0; iy < t.ny; iy++) {
    for (let ix = 0; ix < t.nx; ix++) {
      const f = t.disturbed_fraction[iy * t.nx + ix] || 0;
      ctx.fillStyle = `rgb(${Math.round(255 - 190 * f)}, ${Math.round(255 - 100 * f)}, ${Math.round(255 - 190 * f)})`;
      ctx.fillRect(m.X(t.x0_m + ix * t.cell_m), m.Y(t.y0_m + (iy + 1) * t.cell_m), t.cell_m * m.s + 0.5, t.cell_m * m.s + 0.5);
    }
  }
  ctx.setLineDash([6, 4]); ctx.strokeStyle = '#c00'; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.moveTo(m.X(s.tool_path_x_m), m.Y(Math.max(t.y0_m, s.travel_start_y_m)));
  ctx.lineTo(m.X(s.tool_path_x_m), m.Y(Math.min(y1, s.travel_end_y_m))); ctx.stroke(); ctx.setLineDash([]); ctx.lineWidth = 1;
  axesMm(ctx, m, t.x0_m, x1, t.y0_m, y1, 'x', 'y');
  return fig;
}

// A particle section: one circle per particle in the slab (red: disturbed), the tool outline black.
function section(run, key, title, caption) {
  const c = run.summary[key];
  if (!c || !c.u_m || !c.u_m.length) return null;
  let u0 = Infinity, u1 = -Infinity, z0 = Infinity, z1 = -Infinity;
  c.u_m.forEach((u, i) => { const r = c.r_m[i]; u0 = Math.min(u0, u - r); u1 = Math.max(u1, u + r); z0 = Math.min(z0, c.z_m[i] - r); z1 = Math.max(z1, c.z_m[i] + r); });
  for (let i = 0; i + 3 < c.tool_segments_m.length; i += 4) {
    u0 = Math.min(u0, c.tool_segments_m[i], c.tool_segments_m[i + 2]); u1 = Math.max(u1, c.tool_segments_m[i], c.tool_segments_m[i + 2]);
    z1 = Math.max(z1, c.tool_segments_m[i + 1], c.tool_segments_m[i + 3]);
  }
  const W = 640, H = 360;
  const axis = c.plane_axis === 0 ? ['y', 'x'] : ['x', 'y'];
  const { fig, ctx } = frame(title, `${caption}. Slab |${axis[1]} - ${fmt(c.plane_m * MM)} mm| ≤ ${fmt(c.half_thickness_m * MM)} mm at t = ${fmt(c.time_s)} s; red: displaced more than the threshold; black: the tool.`, W, H);
  const m = mapper(u0, u1, z0, z1, W, H);
  c.u_m.forEach((u, i) => {
    ctx.beginPath(); ctx.arc(m.X(u), m.Y(c.z_m[i]), Math.max(1, c.r_m[i] * m.s), 0, 2 * Math.PI);
    ctx.fillStyle = c.disturbed[i] ? '#d9534f' : '#c8b88a'; ctx.fill();
  });
  ctx.strokeStyle = '#000'; ctx.lineWidth = 2; ctx.beginPath();
  for (let i = 0; i + 3 < c.tool_segments_m.length; i += 4) {
    ctx.moveTo(m.X(c.tool_segments_m[i]), m.Y(c.tool_segments_m[i + 1]));
    ctx.lineTo(m.X(c.tool_segments_m[i + 2]), m.Y(c.tool_segments_m[i + 3]));
  }
  ctx.stroke(); ctx.lineWidth = 1;
  axesMm(ctx, m, u0, u1, z0, z1, axis[0], 'z');
  return fig;
}
