// e2e: the web page in headless Chromium against a real creepd
// (run_browser.py).  Jobs submitted through the API appear and progress
// live on the list; each job page draws its plots with the expected series
// and axis labels; the editor shows a 422 beside the field it names;
// cancel works; missing jobs and results are said in words; and no request
// fails (but the ones the test provokes) and no console error appears.
const { test, expect } = require('@playwright/test');
const fs = require('fs');
const path = require('path');

const TOKEN = process.env.CREEPD_TOKEN;
const SHOTS = process.env.CREEPD_ARTIFACTS;
const EXAMPLES = process.env.CREEPD_EXAMPLES;
const auth = { Authorization: 'Bearer ' + TOKEN };

const example = name => JSON.parse(fs.readFileSync(path.join(EXAMPLES, name), 'utf8'));

async function submit(request, spec) {
  const resp = await request.post('/v1/jobs', { headers: auth, data: spec });
  expect(resp.status(), await resp.text()).toBe(201);
  return (await resp.json()).id;
}

async function getJSON(request, p) {
  const resp = await request.get(p, { headers: auth });
  expect(resp.status(), p).toBe(200);
  return resp.json();
}

// Every chart of the page: its plot id, series labels and axis titles.
async function charts(page) {
  return page.evaluate(() => [...document.querySelectorAll('figure.plot')].map(fig => {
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
    };
  }));
}

// Each plot on its own, beside the page's screenshot.
async function shootPlots(page, prefix) {
  const figs = page.locator('figure.plot');
  for (let i = 0; i < await figs.count(); i++) {
    const id = await figs.nth(i).getAttribute('data-plot');
    await figs.nth(i).screenshot({ path: path.join(SHOTS, `${prefix}-${id}.png`) });
  }
}

const unit = /\(.+\)$/; // every axis title ends with its unit in parentheses

test('the web page: jobs, live progress, plots, editor, cancel', async ({ page, request }) => {
  const problems = [];
  const expected = [];     // [method, path, status] the test provokes on purpose
  page.on('console', m => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', e => problems.push('page error: ' + e.message));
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
  // The browser logs each provoked 4xx on the console too: those alone are allowed.
  const allowConsole = re => problems.splice(0, problems.length, ...problems.filter(p => !re.test(p)));

  // No token yet: the page asks for one and calls nothing.
  await page.goto('/');
  await expect(page.locator('#need-token')).toContainText('Enter your token');
  await page.fill('#token', TOKEN);
  await page.press('#token', 'Enter');
  await expect(page.locator('#live')).toHaveText('live');
  await expect(page.locator('h1')).toHaveText('Jobs');
  const navigations = [];
  page.on('framenavigated', f => { if (f === page.mainFrame()) navigations.push(f.url()); });

  // Submitted through the API, both jobs appear and move without a reload.
  const landscapeId = await submit(request, example('landscape-profile-observed.json'));
  const sweepId = await submit(request, example('dem_sweep-minimal.json'));
  const sweepRow = page.locator(`tr[data-job="${sweepId}"]`);
  const landscapeRow = page.locator(`tr[data-job="${landscapeId}"]`);
  await expect(landscapeRow).toBeVisible();
  await expect(sweepRow).toBeVisible();
  await expect(landscapeRow.locator('.state')).toHaveText('succeeded');
  await expect(sweepRow.locator('.state')).toHaveText('running');
  // One bar per angle while the sweep runs, and the bars fill.
  await expect(sweepRow.locator('ul.angles li')).toHaveCount(2);
  await expect.poll(async () => sweepRow.locator('progress').first().evaluate(p => p.value),
                    { timeout: 120000 }).toBeGreaterThan(0);
  await page.screenshot({ path: path.join(SHOTS, 'jobs-running.png'), fullPage: true });
  await expect(sweepRow.locator('.state')).toHaveText('succeeded', { timeout: 180000 });
  expect(navigations, 'the list updated without a reload').toEqual([]);
  await page.screenshot({ path: path.join(SHOTS, 'jobs.png'), fullPage: true });

  // Filters use the API's own filtering.
  await page.selectOption('#filter-kind', 'dem_sweep');
  await expect(page.locator('tbody tr')).toHaveCount(1);
  await page.selectOption('#filter-kind', '');
  await expect(page.locator('tbody tr')).toHaveCount(2);

  // The landscape job's page.
  await page.click(`a[href="#/jobs/${landscapeId}"]`);
  await expect(page.locator('h1')).toContainText(`Job ${landscapeId}`);
  await expect(page.locator('#summary')).toContainText('relief');
  await expect(page.locator('#spec')).toContainText('"kind": "landscape"');
  let cs = await charts(page);
  const byId = Object.fromEntries(cs.map(c => [c.id, c]));
  const lres = await getJSON(request, `/v1/jobs/${landscapeId}/result`);
  // z(x): each snapshot, the final profile, the exact steady state, the observed points.
  expect(byId['landscape-z'].series.length).toBe(lres.snapshots.length + 3);
  expect(byId['landscape-z'].series.join('|')).toMatch(/exact steady state.*observed \(RMSE/);
  expect(byId['landscape-S'].series.length).toBe(3); // S, the S_c line, x_c
  expect(byId['landscape-S'].series.join('|')).toMatch(/S_c = 0\.5.*x_c = /);
  expect(byId['landscape-q'].series.length).toBe(lres.snapshots.length + 1);
  for (const c of cs) { expect(c.x).toMatch(unit); expect(c.y).toMatch(unit); }
  expect(byId['landscape-z'].x).toBe('x (m)');
  expect(byId['landscape-z'].y).toBe('z (m)');
  await page.screenshot({ path: path.join(SHOTS, 'job-landscape.png'), fullPage: true });
  await shootPlots(page, 'plot-landscape');

  // A 422 from the editor is shown beside its field.
  const bad = { kind: 'landscape', preset: 'ocr-fig5', params: { cells: 1 } };
  await page.fill('#editor', JSON.stringify(bad, null, 2));
  expected.push(['POST', '/v1/jobs', 422]);
  await page.click('#submit-copy');
  const err = page.locator('.editor .field-error');
  await expect(err).toContainText('422 validation_failed');
  await expect(err.locator('.field')).toHaveText('params.cells');
  expect(await page.evaluate(() => {
    const a = document.getElementById('editor');
    return a.value.slice(a.selectionStart, a.selectionEnd);
  })).toBe('"cells"');
  await page.screenshot({ path: path.join(SHOTS, 'job-editor-422.png'), fullPage: true });
  allowConsole(/status of 422/);
  expect(expected, 'the provoked 422 happened').toEqual([]);

  // The sweep's page: every plot of item 4 with its series.
  await page.goto(`/#/jobs/${sweepId}`);
  await expect(page.locator('#plots figure')).toHaveCount(7);
  cs = await charts(page);
  const sres = await getJSON(request, `/v1/jobs/${sweepId}/result`);
  const done = sres.angles.filter(a => a.state !== 'failed');
  const has = (a, key, log) => a.profile[key].some(v => v !== null && (!log || v > 0));
  const s = Object.fromEntries(cs.map(c => [c.id, c]));
  const zc = done.filter(a => a.z_c_m !== null && a.u_x_c_m_s > 0).length;
  expect(s['sweep-ux'].series.length).toBe(done.filter(a => has(a, 'u_x_m_s', true)).length + zc);
  expect(s['sweep-ux'].xType).toBe('logarithmic');
  expect(s['sweep-mu'].series.length).toBe(done.filter(a => has(a, 'mu')).length +
                                           done.filter(a => has(a, 'mu_grain')).length);
  expect(s['sweep-phi'].series.length).toBe(done.filter(a => has(a, 'packing_fraction')).length);
  expect(s['sweep-I'].series.length).toBe(done.filter(a => has(a, 'inertial_number', true)).length);
  const coll = s['sweep-collapse'];
  expect(coll.yType).toBe('logarithmic');
  expect(coll.series[0]).toMatch(/^points A=0/);
  if (sres.collapse.creep_fit.k !== null) expect(coll.series.join('|')).toMatch(/exp\(k\(x−1\)\)/);
  expect(s['sweep-muc'].series.join('|')).toMatch(/μ_c A = 0 m.*repose angle/);
  expect(s['sweep-surface'].series.join('|')).toMatch(/surface u_x A = 0 m.*repose angle/);
  for (const c of cs) if (!c.nodata) { expect(c.x).toMatch(unit); expect(c.y).toMatch(unit); }
  expect(s['sweep-ux'].x).toBe('u_x (m/s)');
  await page.screenshot({ path: path.join(SHOTS, 'job-sweep.png'), fullPage: true });
  await shootPlots(page, 'plot-sweep');

  // A flux fit: points, one curve per law, the parameter table.
  const fitId = await submit(request, example('flux_fit-synthetic.json'));
  await page.goto(`/#/jobs/${fitId}`);
  await expect(page.locator('#fit-params tbody tr')).toHaveCount(3, { timeout: 60000 });
  cs = await charts(page);
  expect(cs[0].series.length).toBe(1 + 3);
  expect(cs[0].x).toBe('S (m/m)');
  expect(cs[0].y).toBe('q_s (m²/yr)');
  await page.screenshot({ path: path.join(SHOTS, 'job-flux-fit.png'), fullPage: true });
  await shootPlots(page, 'plot-flux-fit');

  // Cancel a running sweep from its page; the page follows it live.
  const longSweep = example('dem_sweep-minimal.json');
  longSweep.params.run_s = 120;
  longSweep.name = 'to be cancelled';
  const longId = await submit(request, longSweep);
  await page.goto(`/#/jobs/${longId}`);
  await expect(page.locator('#result')).toContainText('not available yet');
  await expect(page.locator('#job-state')).toHaveText('running', { timeout: 60000 });
  await page.click('#cancel');
  await expect(page.locator('#job-state')).toHaveText('cancelled', { timeout: 120000 });
  await expect(page.locator('#cancel')).toHaveCount(0);
  await expect(page.locator('#result')).toContainText('cancelled before it finished');
  await page.screenshot({ path: path.join(SHOTS, 'job-cancelled.png'), fullPage: true });

  // A failed job: its error with code and field; no plot, in words.
  const failId = await submit(request, { kind: 'landscape', name: 'fails', preset: 'ocr-fig5',
                                         params: { solver: { max_steps: 10 } } });
  await page.goto(`/#/jobs/${failId}`);
  await expect(page.locator('#job-state')).toHaveText('failed', { timeout: 60000 });
  await expect(page.locator('#status .notice.error')).toContainText('validation_failed: params.solver.max_steps');
  await expect(page.locator('#status .notice.error')).toContainText('(field params.solver.max_steps)');
  await expect(page.locator('#result')).toContainText('The job failed, so it has no result');
  await expect(page.locator('#plots')).toHaveCount(0);
  await page.screenshot({ path: path.join(SHOTS, 'job-failed.png'), fullPage: true });

  // A job that does not exist: said in words.
  expected.push(['GET', '/v1/jobs/999999', 404]);
  await page.goto('/#/jobs/999999');
  await expect(page.locator('.notice.error')).toContainText('There is no job 999999');
  await page.screenshot({ path: path.join(SHOTS, 'job-missing.png'), fullPage: true });
  allowConsole(/status of 404/);
  expect(expected, 'the provoked 404 happened').toEqual([]);

  // Keyboard: from the filters, Tab reaches the newest job's link and
  // Enter opens its page.
  await page.goto('/');
  await expect(page.locator('tbody tr').first()).toBeVisible();
  await page.focus('#filter-kind');
  await page.keyboard.press('Tab');
  const newest = await page.locator('tbody tr').first().getAttribute('data-job');
  expect(await page.evaluate(() => document.activeElement.getAttribute('href'))).toBe(`#/jobs/${newest}`);
  await page.keyboard.press('Enter');
  await expect(page.locator('h1')).toContainText(`Job ${newest}`);

  // Every page the test left gave its stream back: one is open, this tab's.
  const streams = async () => {
    const text = await (await request.get('/metrics', { headers: auth })).text();
    return Number(/^creepd_event_streams (\d+)$/m.exec(text)[1]);
  };
  await expect.poll(streams, { timeout: 60000 }).toBe(1);

  expect(problems, problems.join('\n')).toEqual([]);
});
