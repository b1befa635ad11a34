'use strict';
// A study's standalone HTML report: the study page with its scripts, uPlot, the styles and the
// server's answers inlined, so it opens offline and draws with the same code as the dashboard.
const fs = require('node:fs');
const path = require('node:path');

const PUBLIC = path.resolve(__dirname, '..', 'public');
const UPLOT = path.dirname(require.resolve('uplot/dist/uPlot.iife.min.js'));
const SCRIPTS = [path.join(UPLOT, 'uPlot.iife.min.js'), ...['common', 'plot', 'series'].map((n) => path.join(PUBLIC, 'js', `${n}.js`))];
const STYLES = [path.join(UPLOT, 'uPlot.min.css'), path.join(PUBLIC, 'style.css')];

// JSON inside <script>: no "</script>" or "<!--" can close or confuse the element.
const inlineJson = (v) => JSON.stringify(v).replace(/</g, '\\u003c');
const inlineScript = (file) => fs.readFileSync(file, 'utf8').replace(/<\/script/gi, '<\\/script');
const escapeHtml = (t) => String(t).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]));

function studyReport({ schema, study, server }) {
  const id = study.study.study_id;
  const embed = { server, made_unix_ms: Date.now(), params: { id },
                  answers: { '/api/schema': schema, [`/api/studies/${id}`]: study } };
  return `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>furrow report · ${escapeHtml(study.study.name)} (${id})</title>
${STYLES.map((f) => `<style>${fs.readFileSync(f, 'utf8')}</style>`).join('\n')}
${SCRIPTS.map((f) => `<script>${inlineScript(f)}</script>`).join('\n')}
<script>window.FURROW_EMBED = ${inlineJson(embed)};</script>
</head><body><main id="main"></main>
<script>${inlineScript(path.join(PUBLIC, 'js', 'study.js'))}</script></body></html>
`;
}

module.exports = { studyReport };
