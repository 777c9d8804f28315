// e2e: the user journey of journey.js in headless Chromium (Debian's
// chromium, driven by Playwright) against a real creepd (run_browser.py).
const { test } = require('@playwright/test');
const { journey } = require('./journey.js');

test('the web page in Chromium: jobs, live progress, plots, editor, cancel', async ({ page }) => {
  await journey({
    name: 'chromium',
    page,
    fill: (sel, text) => page.fill(sel, text),
    select: (sel, value) => page.selectOption(sel, value),
    waitFor: (fn, arg, ms) => page.waitForFunction(fn, arg, { timeout: ms, polling: 100 }),
  });
});
