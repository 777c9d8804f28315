// long_open: a page left open for a day, compressed in time (Chromium,
// run_browser.py starts creepd with event_stream_lifetime_s = 1, so the
// stream ends and the page reconnects with Last-Event-ID every few
// seconds).  For about CREEPD_LONG_OPEN_S (75) seconds the tab sits on the
// jobs list while rounds of job churn publish a few thousand events
// (arrays of 100 jobs queued behind their first, which is then cancelled,
// so the other 99 fail at once), and now and then goes to a job page with
// plots and back.  Then: the JS heap after a forced GC stays within 1 MiB
// of where it began and the DOM within 10 %, no chart is left alive, the
// page received every event exactly once (its count against the ids, no
// reset) and its list is the API's, the daemon's sockets stay few; and
// once the tab closes, the daemon's open streams and sockets are back to
// what they were before it opened.
// The figures are printed.
const { test } = require('@playwright/test');
const assert = require('node:assert/strict');
const fs = require('fs');
const path = require('path');
const { watch, until, sleep, post, submit, getJSON, openStreams, BASE, TOKEN, SHOTS, auth } = require('./journey.js');

const OPEN_S = Number(process.env.CREEPD_LONG_OPEN_S || 75);
const PID = process.env.CREEPD_PID;
const ARRAY = 100;

// The daemon's open sockets (its listening ones and every connection).
const sockets = () => fs.readdirSync(`/proc/${PID}/fd`).filter(fd => {
  try { return fs.readlinkSync(`/proc/${PID}/fd/${fd}`).startsWith('socket:'); } catch (e) { return false; }
}).length;
const rssKiB = () => Number(/^VmRSS:\s+(\d+) kB/m.exec(fs.readFileSync(`/proc/${PID}/status`, 'utf8'))[1]);
const seq = id => Number(/^\d+-(\d+)$/.exec(id)[1]);

// One round: 100 jobs queued behind the first, which is cancelled, so the
// other 99 fail at once (dependency_failed): 200 events, no computing.
async function churn() {
  const tiny = { kind: 'landscape', preset: 'ocr-fig5', params: { cells: 5 } };
  const specs = [{ ...tiny, name: 'churn head', params: { cells: 400 } }];
  for (let i = 1; i < ARRAY; i++) specs.push({ ...tiny, name: 'churn', after: [{ array_index: 0 }] });
  const head = (await post(specs)).jobs[0].id;
  const del = await fetch(`${BASE}/v1/jobs/${head}`, { method: 'DELETE', headers: auth });
  assert.ok(del.status === 200 || del.status === 409, `cancel ${head}: ${del.status} ${await del.text()}`);
}

test('a page left open: no leak on either side, every event once', async ({ page }) => {
  test.setTimeout(OPEN_S * 1000 + 120000);
  const { problems } = watch(page);
  let listReads = 0; // GET /v1/jobs?...: one per burst of new jobs, not one per job
  page.on('request', r => { if (new URL(r.url()).pathname === '/v1/jobs') listReads++; });

  const sockets0 = sockets(), streams0 = await openStreams(), rss0 = rssKiB();
  // A finished job with plots, for the visits to a job page.
  const plotted = await submit({ kind: 'landscape', preset: 'ocr-fig5' });
  await until('the plotted job', async () => (await getJSON(`/v1/jobs/${plotted}`)).state === 'succeeded');

  await page.goto(BASE + '/');
  await page.fill('#token', TOKEN);
  await page.press('#token', 'Enter');
  await page.waitForFunction(() => document.getElementById('live').textContent === 'live');
  const cdp = await page.context().newCDPSession(page);
  const heap = async () => {
    await cdp.send('HeapProfiler.collectGarbage');
    return (await cdp.send('Runtime.getHeapUsage')).usedSize;
  };
  const dom = () => page.evaluate(() => document.getElementsByTagName('*').length);
  const visit = async () => {
    await page.evaluate(id => { location.hash = `#/jobs/${id}`; }, plotted);
    await page.waitForFunction(() => document.querySelectorAll('#plots canvas').length === 3);
    await page.evaluate(() => { location.hash = '#/'; });
    await page.waitForFunction(() => document.querySelector('h1')?.textContent === 'Jobs' &&
                                     document.querySelectorAll('tbody tr').length > 0);
  };

  // A first round and visit warm the page up; then the figures to compare.
  await churn();
  await visit();
  await sleep(4000);
  const heap0 = await heap(), dom0 = await dom();

  const t0 = Date.now();
  let rounds = 1, peakSockets = 0;
  while (Date.now() - t0 < OPEN_S * 1000) {
    await churn();
    rounds++;
    peakSockets = Math.max(peakSockets, sockets());
    if (rounds % 4 === 0) await visit();
    await sleep(3000);
  }
  // Quiet: the last events arrive (the stream may be between two lives).
  await page.evaluate(() => { location.hash = '#/'; });
  await sleep(5000);
  const newest = await (async () => {
    // A bad Last-Event-ID is answered by a reset whose id is the newest event's.
    const resp = await fetch(BASE + '/v1/events', { headers: { ...auth, 'Last-Event-ID': 'x' } });
    const reader = resp.body.getReader();
    let text = '';
    while (!/id: (\S+)\nevent: reset/.test(text)) text += new TextDecoder().decode((await reader.read()).value);
    await reader.cancel();
    return /id: (\S+)\nevent: reset/.exec(text)[1];
  })();
  await until('the page has the newest event', () => page.evaluate(n => document.getElementById('live').dataset.last === n,
                                                                   newest), 20000);
  const stats = await page.evaluate(() => ({ ...document.getElementById('live').dataset }));
  const heap1 = await heap(), dom1 = await dom();
  const charts = await page.evaluate(() => Object.keys(Chart.instances).length);
  const shown = await page.evaluate(() => [...document.querySelectorAll('tbody tr')].map(tr =>
    [Number(tr.dataset.job), tr.querySelector('.state').textContent]));
  const api = (await getJSON('/v1/jobs?limit=20')).jobs.map(j => [j.id, j.state]);
  await page.screenshot({ path: path.join(SHOTS, 'long-open-jobs.png'), fullPage: true });

  const received = Number(stats.events), span = seq(stats.last) - seq(stats.first) + 1;
  console.log(`long-open: ${((Date.now() - t0) / 1000).toFixed(0)} s open, ${rounds} rounds, ` +
              `${received} events received (ids ${stats.first} .. ${stats.last}: ${span}), ` +
              `${stats.connections} connections, ${stats.resets} resets, ${listReads} reads of the list`);
  console.log(`long-open: JS heap after GC ${(heap0 / 1048576).toFixed(2)} MiB at the start, ` +
              `${(heap1 / 1048576).toFixed(2)} MiB at the end; DOM nodes ${dom0} -> ${dom1}; ` +
              `charts alive ${charts}`);

  assert.equal(stats.resets, '0', 'no reset: the ring held every event across the reconnections');
  assert.equal(received, span, 'every event once: as many received as ids between the first and the last');
  assert.ok(Number(stats.connections) >= OPEN_S / 10, `the stream was renewed (${stats.connections} connections)`);
  assert.ok(received >= 1000 * OPEN_S / 75, `a few thousand events (${received})`);
  assert.deepEqual(shown, api, 'the list is the API\'s first page');
  // 1 MiB over 5000 events: a leak of 200 bytes an event would show.
  assert.ok(heap1 <= heap0 + 1048576, `the JS heap stays bounded (${heap0} -> ${heap1} bytes)`);
  assert.ok(dom1 <= dom0 * 1.1 + 20, `the DOM stays bounded (${dom0} -> ${dom1} nodes)`);
  assert.equal(charts, 0, 'the job pages left destroyed their charts');
  // The listening socket, the stream, and what the page and the test have
  // in flight: an ended stream's connection does not linger.
  assert.ok(peakSockets <= sockets0 + 6, `the daemon's sockets stay few while the tab is open (${peakSockets})`);
  assert.ok(listReads <= 4 * rounds, `the list was read once or twice a round, not once a job (${listReads})`);

  // The tab closes: its stream and connections are given back.
  await page.close();
  await until('the streams back to their count before', async () => await openStreams() === streams0, 30000);
  await until('the sockets back to their count before', () => sockets() === sockets0, 30000);
  console.log(`long-open: daemon streams ${streams0} -> ${await openStreams()}, sockets ${sockets0} -> ` +
              `${sockets()} (at most ${peakSockets} while open), RSS ${(rss0 / 1024).toFixed(1)} -> ${(rssKiB() / 1024).toFixed(1)} MiB`);
  assert.deepEqual(problems, [], problems.join('\n'));
});
