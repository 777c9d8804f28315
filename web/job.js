// job: one job's page (#/jobs/ID): status, error, spec, summary, downloads,
// cancel, "submit a copy", and the result's plots.
import { api, download, ApiError } from './api.js';
import { el, fmtTime, fmtDuration, elapsed, stateBadge, progressView, notice } from './ui.js';
import { plot, landscapePlots, sweepPlots, fluxFitPlots, fluxFitTable } from './plots.js';

const FINAL = ['succeeded', 'failed', 'cancelled'];

export class JobPage {
  constructor(root, id) {
    this.root = root;
    this.id = id;
    this.charts = [];
    this.tick = setInterval(() => this.refreshElapsed(), 1000);
  }

  destroy() {
    clearInterval(this.tick);
    this.gone = true;
    this.destroyCharts();
  }

  async render() {
    this.root.replaceChildren(el('h1', {}, `Job ${this.id}`), el('p', { class: 'msg' }, 'loading…'));
    let job;
    try {
      job = await api(`/v1/jobs/${this.id}`);
    } catch (e) {
      if (this.gone) return;
      this.root.replaceChildren(el('h1', {}, `Job ${this.id}`), notice(
        e.status === 404 ? `There is no job ${this.id}, or it is not yours to see.`
          : e.status === 401 ? 'The daemon needs a token: enter yours above.'
            : `The job could not be read: ${e.message}`, 'error'),
        el('p', {}, el('a', { href: '#/' }, '← all jobs')));
      return;
    }
    // Left while the job was read: the page shown now is another's.
    if (this.gone) return;
    this.job = job;
    this.status = el('section', { id: 'status', 'aria-live': 'polite' });
    this.parts = this.buttons = null; // drawStatus makes them anew in this section
    this.resultBox = el('section', { id: 'result' });
    this.root.replaceChildren(
      el('p', {}, el('a', { href: '#/' }, '← all jobs')),
      el('h1', {}, `Job ${job.id}: ${job.name || job.kind}`),
      this.status,
      this.resultBox,
      this.specSection(job),
      this.copySection(job));
    this.drawStatus();
    await this.drawResult();
    // An event that came while the job was being read may be newer than
    // what was read: read it again once.
    if (this.missed) {
      this.missed = false;
      try { this.onEvent('job', await api(`/v1/jobs/${this.id}`)); } catch (e) { /* the next event will do */ }
    }
  }

  drawStatus() {
    const j = this.job;
    const err = j.error ? notice([`${j.error.code}: ${j.error.message}`,
      j.error.field ? ` (field ${j.error.field})` : ''].join(''), 'error') : null;
    const facts = el('dl', { class: 'facts' },
      el('dt', {}, 'State'), el('dd', { id: 'job-state' }, stateBadge(j.state)),
      el('dt', {}, 'Kind'), el('dd', {}, j.kind),
      el('dt', {}, 'Owner'), el('dd', {}, j.owner || '–'),
      el('dt', {}, 'Submitted'), el('dd', {}, fmtTime(j.created_at)),
      el('dt', {}, 'Started'), el('dd', {}, fmtTime(j.started_at)),
      el('dt', {}, 'Finished'), el('dd', {}, fmtTime(j.finished_at)),
      el('dt', {}, 'Elapsed'), el('dd', { class: 'elapsed' }, fmtDuration(elapsed(j))),
      el('dt', {}, 'Spec hash'), el('dd', {}, el('code', {}, j.spec_hash || '–')),
      el('dt', {}, 'Progress'), el('dd', {}, progressView(j)));
    // The facts and error are redrawn on every event; the buttons only when
    // the state changes them.  A button replaced under the pointer between
    // press and release gets no click (and one replaced under the keyboard
    // loses its focus): progress events come every progress_interval_ms.
    if (!this.parts) {
      this.parts = { facts: el('div', {}), err: el('div', {}), actions: el('div', { class: 'actions' }) };
      this.status.replaceChildren(el('h2', {}, 'Status'), this.parts.facts, this.parts.err, this.parts.actions);
    }
    this.parts.facts.replaceChildren(facts);
    this.parts.err.replaceChildren(...(err ? [err] : []));
    const buttons = `${j.state} ${j.purged_at || ''}`;
    if (buttons === this.buttons) return;
    this.buttons = buttons;
    const actions = [];
    if (j.state === 'queued' || j.state === 'running')
      actions.push(el('button', { id: 'cancel', type: 'button', onclick: () => this.cancel() }, 'Cancel job'));
    if (j.state === 'succeeded' && !j.purged_at) {
      actions.push(
        el('button', { id: 'dl-h5', type: 'button', onclick: () => this.save(`/v1/jobs/${j.id}/result.h5`, `job-${j.id}.h5`) }, 'Download HDF5'),
        el('button', { id: 'dl-json', type: 'button', onclick: () => this.save(`/v1/jobs/${j.id}/result`, `job-${j.id}.json`) }, 'Download JSON'));
    }
    this.parts.actions.replaceChildren(...actions);
  }

  refreshElapsed() {
    const e = this.status && this.status.querySelector('.elapsed');
    if (e && this.job && this.job.state === 'running') e.textContent = fmtDuration(elapsed(this.job));
  }

  async save(path, name) {
    try { await download(path, name); } catch (e) { this.status.append(notice('Download failed: ' + e.message, 'error')); }
  }

  async cancel() {
    try {
      this.job = await api(`/v1/jobs/${this.id}`, { method: 'DELETE' });
      this.drawStatus();
    } catch (e) {
      this.status.append(notice(`Cancel refused: ${e.message}`, 'error'));
    }
  }

  specSection(job) {
    const text = JSON.stringify(job.spec, null, 2);
    const pre = el('pre', { id: 'spec', tabindex: '0', 'aria-label': 'job spec' }, text);
    const copied = el('span', { class: 'msg', role: 'status' });
    return el('section', {}, el('h2', {}, 'Spec'),
      el('div', { class: 'actions' }, el('button', { type: 'button', id: 'copy-spec', onclick: async () => {
        try { await navigator.clipboard.writeText(text); copied.textContent = 'copied'; }
        catch (e) { copied.textContent = 'select the text and copy it (the browser refused)'; }
      } }, 'Copy spec'), copied), pre);
  }

  copySection(job) {
    const area = el('textarea', { id: 'editor', spellcheck: 'false', 'aria-label': 'spec of the copy',
                                  'aria-describedby': 'editor-error' }, JSON.stringify(job.spec, null, 2));
    const side = el('div', { id: 'editor-error', 'aria-live': 'assertive' });
    const submit = async () => {
      side.replaceChildren();
      let body;
      try { body = JSON.stringify(JSON.parse(area.value)); } catch (e) {
        side.replaceChildren(el('div', { class: 'field-error', role: 'alert' }, 'Not JSON: ' + e.message));
        return;
      }
      try {
        const made = await api('/v1/jobs', { method: 'POST', body });
        side.replaceChildren(el('p', {}, 'Submitted: ', el('a', { href: '#/jobs/' + made.id, id: 'copy-link' }, `job ${made.id}`)));
      } catch (e) {
        if (!(e instanceof ApiError)) throw e;
        side.replaceChildren(el('div', { class: 'field-error', role: 'alert', 'data-field': e.field || '' },
          e.field ? el('div', {}, 'Field ', el('span', { class: 'field' }, e.field)) : null,
          el('div', {}, `${e.status} ${e.code}: ${e.message}`)));
        if (e.field) selectField(area, e.field);
      }
    };
    return el('section', {}, el('h2', {}, 'Submit a copy'),
      el('div', { class: 'editor' }, area, side),
      el('div', { class: 'actions' }, el('button', { type: 'button', id: 'submit-copy', onclick: submit }, 'Submit copy')));
  }

  async drawResult() {
    const j = this.job;
    this.destroyCharts();
    const box = this.resultBox;
    if (j.state === 'queued' || j.state === 'running') {
      box.replaceChildren(el('h2', {}, 'Result'), notice(`The result is not available yet: the job is ${j.state}.`));
      return;
    }
    if (j.state === 'failed') {
      box.replaceChildren(el('h2', {}, 'Result'), notice('The job failed, so it has no result (its error is above).', 'error'));
      return;
    }
    if (j.purged_at) {
      box.replaceChildren(el('h2', {}, 'Result'), notice(`The result was purged on ${fmtTime(j.purged_at)} (retention); the row is kept.`));
      return;
    }
    const partial = /partial result kept/.test((j.progress && j.progress.message) || '');
    if (j.state === 'cancelled' && !partial) {
      box.replaceChildren(el('h2', {}, 'Result'), notice('The job was cancelled before it finished, so it has no result.'));
      return;
    }
    let result, summary;
    try {
      [result, summary] = await Promise.all([api(`/v1/jobs/${j.id}/result`), api(`/v1/jobs/${j.id}/summary`)]);
    } catch (e) {
      if (this.gone) return;
      box.replaceChildren(el('h2', {}, 'Result'), notice(e.status === 409
        ? `The job is ${j.state} and has no result.` : `The result could not be read: ${e.message}`, e.status === 409 ? '' : 'error'));
      return;
    }
    // Left while the result was read: charts drawn now would never be
    // destroyed (Chart.js keeps every chart until then).
    if (this.gone) return;
    const plots = el('div', { class: 'plots', id: 'plots' });
    const extra = [];
    let specs = [];
    if (j.kind === 'landscape') specs = landscapePlots(result);
    else if (j.kind === 'dem_sweep') {
      const s = sweepPlots(result);
      specs = s.specs;
      if (s.message) extra.push(notice(s.message, specs.length ? '' : 'error'));
    } else if (j.kind === 'flux_fit') {
      specs = fluxFitPlots(result, j.params);
      extra.push(el('h3', {}, 'Fitted parameters'), fluxFitTable(result));
    } else extra.push(notice(`No plots for the kind ${j.kind}.`));
    box.replaceChildren(el('h2', {}, 'Result'), el('pre', { id: 'summary' }, summary), ...extra, plots);
    for (const s of specs) {
      const { fig, chart } = plot(s);
      plots.append(fig);
      if (chart) this.charts.push(chart);
    }
  }

  destroyCharts() {
    for (const c of this.charts) c.destroy();
    this.charts = [];
  }

  onEvent(type, data) {
    if (type === 'reset') { this.render(); return; }
    if (type !== 'job' || data.id !== this.id) return;
    if (!this.job) { this.missed = true; return; }
    const was = this.job.state;
    // The event carries the summary object; keep the spec and params.
    this.job = { ...this.job, ...data };
    this.drawStatus();
    if (was !== data.state && FINAL.includes(data.state)) this.drawResult();
  }
}

// Selects, in the editor, the key the field path ends with
// ("params.grains.count" -> "count"), so that the error sits by it.
function selectField(area, field) {
  const parts = field.split('.').filter(p => !/^\d+$/.test(p.replace(/\[\d+\]/g, '')));
  const key = (parts[parts.length - 1] || '').replace(/\[\d+\]$/, '');
  const at = key ? area.value.indexOf(`"${key}"`) : -1;
  if (at < 0) return;
  area.focus();
  area.setSelectionRange(at, at + key.length + 2);
}
