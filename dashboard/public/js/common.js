'use strict';
// Shared by every page: fetching the dashboard's JSON API, the navigation bar, number and state
// formatting, and the provenance caption every number carries.

// A standalone file (`furrow report`'s study page, `furrow export`'s run page) carries the
// server's answers in window.FURROW_EMBED, keyed by the path the live page would fetch.
async function api(path) {
  if (window.FURROW_EMBED) {
    if (path in window.FURROW_EMBED.answers) return window.FURROW_EMBED.answers[path];
    const e = new Error(`${path}: not in this standalone report`);
    e.code = 'NOT_IN_REPORT';
    throw e;
  }
  const r = await fetch(path, { headers: { Accept: 'application/json' } });
  let body = null;
  try { body = await r.json(); } catch { body = { error: `${r.status} ${r.statusText}` }; }
  if (!r.ok) {
    if (r.status === 401) { location.href = '/login'; }
    const e = new Error(body.error || r.statusText);
    e.code = body.code || String(r.status);
    throw e;
  }
  return body;
}

// The contract's schema (contract.js) from its tables.
async function contractSchema() { return schemaOf(await api('/api/contract')); }

// A refusal as the page says it: the server's code and message (a token without rights gets
// NOT_FOUND for another owner's study, as for a missing one: docs/service.md).
function showError(el, err) {
  el.replaceChildren(h('p', { class: 'error', 'data-error-code': err.code || '' },
    `${err.code || 'error'}: ${err.message}`),
    err.code === 'NOT_FOUND' ? h('p', { class: 'muted' }, 'A token sees only its NAME\'s studies, runs and datasets; another owner\'s answer NOT_FOUND, as a missing one does (docs/service.md, "Tokens, roles and ownership").') : '');
}

function h(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith('on')) e.addEventListener(k.slice(2), v); else e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined) e.append(c instanceof Node ? c : String(c));
  return e;
}

function nav(active) {
  if (window.FURROW_EMBED) {
    const e = window.FURROW_EMBED;
    document.body.prepend(h('nav', {}, h('span', { class: 'brand' }, 'furrow'),
      h('span', {}, `standalone file made by ${e.made_by} at ${when(e.made_unix_ms)}${e.server ? ` from furrow-server ${e.server}` : ''}`)));
    return;
  }
  const links = [['/', 'Studies'], ['/compare', 'Compare'], ['/queue', 'Queue & workers']];
  const bar = h('nav', {},
    h('span', { class: 'brand' }, 'furrow'),
    links.map(([href, label]) => h('a', { href, class: href === active ? 'active' : '' }, label)),
    h('form', { method: 'post', action: '/logout', class: 'logout' }, h('button', { type: 'submit' }, 'log out')));
  document.body.prepend(bar);
  // No logging out of a dashboard started with one token for everyone (--token-file, --no-login).
  api('/api/session').then((s) => { if (!s.login) bar.querySelector('.logout').remove(); }, () => {});
}

// Four significant digits for reading; the CSV download has full precision.
function fmt(v, digits = 4) {
  if (v === null || v === undefined || v === '') return '';
  const n = Number(v);
  if (!Number.isFinite(n)) return String(v);
  if (n === 0) return '0';
  const a = Math.abs(n);
  if (a >= 1e5 || a < 1e-3) return n.toExponential(digits - 1);
  return String(Number(n.toPrecision(digits)));
}

// Enum names without their prefix: RUN_STATE_LEASED -> running (the CLI's word for it).
function enumText(v) {
  if (!v) return '';
  const t = v.replace(/^(RUN_STATE|STUDY_STATE|STUDY_KIND|FIDELITY)_/, '').toLowerCase();
  return t === 'leased' ? 'running' : t;
}

function when(ms) { return ms ? new Date(Number(ms)).toISOString().replace('T', ' ').slice(0, 19) + ' UTC' : ''; }

function label(name, unit) { return unit ? `${name} (${unit})` : name; }

// "fidelity mini · seed 1 · model furrow-0.3.0" from the summaries that produced the numbers.
function provenance(summaries) {
  const set = (k) => [...new Set(summaries.filter(Boolean).map((s) => String(s[k])))].join(', ');
  if (!summaries.filter(Boolean).length) return 'no succeeded run yet';
  return `fidelity ${set('fidelity')} · seed ${set('seed')} · model ${set('model_version')}`;
}

function table(head, rows, attrs = {}) {
  return h('table', attrs, h('thead', {}, h('tr', {}, head.map((c) => h('th', {}, c)))),
    h('tbody', {}, rows.map((r) => h('tr', {}, r.map((c) => h('td', {}, c))))));
}

function param(name) {
  if (window.FURROW_EMBED) return window.FURROW_EMBED.params[name] || '';
  return new URLSearchParams(location.search).get(name) || '';
}
