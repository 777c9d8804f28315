// Playwright settings of the browser test (run_browser.py starts the
// daemon and passes its URL and token in the environment).  Debian's
// Chromium is the browser: Playwright downloads none.
const path = require('path');

module.exports = {
  testDir: __dirname,
  testMatch: /.*\.spec\.js$/,
  timeout: 240000,
  expect: { timeout: 60000 },
  workers: 1,
  retries: 0,
  reporter: [['list']],
  outputDir: path.join(process.env.CREEPD_ARTIFACTS || '.', 'playwright'),
  use: {
    baseURL: process.env.CREEPD_URL,
    headless: true,
    viewport: { width: 1366, height: 900 },
    launchOptions: { executablePath: process.env.CREEPD_CHROMIUM || '/usr/bin/chromium',
                     args: ['--no-sandbox'] },
  },
};
