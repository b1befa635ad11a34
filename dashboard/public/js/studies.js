'use strict';
// Studies: every study this token may see, its progress refreshed every 2 s (ListStudies), with
// filters, sorting, and a selection to compare.
const POLL_MS = 2000;
const COLUMNS = [
  ['name', 'name'], ['kind', 'kind'], ['owner', 'owner'], ['state', 'state'],
  ['progress', 'progress (runs)'], ['fidelity', 'fidelity'], ['seed', 'seed'],
  ['model', 'model version'], ['created_unix_ms', 'created'],
];
let sortKey = 'created_unix_ms';
let sortDir = -1;
const selected = new Set();
let schema = null;
let last = [];

function value(s, key) {
  if (key === 'progress') return s.runs_total ? s.runs_done / s.runs_total : 0;
  if (key === 'model') return s.model_versions.join(', ');
  return s[key];
}

function render(main, studies, server) {
  const nameF = main.querySelector('#f-name').value.toLowerCase();
  const stateF = main.querySelector('#f-state').value;
  const kindF = main.querySelector('#f-kind').value;
  const shown = studies.filter((s) => (!nameF || s.name.toLowerCase().includes(nameF)) &&
    (!stateF || s.state === stateF) && (!kindF || s.kind === kindF));
  shown.sort((a, b) => {
    const x = value(a, sortKey), y = value(b, sortKey);
    return (x < y ? -1 : x > y ? 1 : 0) * sortDir;
  });
  const head = h('tr', {}, h('th', {}, ''), COLUMNS.map(([k, t]) => h('th', {
    class: `sortable ${k === sortKey ? (sortDir > 0 ? 'sorted-asc' : 'sorted-desc') : ''}`,
    onclick: () => { sortDir = k === sortKey ? -sortDir : 1; sortKey = k; render(main, last, server); },
  }, t)));
  const rows = shown.map((s) => h('tr', { 'data-study-id': s.study_id },
    h('td', {}, h('input', { type: 'checkbox', checked: selected.has(s.study_id), onchange: (e) => {
      if (e.target.checked) selected.add(s.study_id); else selected.delete(s.study_id);
    } })),
    h('td', {}, h('a', { href: `/study?id=${s.study_id}` }, s.name), h('br'), h('span', { class: 'muted' }, s.study_id)),
    h('td', {}, enumText(s.kind)), h('td', {}, s.owner || h('span', { class: 'muted' }, '(none)')),
    h('td', { class: `state-${enumText(s.state)}` }, enumText(s.state) + (s.loop_stage ? ` (${s.loop_stage})` : '')),
    h('td', { class: 'progress', 'data-done': s.runs_done, 'data-total': s.runs_total },
      h('span', { class: 'bar' }, h('span', { style: `width:${s.runs_total ? (100 * s.runs_done / s.runs_total) : 0}%` })),
      `${s.runs_done}/${s.runs_total}`, s.runs_failed ? h('span', { class: 'error' }, ` ${s.runs_failed} failed`) : ''),
    h('td', {}, enumText(s.fidelity)), h('td', { class: 'num' }, s.seed),
    h('td', {}, value(s, 'model') || h('span', { class: 'muted' }, 'when finished')),
    h('td', {}, when(s.created_unix_ms))));
  const t = main.querySelector('#studies');
  t.replaceChildren(h('thead', {}, head), h('tbody', {}, rows));
  main.querySelector('#count').textContent =
    `${shown.length} of ${studies.length} stud${studies.length === 1 ? 'y' : 'ies'} visible to this token on ${server}` +
    (studies.length === 0 ? ': none (a token sees its NAME\'s studies only)' : '');
}

async function main() {
  nav('/');
  const main = document.getElementById('main');
  try { schema = await contractSchema(); } catch (err) { return showError(main, err); }
  const opts = (list) => [h('option', { value: '' }, 'any'), ...list.slice(1).map((v) => h('option', { value: v }, enumText(v)))];
  main.replaceChildren(h('h1', {}, 'Studies'),
    h('div', { class: 'filters' },
      h('label', {}, 'name ', h('input', { id: 'f-name', type: 'search' })),
      h('label', {}, 'state ', h('select', { id: 'f-state' }, opts(schema.studyStates))),
      h('label', {}, 'kind ', h('select', { id: 'f-kind' }, opts(schema.studyKinds))),
      h('button', { id: 'compare', onclick: () => { location.href = `/compare?ids=${[...selected].join(',')}`; } }, 'compare selected')),
    h('p', { id: 'count', class: 'muted' }),
    h('table', { id: 'studies' }),
    h('p', { class: 'muted' }, 'Progress: runs done / runs in the study, refreshed every 2 s. Model version: the server\'s analysis, once the study finishes.'));
  let server = '';
  for (const id of ['f-name', 'f-state', 'f-kind']) main.querySelector(`#${id}`).addEventListener('input', () => render(main, last, server));
  const tick = async () => {
    try {
      const r = await api('/api/studies');
      last = r.studies; server = r.server;
      render(main, last, server);
      document.body.dataset.loaded = String(Date.now());
    } catch (err) {
      showError(main.querySelector('#count'), err);
    }
    setTimeout(tick, POLL_MS);
  };
  tick();
}
main();
