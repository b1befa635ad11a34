#!/usr/bin/env node
'use strict';
// furrow-dashboard: a read-only web dashboard over a furrow-server's stored results
// (docs/dashboards.md). It is a gRPC client of the server: every page is what the server
// answers to the visitor's token.
const fs = require('node:fs');
const http = require('node:http');
const https = require('node:https');
const { parseArgs } = require('node:util');
const { load } = require('./proto');
const { FurrowClient } = require('./furrow_client');
const { Sessions } = require('./sessions');
const { makeApi } = require('./api');
const { makeHandler } = require('./http_server');

const USAGE = `furrow-dashboard: read-only web dashboard over a furrow-server (docs/dashboards.md)
Usage: node dashboard/src/main.js [OPTIONS]
  --server HOST:PORT   furrow-server to read (env FURROW_SERVER; required)
  --tls-ca FILE        PEM CA or server certificate: talk TLS to the server
  --token-file FILE    every visitor uses this token (no login page); else each visitor logs in
                       with a token (a reader token is meant for this)
  --no-login           every visitor calls the server without a token: for a server in open mode
                       (no --tokens; loopback only), as deploy/local/start and demo run it
  --listen HOST        address to serve the pages on (default 127.0.0.1, loopback only)
  --port P             0 .. 65535; 0 picks a free one (default 0; printed as 'dashboard on URL')
  --tls-cert FILE --tls-key FILE   serve HTTPS (PEM)
  --insecure-plaintext-remote      allow plain HTTP on a non-loopback address (tokens in clear)
  -h, --help`;

function fail(msg) { console.error(`furrow-dashboard: ${msg}`); process.exit(2); }

function isLoopback(host) {
  return host === 'localhost' || host === '::1' || /^127\.\d+\.\d+\.\d+$/.test(host);
}

function options() {
  let v;
  try {
    ({ values: v } = parseArgs({ options: {
      server: { type: 'string' }, 'tls-ca': { type: 'string' }, 'token-file': { type: 'string' },
      listen: { type: 'string', default: '127.0.0.1' }, port: { type: 'string', default: '0' },
      'tls-cert': { type: 'string' }, 'tls-key': { type: 'string' },
      'insecure-plaintext-remote': { type: 'boolean', default: false },
      'no-login': { type: 'boolean', default: false },
      help: { type: 'boolean', short: 'h', default: false } } }));
  } catch (err) { fail(`${err.message} (see --help)`); }
  if (v.help) { console.log(USAGE); process.exit(0); }
  v.server = v.server || process.env.FURROW_SERVER;
  if (!v.server) fail('--server: required (HOST:PORT of furrow-server, or env FURROW_SERVER)');
  if (!/^[^\s:]+:\d+$|^\[[0-9a-fA-F:]+\]:\d+$/.test(v.server)) fail(`--server: HOST:PORT, got '${v.server}'`);
  const port = Number(v.port);
  if (!Number.isInteger(port) || port < 0 || port > 65535) fail(`--port: an integer in [0, 65535], got '${v.port}'`);
  v.port = port;
  if (!!v['tls-cert'] !== !!v['tls-key']) fail('--tls-cert and --tls-key go together');
  const tls = !!v['tls-cert'];
  if (!isLoopback(v.listen) && !tls && !v['insecure-plaintext-remote']) {
    fail(`--listen ${v.listen}: not a loopback address; tokens would cross the network in the clear: ` +
         'give --tls-cert/--tls-key, or --insecure-plaintext-remote');
  }
  if (v['no-login'] && v['token-file'] !== undefined) fail('--no-login and --token-file: give one');
  if (v['no-login']) v.token = '';
  if (v['token-file'] !== undefined) {
    try { v.token = fs.readFileSync(v['token-file'], 'utf8').trim(); } catch (err) {
      fail(`--token-file ${v['token-file']}: ${err.message}`);
    }
  }
  v.tls = tls;
  return v;
}

function main() {
  const o = options();
  const { pkg, schema, contract } = load();
  const client = new FurrowClient(pkg, o.server, { tlsCaFile: o['tls-ca'] });
  const sessions = new Sessions({ fixedToken: o.token === undefined ? null : o.token, secureCookie: o.tls });
  const handler = makeHandler({ api: makeApi({ client, schema, contract }), sessions, client });
  const server = o.tls
    ? https.createServer({ cert: fs.readFileSync(o['tls-cert']), key: fs.readFileSync(o['tls-key']) }, handler)
    : http.createServer(handler);
  server.on('error', (err) => fail(`--listen ${o.listen} --port ${o.port}: ${err.message}`));
  server.listen(o.port, o.listen, () => {
    const a = server.address();
    const host = a.family === 'IPv6' ? `[${a.address}]` : a.address;
    // The first line is the contract scripts read (deploy/local/start, the tests).
    console.log(`dashboard on ${o.tls ? 'https' : 'http'}://${host}:${a.port}/`);
    console.log(`reading furrow-server ${o.server} (${sessions.loginNeeded ? 'visitors log in with a token' : o.token ? 'token from --token-file' : 'no token: an open-mode server'})`);
  });
  const stop = () => { server.close(); process.exit(0); };
  process.on('SIGTERM', stop);
  process.on('SIGINT', stop);
}

main();
