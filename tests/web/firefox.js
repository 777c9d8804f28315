// firefox: the user journey of journey.js in headless Firefox (Debian's
// firefox-esr, driven by Puppeteer over WebDriver BiDi: Puppeteer
// downloads no browser) against a real creepd (run_browser.py).
const path = require('path');
const puppeteer = require('puppeteer-core');
const { journey } = require('./journey.js');

async function main() {
  const browser = await puppeteer.launch({
    browser: 'firefox',
    executablePath: process.env.CREEPD_FIREFOX || '/usr/bin/firefox-esr',
    headless: true,
    defaultViewport: { width: 1366, height: 900 },
    // What the page saves lands beside the screenshots, not in ~/Downloads.
    extraPrefsFirefox: { 'browser.download.folderList': 2,
                         'browser.download.dir': path.join(process.env.CREEPD_ARTIFACTS, 'downloads') },
  });
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(60000);
    console.log('firefox: ' + await browser.version());
    await journey({
      name: 'firefox',
      page,
      // Sets the text as pasted text would be, without a key per character.
      fill: (sel, text) => page.$eval(sel, (e, t) => {
        e.value = t;
        e.dispatchEvent(new Event('input', { bubbles: true }));
      }, text),
      select: (sel, value) => page.select(sel, value),
      waitFor: (fn, arg, ms) => page.waitForFunction(fn, { timeout: ms, polling: 100 }, arg),
    });
    console.log('firefox: the journey passed');
  } finally {
    await browser.close();
  }
}

main().catch(e => { console.error(e); process.exit(1); });
