// journey: the user journey of the browser tests, written once for every
// browser.  e2e.spec.js runs it in Chromium (Playwright), firefox.js in
// Firefox (Puppeteer over WebDriver BiDi); each passes a driver of the
// few calls whose spelling differs between the two (see `journey`), and
// the page object, whose console/pageerror/requestfailed/response events
// and evaluate/waitForFunction/click/focus/keyboard/screenshot both share.
// Jobs submitted through the API appear and progress live on the list;
// each job page draws its plots with the expected series and axis labels;
// the editor shows a 422 beside the field it names; cancel works; missing
// jobs and results are said in words; the streams of the pages left are
// given back; and no request fails (but the ones the journey provokes) and
// no console error appears.
const assert = require('node:assert/strict');
const fs = require('fs');
const path = require('path');

const BASE = process.env.CREEPD_URL;
const TOKEN = process.env.CREEPD_TOKEN;
const SHOTS = process.env.CREEPD_ARTIFACTS;
const EXAMPLES = process.env.CREEPD_EXAMPLES;
const auth = { Authorization: 'Bearer ' + TOKEN };

const example = name => JSON.parse(fs.readFileSync(path.join(EXAMPLES, name), 'utf8'));
const sleep = ms => new Promise(r => setTimeout(r, ms));

// POST /v1/jobs through the API (a spec or an array of them): the answer.
async function post(spec) {
  const resp = await fetch(BASE + '/v1/jobs', { method: 'POST', body: JSON.stringify(spec),
    headers: { ...auth, 'Content-Type': 'application/json' } });
  const text = await resp.text();
  assert.equal(resp.status, 201, text);
  return JSON.parse(text);
}
const submit = async spec => (await post(spec)).id;

async function getJSON(p) {
  const resp = await fetch(BASE + p, { headers: auth });
  assert.equal(resp.status, 200, p);
  return resp.json();
}

// The open event streams, from /metrics.
async function openStreams() {
  const text = await (await fetch(BASE + '/metrics', { headers: auth })).text();
  return Number(/^creepd_event_streams (\d+)$/m.exec(text)[1]);
}

// Polls f() until it returns a truthy value; fails naming what after ms.
async function until(what, f, ms = 60000) {
  const end = Date.now() + ms;
  let last;
  for (;;) {
    try { last = await f(); if (last) return last; } catch (e) { last = e; }
    if (Date.now() > end) throw new Error(`timed out after ${ms} ms waiting for ${what} (last: ${last})`);
    await sleep(100);
  }
}

// In the page: what q = {sel, is, has, count} asks of the element(s) sel
// (text with white space collapsed, as a reader sees it).
function probe(q) {
  const norm = s => (s || '').replace(/\s+/g, ' ').trim();
  const all = [...document.querySelectorAll(q.sel)];
  if (q.count !== undefined) return all.length === q.count;
  const n = all[0];
  if (!n) return false;
  const t = norm(n.tagName === 'TEXTAREA' ? n.value : n.textContent);
  if (q.is !== undefined) return t === q.is;
  if (q.has !== undefined) return t.includes(q.has);
  if (q.lacks !== undefined) return !q.lacks.some(w => t.includes(w));
  return n.getClientRects().length > 0;
}

// Every chart of the page: its plot id, series labels and axis titles.
function chartsInPage() {
  return [...document.querySelectorAll('figure.plot')].map(fig => {
    const canvas = fig.querySelector('canvas');
    const chart = canvas ? Chart.getChart(canvas) : null;
    return {
      id: fig.dataset.plot,
      nodata: fig.querySelector('.nodata')?.textContent || null,
      series: chart ? chart.data.datasets.map(d => d.label) : [],
      points: chart ? chart.data.datasets.map(d => d.data.length) : [],
      x: chart ? chart.options.scales.x.title.text : null,
      y: chart ? chart.options.scales.y.title.text : null,
      xType: chart ? chart.options.scales.x.type : null,
      yType: chart ? chart.options.scales.y.type : null,
      // Drawn: the canvas has pixels other than the white background.
      drawn: canvas ? (() => {
        const c = document.createElement('canvas');
        c.width = canvas.width; c.height = canvas.height;
        const g = c.getContext('2d');
        g.drawImage(canvas, 0, 0);
        const px = g.getImageData(0, 0, c.width, c.height).data;
        let ink = 0;
        for (let i = 0; i < px.length; i += 4) if (px[i] < 200 || px[i + 1] < 200 || px[i + 2] < 200) ink++;
        return ink;
      })() : 0,
    };
  });
}

// What goes wrong in the page: console errors, script errors, failed
// requests and answers >= 400 but those pushed on `expected` as [method,
// path, status] (each taken once).  Chromium logs each provoked 4xx on the
// console too: allowConsole(re) drops those.
function watch(page) {
  const problems = [], expected = [];
  page.on('console', m => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', e => problems.push('page error: ' + (e.message || e)));
  page.on('requestfailed', r => {
    // A stream the page itself aborts (on leaving) is not a failure.
    if (!(r.url().endsWith('/v1/events') && /ABORTED/.test(r.failure()?.errorText || '')))
      problems.push(`request failed: ${r.method()} ${r.url()} ${r.failure()?.errorText}`);
  });
  page.on('response', r => {
    if (r.status() < 400) return;
    const p = new URL(r.url()).pathname;
    const i = expected.findIndex(([m, ep, s]) => m === r.request().method() && ep === p && s === r.status());
    if (i >= 0) expected.splice(i, 1);
    else problems.push(`HTTP ${r.status()}: ${r.request().method()} ${p}`);
  });
  const allowConsole = re => problems.splice(0, problems.length, ...problems.filter(p => !re.test(p)));
  return { problems, expected, allowConsole };
}

const unit = /\(.+\)$/; // every axis title ends with its unit in parentheses

// The expected series of a landscape result's plots.
function checkLandscape(cs, res) {
  const byId = Object.fromEntries(cs.map(c => [c.id, c]));
  // z(x): each snapshot, the final profile, the exact steady state, the observed points.
  assert.equal(byId['landscape-z'].series.length, res.snapshots.length + 3);
  assert.match(byId['landscape-z'].series.join('|'), /exact steady state.*observed \(RMSE/);
  assert.equal(byId['landscape-S'].series.length, 3); // S, the S_c line, x_c
  assert.match(byId['landscape-S'].series.join('|'), /S_c = 0\.5.*x_c = /);
  assert.equal(byId['landscape-q'].series.length, res.snapshots.length + 1);
  for (const c of cs) { assert.match(c.x, unit); assert.match(c.y, unit); }
  assert.equal(byId['landscape-z'].x, 'x (m)');
  assert.equal(byId['landscape-z'].y, 'z (m)');
}

// The expected series of a dem_sweep result's plots.
function checkSweep(cs, res) {
  const done = res.angles.filter(a => a.state !== 'failed');
  const has = (a, key, log) => a.profile[key].some(v => v !== null && (!log || v > 0));
  const s = Object.fromEntries(cs.map(c => [c.id, c]));
  const zc = done.filter(a => a.z_c_m !== null && a.u_x_c_m_s > 0).length;
  assert.equal(s['sweep-ux'].series.length, done.filter(a => has(a, 'u_x_m_s', true)).length + zc);
  assert.equal(s['sweep-ux'].xType, 'logarithmic');
  assert.equal(s['sweep-mu'].series.length, done.filter(a => has(a, 'mu')).length +
                                            done.filter(a => has(a, 'mu_grain')).length);
  assert.equal(s['sweep-phi'].series.length, done.filter(a => has(a, 'packing_fraction')).length);
  assert.equal(s['sweep-I'].series.length, done.filter(a => has(a, 'inertial_number', true)).length);
  const coll = s['sweep-collapse'];
  assert.equal(coll.yType, 'logarithmic');
  assert.match(coll.series[0], /^points A=0/);
  if (res.collapse.creep_fit.k !== null) assert.match(coll.series.join('|'), /exp\(k\(x−1\)\)/);
  assert.match(s['sweep-muc'].series.join('|'), /μ_c A = 0 m.*repose angle/);
  assert.match(s['sweep-surface'].series.join('|'), /surface u_x A = 0 m.*repose angle/);
  for (const c of cs) if (!c.nodata) { assert.match(c.x, unit); assert.match(c.y, unit); }
  assert.equal(s['sweep-ux'].x, 'u_x (m/s)');
}

// driver = {
//   name,                          'chromium' or 'firefox' (screenshot names)
//   page,                          the browser's page
//   fill(sel, text),               replaces an input's or textarea's text
//   select(sel, value),            picks an option (fires change)
//   waitFor(fn, arg, ms),          resolves when fn(arg) is truthy in the page
// }
async function journey(driver) {
  const { page } = driver;
  const shot = name => page.screenshot({ path: path.join(SHOTS, `${driver.name}-${name}.png`), fullPage: true });
  const see = (what, q, ms = 60000) => driver.waitFor(probe, q, ms)
    .catch(async e => { throw new Error(`${what}: ${JSON.stringify(q)} not seen in ${ms} ms (${e.message})`); });
  const go = async hash => { await page.evaluate(h => { location.hash = h; }, hash); };
  const charts = () => page.evaluate(chartsInPage);
  const shootPlots = async prefix => {
    for (const id of await page.evaluate(() => [...document.querySelectorAll('figure.plot')].map(f => f.dataset.plot))) {
      const fig = await page.$(`figure.plot[data-plot="${id}"]`);
      await fig.screenshot({ path: path.join(SHOTS, `${driver.name}-${prefix}-${id}.png`) });
    }
  };
  // The element sel is still the same node (and, with focus, still has the
  // focus) after two more events have come (a running job's progress).
  const eventsSeen = () => page.evaluate(() => Number(document.getElementById('live').dataset.events));
  const kept = async (sel, focus) => {
    if (focus) await page.focus(sel);
    await page.evaluate(s => { window.creepdHeld = document.querySelector(s); }, sel);
    const n0 = await eventsSeen();
    await until('two more events', async () => await eventsSeen() >= n0 + 2);
    assert.ok(await page.evaluate(([s, f]) => document.querySelector(s) === window.creepdHeld &&
                                              (!f || document.activeElement === window.creepdHeld), [sel, focus]),
              `${sel} stays the same element${focus ? ', with the focus,' : ''} through the events`);
  };
  const drawnAll = cs => { for (const c of cs) if (!c.nodata) assert.ok(c.drawn > 1000, `${c.id} is drawn (${c.drawn} inked pixels)`); };

  const { problems, expected, allowConsole } = watch(page);

  // No token yet: the page asks for one and calls nothing.
  await page.goto(BASE + '/');
  await see('the token request', { sel: '#need-token', has: 'Enter your token' });
  await driver.fill('#token', TOKEN);
  await page.focus('#token');
  await page.keyboard.press('Enter');
  await see('the stream is live', { sel: '#live', is: 'live' });
  await see('the jobs page', { sel: 'h1', is: 'Jobs' });
  // A reload would lose this mark: the list must update without one.
  await page.evaluate(() => { window.creepdNoReload = true; });

  // Submitted through the API, both jobs appear and move without a reload.
  const landscapeId = await submit(example('landscape-profile-observed.json'));
  const sweepId = await submit(example('dem_sweep-minimal.json'));
  const sweepRow = `tr[data-job="${sweepId}"]`, landscapeRow = `tr[data-job="${landscapeId}"]`;
  await see('the landscape row', { sel: landscapeRow });
  await see('the sweep row', { sel: sweepRow });
  await see('the landscape job done', { sel: `${landscapeRow} .state`, is: 'succeeded' });
  await see('the sweep running', { sel: `${sweepRow} .state`, is: 'running' });
  // One bar per angle while the sweep runs, and the bars fill.
  await see('one bar per angle', { sel: `${sweepRow} ul.angles li`, count: 2 });
  await driver.waitFor(sel => { const p = document.querySelector(sel); return p && p.value > 0; },
                       `${sweepRow} progress`, 120000);
  await shot('jobs-running');
  await see('the sweep done', { sel: `${sweepRow} .state`, is: 'succeeded' }, 180000);
  assert.ok(await page.evaluate(() => window.creepdNoReload === true), 'the list updated without a reload');
  await shot('jobs');

  // Filters use the API's own filtering.
  await driver.select('#filter-kind', 'dem_sweep');
  await see('the kind filter', { sel: 'tbody tr', count: 1 });
  await driver.select('#filter-kind', '');
  await see('no filter', { sel: 'tbody tr', count: 2 });

  // The landscape job's page.
  await page.click(`a[href="#/jobs/${landscapeId}"]`);
  await see('the landscape page', { sel: 'h1', has: `Job ${landscapeId}` });
  await see('the summary', { sel: '#summary', has: 'relief' });
  await see('the spec', { sel: '#spec', has: '"kind": "landscape"' });
  await see('the landscape plots', { sel: '#plots figure', count: 3 });
  let cs = await charts();
  checkLandscape(cs, await getJSON(`/v1/jobs/${landscapeId}/result`));
  drawnAll(cs);
  await shot('job-landscape');
  await shootPlots('plot-landscape');

  // What the page saves (a plot's PNG and CSV, the result's JSON and
  // HDF5): the blobs it hands to the browser, seen as they are made.
  await page.evaluate(() => {
    window.creepdSaved = [];
    const make = URL.createObjectURL;
    URL.createObjectURL = b => { window.creepdSaved.push({ type: b.type, size: b.size }); return make.call(URL, b); };
  });
  for (const sel of ['figure[data-plot="landscape-z"] .tools button:nth-of-type(1)',
                     'figure[data-plot="landscape-z"] .tools button:nth-of-type(2)', '#dl-json', '#dl-h5'])
    await page.click(sel);
  const saved = await until('four saved files', () => page.evaluate(() => window.creepdSaved.length === 4 && window.creepdSaved));
  const h5 = await fetch(`${BASE}/v1/jobs/${landscapeId}/result.h5`, { method: 'HEAD', headers: auth });
  assert.equal(saved[0].type, 'image/png');
  assert.ok(saved[0].size > 5000, `the PNG has the chart (${saved[0].size} bytes)`);
  assert.equal(saved[1].type, 'text/csv');
  assert.ok(saved[2].size > 1000 && /json/.test(saved[2].type), `the result JSON (${JSON.stringify(saved[2])})`);
  assert.equal(saved[3].size, Number(h5.headers.get('content-length')), 'the whole HDF5 file');

  // A 422 from the editor is shown beside its field.
  const bad = { kind: 'landscape', preset: 'ocr-fig5', params: { cells: 1 } };
  await driver.fill('#editor', JSON.stringify(bad, null, 2));
  expected.push(['POST', '/v1/jobs', 422]);
  await page.click('#submit-copy');
  await see('the 422', { sel: '.editor .field-error', has: '422 validation_failed' });
  await see('the field', { sel: '.editor .field-error .field', is: 'params.cells' });
  assert.equal(await page.evaluate(() => {
    const a = document.getElementById('editor');
    return a.value.slice(a.selectionStart, a.selectionEnd);
  }), '"cells"');
  await shot('job-editor-422');
  allowConsole(/status of 422/);
  assert.deepEqual(expected, [], 'the provoked 422 happened');

  // The sweep's page: every plot of item 4 with its series.
  await go(`#/jobs/${sweepId}`);
  await see('the sweep plots', { sel: '#plots figure', count: 7 });
  cs = await charts();
  checkSweep(cs, await getJSON(`/v1/jobs/${sweepId}/result`));
  drawnAll(cs);
  await shot('job-sweep');
  await shootPlots('plot-sweep');

  // A flux fit: points, one curve per law, the parameter table.
  const fitId = await submit(example('flux_fit-synthetic.json'));
  await go(`#/jobs/${fitId}`);
  await see('the fitted parameters', { sel: '#fit-params tbody tr', count: 3 });
  cs = await charts();
  assert.equal(cs[0].series.length, 1 + 3);
  assert.equal(cs[0].x, 'S (m/m)');
  assert.equal(cs[0].y, 'q_s (m²/yr)');
  drawnAll(cs);
  await shot('job-flux-fit');
  await shootPlots('plot-flux-fit');

  // Cancel a running sweep from its page; the page follows it live.
  const longSweep = example('dem_sweep-minimal.json');
  longSweep.params.run_s = 120;
  longSweep.name = 'to be cancelled';
  const longId = await submit(longSweep);
  // On the list, its link stays the same node, with the focus, through its
  // events (a link redrawn under the pointer would miss the click).
  await go('#/');
  await see('the long sweep running', { sel: `tr[data-job="${longId}"] .state`, is: 'running' });
  await kept(`a[href="#/jobs/${longId}"]`, true);
  await go(`#/jobs/${longId}`);
  await see('no result yet', { sel: '#result', has: 'not available yet' });
  await see('the sweep running', { sel: '#job-state', is: 'running' });
  await kept('#cancel', false);
  await page.click('#cancel');
  await see('the sweep cancelled', { sel: '#job-state', is: 'cancelled' }, 120000);
  await see('no cancel button', { sel: '#cancel', count: 0 });
  await see('no result', { sel: '#result', has: 'cancelled before it finished' });
  // Its angles no longer read as waiting or running.
  await see('its angles ended', { sel: '.angles', lacks: ['pending', 'running', 'ETA'] });
  await shot('job-cancelled');

  // A failed job: its error with code and field; no plot, in words.
  const failId = await submit({ kind: 'landscape', name: 'fails', preset: 'ocr-fig5',
                                params: { solver: { max_steps: 10 } } });
  await go(`#/jobs/${failId}`);
  await see('the job failed', { sel: '#job-state', is: 'failed' });
  await see('its error', { sel: '#status .notice.error', has: 'validation_failed: params.solver.max_steps' });
  await see('its field', { sel: '#status .notice.error', has: '(field params.solver.max_steps)' });
  await see('no result', { sel: '#result', has: 'The job failed, so it has no result' });
  await see('no plot', { sel: '#plots', count: 0 });
  await shot('job-failed');

  // A job that does not exist: said in words.
  expected.push(['GET', '/v1/jobs/999999', 404]);
  await go('#/jobs/999999');
  await see('the missing job', { sel: '.notice.error', has: 'There is no job 999999' });
  await shot('job-missing');
  allowConsole(/status of 404/);
  await until('the provoked 404', () => expected.length === 0, 10000);

  // Keyboard: from the filters, Tab reaches the newest job's link and
  // Enter opens its page.
  await go('#/');
  await see('the list', { sel: 'tbody tr' });
  await page.focus('#filter-kind');
  await page.keyboard.press('Tab');
  const newest = await page.evaluate(() => document.querySelector('tbody tr').getAttribute('data-job'));
  assert.equal(await page.evaluate(() => document.activeElement.getAttribute('href')), `#/jobs/${newest}`);
  await page.keyboard.press('Enter');
  await see('the newest job page', { sel: 'h1', has: `Job ${newest}` });

  // Every page the journey left gave its stream back: one is open, this tab's.
  await until('one open stream', async () => await openStreams() === 1);

  assert.deepEqual(problems, [], problems.join('\n'));
}

module.exports = { journey, watch, until, sleep, post, submit, getJSON, openStreams, BASE, TOKEN, SHOTS, auth };
