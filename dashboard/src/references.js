'use strict';
// The reference numbers a study's plots overlay: the rows of the datasets the visitor's token may
// see (DatasetService, docs/datasets.md) whose tool, soil and operating point are a run's of the
// study. The datasets are the one home of the study's PFC and measured numbers (datasets/*.csv,
// added with `furrow dataset add`); the dashboard reads them from the server, not from files.

const POINT_TOLERANCE = 1e-9;  // the CSV's numbers and the study file's are the same decimals

function toolName(tool) {
  if (!tool || !tool.kind) return '';
  return tool.kind === 'hoe' ? (tool.hoe.preset || 'hoe') : tool.kind;
}

function samePoint(a, b, axes) {
  return axes.every((ax) => Math.abs((a[ax] || 0) - (b[ax] || 0)) <= POINT_TOLERANCE);
}

// Standard error of a measurement as results.proto states it: standard_error, else sd/sqrt(count).
function measurementSe(m) {
  if (m.standard_error > 0) return m.standard_error;
  if (m.sd > 0 && m.count > 0) return m.sd / Math.sqrt(m.count);
  return null;
}

// -> [{ run_id, output, value, se, dataset_id, dataset, row_id, note }]
async function referencesFor(client, token, study, runs, pointAxes) {
  const list = await client.unary('datasets', 'ListDatasets', {}, token);
  const out = [];
  for (const summary of list.datasets) {
    const ds = await client.unary('datasets', 'GetDataset', { dataset_id: summary.dataset_id }, token);
    const dsSoil = ds.soil ? ds.soil.preset : '';
    for (const row of ds.rows) {
      // A row measured as a mean over several points has no single point to put on a plot.
      if (!row.point || row.mean_over.length > 0) continue;
      const rowSoil = row.soil || dsSoil;
      for (const run of runs) {
        const spec = run.spec;
        if (toolName(spec.tool) !== row.tool) continue;
        if (rowSoil && spec.soil && spec.soil.preset && spec.soil.preset !== rowSoil) continue;
        if (!samePoint(spec.point, row.point, pointAxes)) continue;
        for (const m of row.measurements) {
          out.push({ run_id: run.run_id, output: m.output, value: m.value, se: measurementSe(m),
                     dataset_id: ds.dataset_id, dataset: ds.name, row_id: row.row_id, note: m.note });
        }
      }
    }
  }
  return out;
}

module.exports = { referencesFor, toolName };
