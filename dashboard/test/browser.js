'use strict';
// Headless Debian Chromium under playwright-core (its own browser download does not work here:
// docs/dashboards.md). The flags keep Chromium off the network it cannot reach.
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { chromium } = require('playwright-core');

const CHROMIUM = process.env.FURROW_CHROMIUM || '/usr/bin/chromium';
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

async function launch() {
  if (!fs.existsSync(CHROMIUM)) {
    throw new Error(`no Chromium at ${CHROMIUM}: install it with deploy/install-deps --browser ` +
                    '(Debian packages chromium, chromium-driver), or set FURROW_CHROMIUM');
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'furrow-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: 1200, height: 900 },
  });
  const close = async () => { await context.close(); fs.rmSync(profile, { recursive: true, force: true }); };
  return { context, close };
}

module.exports = { launch };
