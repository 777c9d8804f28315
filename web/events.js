// events: GET /v1/events read with fetch() and a stream parser, since
// EventSource cannot send the Authorization header and the token must not
// go into a URL (docs/web.md, "The event stream").  One stream per tab; it
// reconnects with Last-Event-ID after a drop, and a watchdog replaces a
// stream that went silent (no event and no keep-alive comment).
import { authHeaders } from './api.js';

const SILENCE_MS = 60000;

export class EventStream {
  // onEvent(type, data, id); onState('live' | 'connecting' | 'unauthorized' | 'stopped').
  constructor(onEvent, onState) {
    this.onEvent = onEvent;
    this.onState = onState;
    this.lastId = null;
    this.retryMs = 3000;
    this.abort = null;
    this.running = false;
    this.timer = null;
    // What this tab has received, shown on the live indicator: a count
    // that can be checked against the ids (docs/web.md).
    this.stats = { events: 0, first: null, last: null, connections: 0, resets: 0 };
  }

  start() {
    if (this.running) return;
    this.running = true;
    this.loop();
  }

  stop() {
    this.running = false;
    clearTimeout(this.timer);
    if (this.abort) this.abort.abort();
    this.abort = null;
    this.onState('stopped');
  }

  restart() { this.stop(); this.lastId = null; this.start(); }

  async loop() {
    while (this.running) {
      this.onState('connecting');
      const status = await this.once();
      if (!this.running) break;
      if (status === 401) { this.running = false; this.onState('unauthorized'); break; }
      await new Promise(r => { this.timer = setTimeout(r, this.retryMs); });
    }
  }

  // One connection; its HTTP status, or 0 when it ended or broke.
  async once() {
    const ctl = new AbortController();
    this.abort = ctl;
    let watchdog = setTimeout(() => ctl.abort(), SILENCE_MS);
    const alive = () => { clearTimeout(watchdog); watchdog = setTimeout(() => ctl.abort(), SILENCE_MS); };
    try {
      const headers = authHeaders({ Accept: 'text/event-stream' });
      if (this.lastId) headers['Last-Event-ID'] = this.lastId;
      const resp = await fetch('/v1/events', { headers, signal: ctl.signal, cache: 'no-store' });
      if (!resp.ok) {
        await resp.body.cancel();
        return resp.status;
      }
      this.stats.connections++;
      this.onState('live');
      const reader = resp.body.pipeThrough(new TextDecoderStream()).getReader();
      let buf = '';
      for (;;) {
        const { value, done } = await reader.read();
        if (done) return 0;
        alive();
        buf += value;
        let end;
        while ((end = buf.indexOf('\n\n')) >= 0) {
          this.dispatch(buf.slice(0, end));
          buf = buf.slice(end + 2);
        }
      }
    } catch (e) {
      return 0; // aborted or dropped: reconnect
    } finally {
      clearTimeout(watchdog);
      if (this.abort === ctl) this.abort = null;
    }
  }

  dispatch(block) {
    let type = 'message', data = [], id = null;
    for (const line of block.split('\n')) {
      if (line === '' || line.startsWith(':')) continue;
      const colon = line.indexOf(':');
      const field = colon < 0 ? line : line.slice(0, colon);
      const value = colon < 0 ? '' : line.slice(colon + 1).replace(/^ /, '');
      if (field === 'event') type = value;
      else if (field === 'data') data.push(value);
      else if (field === 'id') id = value;
      else if (field === 'retry' && /^\d+$/.test(value)) this.retryMs = Number(value);
    }
    if (id !== null) this.lastId = id;
    if (!data.length) return;
    if (type === 'reset') this.stats.resets++;
    else if (id !== null) {
      this.stats.events++;
      if (this.stats.first === null) this.stats.first = id;
      this.stats.last = id;
    }
    let parsed;
    try { parsed = JSON.parse(data.join('\n')); } catch (e) { return; }
    this.onEvent(type, parsed, id);
  }
}
