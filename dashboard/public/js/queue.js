'use strict';
// Queue and workers: the queued and running runs of the studies this token may see (refreshed
// every 2 s), and each worker's current run with its rate (progress per second between refreshes).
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

function render(main, q, rate) {
  const workers = Object.entries(q.workers);
  const queued = q.runs.filter((r) => r.state === 'RUN_STATE_QUEUED');
  const link = (r) => h('a', { href: `/run?id=${r.run_id}&study=${r.study_id}` }, r.run_id);
  main.replaceChildren(h('h1', {}, 'Queue and workers'),
    h('p', { class: 'muted' }, `${q.studies.length} unfinished stud${q.studies.length === 1 ? 'y' : 'ies'} visible to this token; ${queued.length} queued run(s); ${workers.length} busy worker(s). Refreshed every 2 s at ${when(q.at_unix_ms)}.`),
    h('h2', {}, 'Workers (their current run)'),
    workers.length ? table(['worker', 'run', 'study', 'label', 'progress', 'rate (%/s)', 'ETA (s)', 'attempt'],
      workers.flatMap(([w, runs]) => runs.map((r) => {
        const k = rate[r.run_id];
        return [w, link(r), r.study, r.label, `${Math.round(100 * r.progress)} %`, k === undefined ? '' : fmt(100 * k, 3),
                k > 0 ? fmt((1 - r.progress) / k, 2) : '', r.attempts];
      })), { id: 'workers' }) : h('p', { class: 'muted', id: 'workers' }, 'No worker is running a run of these studies.'),
    h('h2', {}, 'Queued runs (in the order the server leases them: priority, then submission)'),
    queued.length ? table(['run', 'study', 'label', 'priority', 'fidelity', 'seed', 'attempts', 'last error'],
      queued.sort((a, b) => b.priority - a.priority).map((r) => [link(r), r.study, r.label, r.priority, enumText(r.fidelity), r.seed, r.attempts, r.error]), { id: 'queued' })
      : h('p', { class: 'muted', id: 'queued' }, 'Nothing queued.'),
    h('p', { class: 'muted' }, 'Workers idle or running other owners\' runs are not listed: the server shows a token only its NAME\'s runs (an admin token sees every run).'));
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
