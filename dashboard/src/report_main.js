#!/usr/bin/env node
'use strict';
// furrow-dashboard's one-shot report: writes a study's standalone HTML report (report.js) without
// serving anything, e.g. for deploy/local/demo. The same gRPC calls as the dashboard's study page.
const fs = require('node:fs');
const { parseArgs } = require('node:util');
const { load } = require('./proto');
const { FurrowClient, httpError } = require('./furrow_client');
const { makeApi } = require('./api');
const { studyReport } = require('./report');

const USAGE = `Usage: node dashboard/src/report_main.js --study ST --output FILE.html [--server HOST:PORT]
  [--token-file FILE] [--tls-ca FILE]   (env FURROW_SERVER, FURROW_TOKEN)`;

async function main() {
  let v;
  try {
    ({ values: v } = parseArgs({ options: { server: { type: 'string' }, study: { type: 'string' },
      output: { type: 'string' }, 'token-file': { type: 'string' }, 'tls-ca': { type: 'string' },
      help: { type: 'boolean', short: 'h', default: false } } }));
  } catch (err) { console.error(`report: ${err.message}\n${USAGE}`); process.exit(2); }
  if (v.help) { console.log(USAGE); return; }
  const server = v.server || process.env.FURROW_SERVER;
  for (const [k, val] of [['--server', server], ['--study', v.study], ['--output', v.output]]) {
    if (!val) { console.error(`report: ${k}: required\n${USAGE}`); process.exit(2); }
  }
  const token = v['token-file'] ? fs.readFileSync(v['token-file'], 'utf8').trim() : (process.env.FURROW_TOKEN || '');
  const { pkg, schema } = load();
  const client = new FurrowClient(pkg, server, { tlsCaFile: v['tls-ca'] });
  const api = makeApi({ client, schema });
  try {
    const study = await api.study(token, new URLSearchParams(), v.study);
    fs.writeFileSync(v.output, studyReport({ schema, study, server }));
  } catch (err) {
    if (err.code === undefined || err.details === undefined) throw err;
    const e = httpError(err).body;
    console.error(`report: ${v.study}: ${e.code}: ${e.error}`);
    process.exit(1);
  }
  console.log(v.output);
  client.studies.close(); client.datasets.close();
}

main();
