'use strict';
// Headless Debian Chromium under playwright-core, from dashboard/node_modules (installed by
// deploy/install-deps). Playwright's own browser download does not work on these machines
// (docs/dashboards.md, "Tests"); the flags keep Chromium off the network it cannot reach.
const fs = require('node:fs');
const path = require('node:path');
const { createRequire } = require('node:module');

const DASHBOARD = path.resolve(__dirname, '..', '..', 'dashboard');
const CHROMIUM = process.env.FURROW_CHROMIUM || '/usr/bin/chromium';
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

function playwright() {
  try {
    return createRequire(path.join(DASHBOARD, 'package.json'))('playwright-core');
  } catch (err) {
    throw new Error(`playwright-core is not installed in ${DASHBOARD}/node_modules: run ` +
                    `deploy/install-deps --browser (it runs npm ci there) (${err.message})`);
  }
}

async function launch() {
  if (!fs.existsSync(CHROMIUM)) {
    throw new Error(`no Chromium at ${CHROMIUM}: install it with deploy/install-deps --browser ` +
                    '(Debian package chromium), or set FURROW_CHROMIUM');
  }
  const { chromium } = playwright();
  // launch() starts Chromium on a fresh empty profile of its own (its --user-data-dir), removed
  // when the browser closes; each newContext() is a separate visitor (its own cookies).
  return chromium.launch({ executablePath: CHROMIUM, headless: true, args: FLAGS });
}

module.exports = { launch, DASHBOARD };
