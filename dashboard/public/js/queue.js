'use strict';
// Queue and workers: the queued and running runs of the studies this token may see (refreshed
// every 2 s), and every worker the server has heard from (idle ones too), each with its current
// run's rate (progress per second between refreshes) where the token may see that run.
const POLL_MS = 2000;
let previous = null;

function rates(now, before) {
  const out = {};
  if (!before) return out;
  const dt = (now.at_unix_ms - before.at_unix_ms) / 1000;
  const old = Object.fromEntries(before.runs.map((r) => [r.run_id, r]));
  for (const r of now.runs) {
    const o = old[r.run_id];
    if (o && o.state === 'RUN_STATE_LEASED' && r.state === 'RUN_STATE_LEASED' && dt > 0) out[r.run_id] = (r.progress - o.progress) / dt;
  }
  return out;
}

// One row per worker and run it holds: the runs this token may see with their progress and rate,
// other owners' runs as a count, an idle worker as one row.
function workerRows(q, rate, link) {
  const runs = Object.fromEntries(q.runs.map((r) => [r.run_id, r]));
  return q.workers.flatMap((w) => {
    const head = [w.name, `${w.threads || 'default'} · ${w.capabilities.join(', ')}`, when(w.last_seen_unix_ms)];
    const rows = w.run_ids.map((id) => {
      const r = runs[id];
      if (!r) return [...head, id, '', '', '', '', '', ''];
      const k = rate[id];
      return [...head, link(r), r.study, r.label, `${Math.round(100 * r.progress)} %`, k === undefined ? '' : fmt(100 * k, 3),
              k > 0 ? fmt((1 - r.progress) / k, 2) : '', r.attempts];
    });
    if (w.hidden_runs) rows.push([...head, `${w.hidden_runs} run(s) of other owners' studies`, '', '', '', '', '', '']);
    return rows.length ? rows : [[...head, 'idle', '', '', '', '', '', '']];
  });
}

function render(main, q, rate) {
  const queued = q.runs.filter((r) => r.state === 'RUN_STATE_QUEUED');
  const busy = q.workers.filter((w) => w.run_ids.length || w.hidden_runs).length;
  const link = (r) => h('a', { href: `/run?id=${r.run_id}&study=${r.study_id}` }, r.run_id);
  main.replaceChildren(h('h1', {}, 'Queue and workers'),
    h('p', { class: 'muted' }, `${q.studies.length} unfinished stud${q.studies.length === 1 ? 'y' : 'ies'} visible to this token; ${queued.length} queued run(s); ${q.workers.length} worker(s), ${busy} busy. Refreshed every 2 s at ${when(q.at_unix_ms)}.`),
    h('h2', {}, 'Workers (every one the server has heard from, and their current runs)'),
    q.workers.length ? table(['worker', 'threads · tool kinds', 'last heard from', 'run', 'study', 'label', 'progress', 'rate (%/s)', 'ETA (s)', 'attempt'],
      workerRows(q, rate, link), { id: 'workers' }) : h('p', { class: 'muted', id: 'workers' }, 'No worker has called the server since it started.'),
    h('h2', {}, 'Queued runs (in the order the server leases them: priority, then submission)'),
    queued.length ? table(['run', 'study', 'label', 'priority', 'fidelity', 'seed', 'attempts', 'last error'],
      queued.sort((a, b) => b.priority - a.priority).map((r) => [link(r), r.study, r.label, r.priority, enumText(r.fidelity), r.seed, r.attempts, r.error]), { id: 'queued' })
      : h('p', { class: 'muted', id: 'queued' }, 'Nothing queued.'),
    h('p', { class: 'muted' }, 'A run of another owner\'s study is counted on its worker\'s row, not named: the server shows a token only its NAME\'s runs (an admin token sees every run).'));
}

async function main() {
  nav('/queue');
  const main = document.getElementById('main');
  const tick = async () => {
    try {
      const q = await api('/api/queue');
      render(main, q, rates(q, previous));
      previous = q;
      document.body.dataset.loaded = String(Date.now());
    } catch (err) { showError(main, err); }
    setTimeout(tick, POLL_MS);
  };
  tick();
}
main();
