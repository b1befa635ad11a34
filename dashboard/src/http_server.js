'use strict';
// Routes: the pages (static files), the JSON API, the live study events (server-sent events over
// WatchStudy), downloads, login and logout.
const fs = require('node:fs');
const path = require('node:path');
const { httpError } = require('./api');
const { studyRow } = require('../public/js/contract');

const PUBLIC = path.resolve(__dirname, '..', 'public');
const UPLOT = path.dirname(require.resolve('uplot/dist/uPlot.iife.min.js'));
const TYPES = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8',
                '.css': 'text/css; charset=utf-8', '.png': 'image/png', '.svg': 'image/svg+xml' };
const PAGES = { '/': 'studies.html', '/study': 'study.html', '/run': 'run.html',
                '/compare': 'compare.html', '/queue': 'queue.html', '/login': 'login.html' };
const MAX_FORM_BYTES = 4096;

function send(res, status, body, type = 'application/json; charset=utf-8', extra = {}) {
  const data = typeof body === 'string' || Buffer.isBuffer(body) ? body : JSON.stringify(body);
  res.writeHead(status, { 'Content-Type': type, 'Cache-Control': 'no-store',
                          'X-Content-Type-Options': 'nosniff', 'X-Frame-Options': 'DENY', ...extra });
  res.end(data);
}

function serveFile(res, dir, rel) {
  const file = path.resolve(dir, rel);
  if (!file.startsWith(dir + path.sep)) return send(res, 404, { error: 'not found' });
  fs.readFile(file, (err, data) => {
    if (err) return send(res, 404, { error: `not found: ${rel}` });
    send(res, 200, data, TYPES[path.extname(file)] || 'application/octet-stream');
  });
}

function readForm(req) {
  return new Promise((resolve, reject) => {
    let body = '';
    req.on('data', (c) => {
      body += c;
      if (body.length > MAX_FORM_BYTES) { reject(new Error('form too large')); req.destroy(); }
    });
    req.on('end', () => resolve(new URLSearchParams(body)));
  });
}

// WatchStudy relayed as server-sent events: one "run" or "study" event per change.
function relayWatch(req, res, client, token, studyId) {
  res.writeHead(200, { 'Content-Type': 'text/event-stream', 'Cache-Control': 'no-store',
                       Connection: 'keep-alive' });
  const call = client.watch(studyId, token);
  const emit = (type, data) => res.write(`event: ${type}\ndata: ${JSON.stringify(data)}\n\n`);
  call.on('data', (e) => {
    if (e.run) {
      const r = e.run;
      emit('run', { run_id: r.run_id, index: r.index, state: r.state, progress: r.progress,
                    attempts: r.attempts, worker: r.worker, error: r.error });
    } else if (e.study) emit('study', studyRow(e.study));
    else if (e.dropped) emit('dropped', { reason: e.dropped });
  });
  call.on('error', (err) => { if (!res.writableEnded) { emit('failure', httpError(err).body); res.end(); } });
  call.on('end', () => { if (!res.writableEnded) { emit('end', {}); res.end(); } });
  req.on('close', () => call.cancel());
}

function makeHandler({ api, sessions, client }) {
  const routes = [
    [/^\/api\/contract$/, () => api.contract()],
    [/^\/api\/session$/, () => ({ login: sessions.loginNeeded })],
    [/^\/api\/studies$/, (t, q) => api.studies(t, q)],
    [/^\/api\/studies\/([\w.-]+)$/, (t, q, id) => api.study(t, q, id)],
    [/^\/api\/runs\/([\w.-]+)$/, (t, q, id) => api.run(t, q, id)],
    [/^\/api\/runs\/([\w.-]+)\/history$/, (t, q, id) => api.history(t, q, id)],
    [/^\/api\/queue$/, (t) => api.queue(t)],
  ];

  return async function handle(req, res) {
    const url = new URL(req.url, 'http://dashboard');
    const p = url.pathname;
    try {
      if (req.method === 'POST' && p === '/login') {
        const token = (await readForm(req)).get('token') || '';
        try {
          await api.check(token);
        } catch (err) {
          const e = httpError(err);
          return send(res, 303, '', 'text/plain', { Location: `/login?error=${encodeURIComponent(`${e.body.code}: ${e.body.error}`)}` });
        }
        return send(res, 303, '', 'text/plain', { Location: '/', 'Set-Cookie': sessions.start(token) });
      }
      if (req.method === 'POST' && p === '/logout') {
        return send(res, 303, '', 'text/plain', { Location: '/login', 'Set-Cookie': sessions.end(req) });
      }
      if (req.method !== 'GET') return send(res, 405, { error: `${req.method}: the dashboard is read-only` });
      if (p.startsWith('/static/')) return serveFile(res, PUBLIC, p.slice('/static/'.length));
      if (p.startsWith('/vendor/uplot/')) return serveFile(res, UPLOT, p.slice('/vendor/uplot/'.length));
      if (p === '/login') return serveFile(res, PUBLIC, PAGES[p]);
      if (p === '/favicon.ico') return send(res, 204, '');

      const token = sessions.tokenOf(req);
      if (token === null) {
        if (p.startsWith('/api/')) return send(res, 401, { error: 'log in with a furrow token', code: 'UNAUTHENTICATED' });
        return send(res, 303, '', 'text/plain', { Location: '/login' });
      }
      if (PAGES[p]) return serveFile(res, PUBLIC, PAGES[p]);

      let m;
      if ((m = /^\/api\/studies\/([\w.-]+)\/events$/.exec(p))) return relayWatch(req, res, client, token, m[1]);
      if ((m = /^\/download\/studies\/([\w.-]+)\.csv$/.exec(p))) {
        const r = await api.studyCsv(token, url.searchParams, m[1]);
        return send(res, 200, r.csv, 'text/csv; charset=utf-8',
                    { 'Content-Disposition': `attachment; filename="${r.filename}"` });
      }
      if ((m = /^\/download\/runs\/([\w.-]+)\.vtp$/.exec(p))) {
        const r = await api.snapshot(token, url.searchParams, m[1]);
        return send(res, 200, r.bytes, 'application/octet-stream',
                    { 'Content-Disposition': `attachment; filename="${r.filename}"` });
      }
      for (const [re, fn] of routes) {
        if ((m = re.exec(p))) {
          const out = await fn(token, url.searchParams, ...m.slice(1));
          if (out && out.status && out.body) return send(res, out.status, out.body);
          return send(res, 200, out);
        }
      }
      return send(res, 404, { error: `no page ${p}` });
    } catch (err) {
      if (err.code !== undefined && err.details !== undefined) {
        const e = httpError(err);
        return send(res, e.status, e.body);
      }
      console.error(err);
      return send(res, 500, { error: String(err.message || err), code: 'INTERNAL' });
    }
  };
}

module.exports = { makeHandler };
