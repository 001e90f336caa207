// The tab's WebSocket to the gateway: sends ClientUpdates as JSON, decodes what comes back
// (client/web/wire.h says the format), and reconnects with backoff when the gateway or the
// server goes away. A refusal that retrying cannot fix (a bad token, an unknown scene) stops it.

// gRPC status codes after which a reconnect would be refused the same way.
const PERMANENT = new Set([3, 5, 7, 9, 16]);  // INVALID_ARGUMENT, NOT_FOUND, PERMISSION_DENIED,
                                               // FAILED_PRECONDITION, UNAUTHENTICATED
const CODE_NAMES = {0: 'OK', 1: 'CANCELLED', 3: 'INVALID_ARGUMENT', 4: 'DEADLINE_EXCEEDED',
  5: 'NOT_FOUND', 7: 'PERMISSION_DENIED', 8: 'RESOURCE_EXHAUSTED', 9: 'FAILED_PRECONDITION',
  13: 'INTERNAL', 14: 'UNAVAILABLE', 16: 'UNAUTHENTICATED'};

export function codeName(code) { return CODE_NAMES[code] ?? `code ${code}`; }

// Microseconds on a clock the page keeps for the whole visit; echoed back in frames.
export function nowUs() { return Math.round((performance.timeOrigin + performance.now()) * 1000); }

const textDecoder = new TextDecoder();

// A binary message: kind byte, header length (u32 LE), JSON header, payload.
export function decodeBinary(buffer) {
  const view = new DataView(buffer);
  const kind = view.getUint8(0);
  const length = view.getUint32(1, true);
  const header = JSON.parse(textDecoder.decode(new Uint8Array(buffer, 5, length)));
  const payload = new Uint8Array(buffer, 5 + length);
  return {kind: kind === 1 ? 'frame' : kind === 2 ? 'audio' : 'unknown', header, payload};
}

export class Link {
  // handlers: onOpen(reconnected), onFrame(header, jpegBytes), onAudio(header, opusBytes),
  // onNotice(n), onUpdateError(e), onGatewayError(message), onClosed(code, message, permanent),
  // onState(text) for the banner ('' when connected).
  constructor(url, handlers) {
    this.url = url;
    this.handlers = handlers;
    this.sequence = 0;
    this.attempt = 0;
    this.stopped = false;
    this.everOpened = false;
    this.ws = null;
  }

  open() {
    if (this.stopped) return;
    const ws = new WebSocket(this.url);
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => {
      const reconnected = this.everOpened;
      this.everOpened = true;
      this.attempt = 0;
      this.handlers.onState('');
      this.handlers.onOpen(reconnected);
    };
    ws.onmessage = (e) => this.receive(e.data);
    ws.onclose = () => {
      if (this.ws !== ws) return;
      this.ws = null;
      if (this.stopped) return;
      const delay = Math.min(5000, 250 * 2 ** this.attempt++);
      this.handlers.onState(`connection lost: reconnecting in ${(delay / 1000).toFixed(1)} s…`);
      setTimeout(() => this.open(), delay);
    };
  }

  // Ends this link for good (a new one replaces it, or the refusal is final).
  stop() {
    this.stopped = true;
    if (this.ws) this.ws.close();
    this.ws = null;
  }

  connected() { return this.ws !== null && this.ws.readyState === WebSocket.OPEN; }

  send(update) {
    if (!this.connected()) return false;
    this.ws.send(JSON.stringify({client_sequence: ++this.sequence, client_time_us: nowUs(),
                                 ...update}));
    return true;
  }

  receive(data) {
    const h = this.handlers;
    if (data instanceof ArrayBuffer) {
      const m = decodeBinary(data);
      if (m.kind === 'frame') h.onFrame(m.header.frame, m.payload);
      else if (m.kind === 'audio') h.onAudio(m.header.audio, m.payload);
      return;
    }
    const m = JSON.parse(data);
    if (m.notice) h.onNotice(m.notice);
    else if (m.error) h.onUpdateError(m.error);
    else if (m.gateway_error) h.onGatewayError(m.gateway_error.message);
    else if (m.closed) {
      const permanent = PERMANENT.has(m.closed.code);
      if (permanent) this.stop();
      h.onClosed(m.closed.code, m.closed.message, permanent);
    }
  }
}
