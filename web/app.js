// app: the page's shell: the token field, the one event stream of the tab,
// and the hash routes #/ (jobs) and #/jobs/ID (a job).
import { token, setToken } from './api.js';
import { EventStream } from './events.js';
import { JobsPage } from './jobs.js';
import { JobPage } from './job.js';

const main = document.getElementById('main');
const live = document.getElementById('live');
const tokenInput = document.getElementById('token');
let page = null;

const STATE_TEXT = { live: 'live', connecting: 'connecting…', unauthorized: 'no valid token: not live',
                     stopped: 'not connected' };
const stream = new EventStream((type, data) => {
  showStats();
  if (page) page.onEvent(type, data);
}, state => {
  live.textContent = STATE_TEXT[state] || state;
  live.classList.toggle('on', state === 'live');
  showStats();
});

// The live indicator's tooltip: what this tab's stream has brought so far.
function showStats() {
  const s = stream.stats;
  live.title = `${s.events} events since this tab opened (ids ${s.first || '–'} to ${s.last || '–'}), ` +
               `${s.connections} connections, ${s.resets} resets`;
  live.dataset.events = s.events;
  live.dataset.first = s.first || '';
  live.dataset.last = s.last || '';
  live.dataset.connections = s.connections;
  live.dataset.resets = s.resets;
}

function route() {
  if (page) page.destroy();
  page = null;
  const hash = location.hash.replace(/^#/, '') || '/';
  const [path, query] = hash.split('?');
  const m = path.match(/^\/jobs\/([1-9][0-9]{0,17})$/);
  if (!token()) {
    // Every API call but the health check needs one: ask before calling.
    page = null;
    main.replaceChildren(Object.assign(document.createElement('div'), {
      className: 'notice', id: 'need-token',
      textContent: 'Enter your token above to see the jobs (the daemon wrote the first admin\'s to DATA_DIR/admin.token; creepd user token NAME makes one).' }));
    return;
  }
  page = m ? new JobPage(main, Number(m[1])) : new JobsPage(main, new URLSearchParams(query || ''));
  page.render();
  main.focus();
}

document.getElementById('token-form').addEventListener('submit', e => {
  e.preventDefault();
  setToken(tokenInput.value.trim());
  tokenInput.value = '';
  tokenInput.placeholder = token() ? 'token set for this tab' : 'Bearer token (kept for this tab only)';
  if (token()) stream.restart(); else stream.stop();
  route();
});
document.getElementById('token-forget').addEventListener('click', () => {
  setToken('');
  tokenInput.placeholder = 'Bearer token (kept for this tab only)';
  stream.stop();
  route();
});
window.addEventListener('hashchange', route);
// A closed or hidden-for-good tab gives its connection back at once.
window.addEventListener('pagehide', () => stream.stop());
window.addEventListener('pageshow', e => { if (e.persisted) stream.start(); });

if (token()) {
  tokenInput.placeholder = 'token set for this tab';
  stream.start();
}
route();
