'use strict';
// A run's plots, shared by the run page and a study's standalone report (`furrow report`): the
// force histories against time with the steady window shaded (zoom: drag; reset: double-click),
// and the disturbance pictures (the furrow cross-section here, the rest in pictures.js).

// One unit per plot: the forces together, torque and spin apart.
const HISTORY_GROUPS = [['Forces on the tool', ['draft_n', 'vertical_n', 'lateral_n']], ['Torque on the tool', ['torque_nm']],
                        ['Tool spin', ['spin_rad_s']]];

// Shades the steady window (the steps the summary's means are over) on a history plot.
function windowPlugin(x0, x1) {
  return { hooks: { drawClear: (u) => {
    if (x0 === null) return;
    const a = u.valToPos(x0, 'x', true), b = u.valToPos(x1, 'x', true);
    u.ctx.save(); u.ctx.fillStyle = 'rgba(120, 180, 100, 0.15)';
    u.ctx.fillRect(a, u.bbox.top, b - a, u.bbox.height); u.ctx.restore();
  } } };
}

// The force histories of a run, one plot per unit (groups: which of them).
function histories(container, schema, hist, r, caption, groups = HISTORY_GROUPS) {
  const cols = hist.samples;
  if (!cols.step.length) { container.append(h('p', { class: 'muted' }, 'No stored history (the run has not succeeded, or kept none).')); return; }
  const s = r.summary || {};
  const stepAt = (step) => { const i = cols.step.indexOf(Number(step)); return i < 0 ? null : cols.time_s[i]; };
  const w0 = stepAt(s.window_first_step), w1 = stepAt(s.window_last_step);
  const unit = (n) => (schema.sampleFields.find((f) => f.name === n) || {}).unit;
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

// Every disturbance picture of a succeeded run the summary carries.
function runPictures(container, run, caption) {
  profile(container, run, caption);
  for (const f of [topView(run, caption),
    section(run, 'running_section', 'Running section along the tool path, tool mid-way', caption),
    section(run, 'after_section', 'Section across the furrow after the pass', caption)]) if (f) container.append(f);
}
