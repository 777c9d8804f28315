// ui: small DOM and formatting helpers shared by the pages.

// el('td', {class: 'x', onclick: f}, child, 'text', ...)
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === null || v === undefined || v === false) continue;
    if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (k === 'class') e.className = v;
    else e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined) e.append(c);
  return e;
}

export function fmtTime(iso) {
  if (!iso) return '–';
  const d = new Date(iso);
  return d.toLocaleString(undefined, { dateStyle: 'short', timeStyle: 'medium' });
}

export function fmtDuration(s) {
  if (s === null || s === undefined || !isFinite(s)) return '–';
  s = Math.max(0, Math.round(s));
  const h = Math.floor(s / 3600), m = Math.floor((s % 3600) / 60), sec = s % 60;
  if (h) return `${h} h ${m} min`;
  if (m) return `${m} min ${sec} s`;
  return `${sec} s`;
}

// Seconds from started_at to finished_at (or now, while it runs).
export function elapsed(job) {
  if (!job.started_at) return null;
  const end = job.finished_at ? Date.parse(job.finished_at) : Date.now();
  return (end - Date.parse(job.started_at)) / 1000;
}

export function stateBadge(state) { return el('span', { class: 'state ' + state }, state); }

function bar(fraction, label) {
  const p = el('progress', { max: '1', 'aria-label': label });
  p.value = Math.max(0, Math.min(1, fraction || 0));
  return p;
}

// The progress bar, percent and ETA of a job, and one bar per angle of a
// sweep (progress.angles).
export function progressView(job) {
  const pr = job.progress || {};
  const pct = Math.round(100 * (pr.fraction || 0));
  const eta = job.state === 'running' && pr.eta_s !== null && pr.eta_s !== undefined
    ? ' · ETA ' + fmtDuration(pr.eta_s) : '';
  const box = el('div', { class: 'progress' },
    el('div', { class: 'bar' }, bar(pr.fraction, `job ${job.id} progress`), ` ${pct}%${eta}`),
    el('div', { class: 'msg' }, pr.message || ''));
  // The stored progress is the last the job reported: once the job has
  // ended, an angle still waiting or running never will.
  const ended = ['succeeded', 'failed', 'cancelled'].includes(job.state);
  const angleState = st => !ended ? st : st === 'pending' ? 'not run' : st === 'running' ? 'stopped' : st;
  if (Array.isArray(pr.angles) && pr.angles.length) {
    box.append(el('ul', { class: 'angles', 'aria-label': 'angles' }, pr.angles.map(a => {
      const amp = a.perturbation_m ? ` A=${a.perturbation_m} m` : '';
      const aeta = angleState(a.state) === 'running' && a.eta_s !== undefined && a.eta_s !== null
        ? ' ETA ' + fmtDuration(a.eta_s) : '';
      return el('li', { 'data-theta': a.theta_deg },
        bar(a.fraction, `angle ${a.theta_deg} deg progress`),
        ` ${a.theta_deg}°${amp} ${angleState(a.state)} ${Math.round(100 * (a.fraction || 0))}%${aeta}`);
    })));
  }
  return box;
}

export function notice(text, kind = '') {
  return el('div', { class: 'notice ' + kind, role: kind === 'error' ? 'alert' : 'note' }, text);
}
