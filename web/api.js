// api: the daemon's HTTP API from the page.  The token lives in this tab's
// sessionStorage and goes only into the Authorization header, never into
// a URL (docs/web.md, "Tokens").
const TOKEN_KEY = 'creepd.token';

export function token() { return sessionStorage.getItem(TOKEN_KEY) || ''; }
export function setToken(t) {
  if (t) sessionStorage.setItem(TOKEN_KEY, t);
  else sessionStorage.removeItem(TOKEN_KEY);
}

export function authHeaders(extra = {}) {
  const h = { ...extra };
  if (token()) h.Authorization = 'Bearer ' + token();
  return h;
}

// An answer of 4xx/5xx: the daemon's error object (code, message, field).
export class ApiError extends Error {
  constructor(status, error) {
    super(error.message || ('HTTP ' + status));
    this.status = status;
    this.code = error.code || 'http_' + status;
    this.field = error.field || null;
  }
}

async function failure(resp) {
  let error = {};
  try { error = (await resp.json()).error || {}; } catch (e) { error = {}; }
  return new ApiError(resp.status, error);
}

// GET (or method) path; the JSON body, or text for text answers.
export async function api(path, { method = 'GET', body } = {}) {
  const headers = authHeaders(body === undefined ? {} : { 'Content-Type': 'application/json' });
  const resp = await fetch(path, { method, headers, body, cache: 'no-store' });
  if (!resp.ok) throw await failure(resp);
  const type = resp.headers.get('Content-Type') || '';
  return type.startsWith('application/json') ? resp.json() : resp.text();
}

// Saves what path answers as filename (the header cannot ride on a link).
export async function download(path, filename) {
  const resp = await fetch(path, { headers: authHeaders(), cache: 'no-store' });
  if (!resp.ok) throw await failure(resp);
  saveBlob(await resp.blob(), filename);
}

export function saveBlob(blob, filename) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = filename;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}
