// jobs: the job list (#/), with filters, cursor paging and live rows.
import { api } from './api.js';
import { el, fmtTime, fmtDuration, elapsed, stateBadge, progressView, notice } from './ui.js';

const STATES = ['queued', 'running', 'succeeded', 'failed', 'cancelled'];
const PAGE = 20;

export class JobsPage {
  constructor(root, query) {
    this.root = root;
    this.state = query.get('state') || '';
    this.kind = query.get('kind') || '';
    this.cursors = [];   // the cursors of the pages before this one
    this.cursor = null;  // this page's cursor (null: the newest page)
    this.rows = new Map();
    this.tick = setInterval(() => this.refreshElapsed(), 1000);
  }

  destroy() { clearInterval(this.tick); this.gone = true; }

  async render() {
    let kinds = ['landscape', 'flux_fit', 'dem_sweep'];
    try {
      const v = await api('/v1/version');
      if (Array.isArray(v.kinds) && v.kinds.length) kinds = v.kinds;
    } catch (e) { /* the defaults do */ }
    if (this.gone) return; // left while the kinds were read: main is another page's
    const select = (id, label, values, current, onchange) => el('label', {},
      label + ' ',
      el('select', { id, onchange }, el('option', { value: '' }, 'all'),
        values.map(v => el('option', { value: v, selected: v === current }, v))));
    this.root.replaceChildren(
      el('h1', {}, 'Jobs'),
      el('div', { class: 'filters' },
        select('filter-state', 'State', STATES, this.state, e => this.setFilter('state', e.target.value)),
        select('filter-kind', 'Kind', kinds, this.kind, e => this.setFilter('kind', e.target.value))),
      this.body = el('div', { id: 'jobs-body' }));
    await this.load();
  }

  setFilter(which, value) {
    this[which] = value;
    const q = new URLSearchParams();
    if (this.state) q.set('state', this.state);
    if (this.kind) q.set('kind', this.kind);
    history.replaceState(null, '', '#/' + (q.toString() ? '?' + q : ''));
    this.cursors = [];
    this.cursor = null;
    this.load();
  }

  // One read of the list at a time: a burst of events that each move the
  // page (a hundred new jobs) asks for one more read, not a hundred, and
  // an older answer never overwrites a newer one.
  async load() {
    if (this.loading) { this.again = true; return; }
    this.loading = true;
    try {
      do {
        this.again = false;
        await this.loadOnce();
      } while (this.again && !this.gone);
    } finally {
      this.loading = false;
    }
  }

  async loadOnce() {
    const q = new URLSearchParams({ limit: String(PAGE) });
    if (this.state) q.set('state', this.state);
    if (this.kind) q.set('kind', this.kind);
    if (this.cursor) q.set('cursor', this.cursor);
    let page;
    try {
      page = await api('/v1/jobs?' + q);
    } catch (e) {
      if (this.gone) return;
      this.body.replaceChildren(notice(e.status === 401
        ? 'The daemon needs a token: enter yours above (creepd user token NAME prints one).'
        : 'The job list could not be read: ' + e.message, 'error'));
      return;
    }
    this.next = page.next_cursor || null;
    this.rows.clear();
    this.tbody = el('tbody', {});
    for (const job of page.jobs) this.tbody.append(this.row(job));
    const empty = page.jobs.length ? null
      : notice(this.state || this.kind ? 'No job matches these filters.' : 'No jobs yet: submit one with creepctl or POST /v1/jobs.');
    this.body.replaceChildren(...[
      el('table', { class: 'jobs' },
        el('thead', {}, el('tr', {}, ['Id', 'Name', 'Kind', 'State', 'Owner', 'Submitted', 'Elapsed', 'Progress']
          .map(h => el('th', { scope: 'col' }, h)))),
        this.tbody),
      empty,
      el('div', { class: 'pager' },
        el('button', { id: 'newer', disabled: !this.cursors.length, onclick: () => this.page(-1) }, '← Newer'),
        el('button', { id: 'older', disabled: !this.next, onclick: () => this.page(1) }, 'Older →'))]
      .filter(Boolean));
  }

  page(dir) {
    if (dir > 0 && this.next) { this.cursors.push(this.cursor); this.cursor = this.next; }
    else if (dir < 0 && this.cursors.length) this.cursor = this.cursors.pop();
    this.load();
  }

  row(job) {
    const cells = { state: el('td', {}), elapsed: el('td', { class: 'elapsed time' }),
                    progress: el('td', { class: 'progress-cell' }) };
    const tr = el('tr', { 'data-job': job.id },
      el('td', {}, el('a', { href: '#/jobs/' + job.id }, String(job.id))),
      el('td', {}, job.name || '–'),
      el('td', {}, job.kind),
      cells.state,
      el('td', {}, job.owner || '–'),
      el('td', { class: 'time' }, fmtTime(job.created_at)),
      cells.elapsed,
      cells.progress);
    const row = { job, tr, cells };
    this.fill(row, job);
    this.rows.set(job.id, row);
    return tr;
  }

  // A changed job redraws only what changes: its row and link stay, so a
  // click or the focus on the link survives the events of a running job.
  fill(row, job) {
    row.job = job;
    row.cells.state.replaceChildren(stateBadge(job.state));
    row.cells.elapsed.textContent = fmtDuration(elapsed(job));
    row.cells.progress.replaceChildren(progressView(job));
  }

  refreshElapsed() {
    for (const { job, cells } of this.rows.values())
      if (job.state === 'running') cells.elapsed.textContent = fmtDuration(elapsed(job));
  }

  matches(job) { return (!this.state || job.state === this.state) && (!this.kind || job.kind === this.kind); }

  onEvent(type, data) {
    if (type === 'reset') { this.load(); return; }
    if (type !== 'job' || !this.tbody) return;
    const have = this.rows.get(data.id);
    if (have) {
      this.fill(have, data);
      return;
    }
    // A job newer than the newest shown joins the top of the first page.
    const newest = Math.max(0, ...this.rows.keys());
    if (this.cursor === null && data.id > newest && this.matches(data)) {
      this.tbody.prepend(this.row(data));
      this.body.querySelector('.notice')?.remove();
      if (this.rows.size > PAGE) this.load(); // the page's cursor moved: read it again
    }
  }
}
