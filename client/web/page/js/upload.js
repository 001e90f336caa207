// Your own files to the server through the gateway: each file named by its SHA-256, the server
// asked what it holds already (POST /api/uploads/check), only the missing bytes sent in 1 MiB
// chunks (POST /api/uploads/chunk, each a request of its own, so a cut upload resumes where it
// stopped), then a scene made from them (POST /api/scenes/make).

const CHUNK = 1 << 20;

// SHA-256 by the browser's own crypto where the page is a secure context (https, localhost),
// else by this script (crypto.subtle is missing on plain http at a LAN address).
export async function sha256Hex(buffer) {
  const bytes = new Uint8Array(buffer);
  const digest = globalThis.crypto?.subtle
    ? new Uint8Array(await crypto.subtle.digest('SHA-256', bytes))
    : sha256(bytes);
  return Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('');
}

// The round constants and the initial hash: the first 32 bits of the fractional parts of the
// cube and square roots of the first primes (FIPS 180-4, 4.2.2 and 5.3.3).
function primes(n) {
  const out = [];
  for (let c = 2; out.length < n; ++c) if (out.every((p) => c % p)) out.push(c);
  return out;
}
const frac32 = (x) => ((x - Math.floor(x)) * 2 ** 32) >>> 0;
const K = Uint32Array.from(primes(64), (p) => frac32(Math.cbrt(p)));
const H0 = Uint32Array.from(primes(8), (p) => frac32(Math.sqrt(p)));

export function sha256(bytes) {
  const bitLength = bytes.length * 8;
  const padded = new Uint8Array(Math.ceil((bytes.length + 9) / 64) * 64);
  padded.set(bytes);
  padded[bytes.length] = 0x80;
  const view = new DataView(padded.buffer);
  view.setUint32(padded.length - 8, Math.floor(bitLength / 2 ** 32));
  view.setUint32(padded.length - 4, bitLength >>> 0);
  const h = H0.slice();
  const w = new Uint32Array(64);
  const rotr = (x, n) => (x >>> n) | (x << (32 - n));
  for (let block = 0; block < padded.length; block += 64) {
    for (let i = 0; i < 16; ++i) w[i] = view.getUint32(block + 4 * i);
    for (let i = 16; i < 64; ++i) {
      const s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >>> 3);
      const s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >>> 10);
      w[i] = (w[i - 16] + s0 + w[i - 7] + s1) >>> 0;
    }
    let [a, b, c, d, e, f, g, k] = h;
    for (let i = 0; i < 64; ++i) {
      const t1 = (k + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + K[i] +
                  w[i]) >>> 0;
      const t2 = ((rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c))) >>> 0;
      k = g; g = f; f = e; e = (d + t1) >>> 0; d = c; c = b; b = a; a = (t1 + t2) >>> 0;
    }
    [a, b, c, d, e, f, g, k].forEach((x, i) => { h[i] = (h[i] + x) >>> 0; });
  }
  const out = new Uint8Array(32);
  const outView = new DataView(out.buffer);
  h.forEach((x, i) => outView.setUint32(4 * i, x));
  return out;
}

async function postJson(path, body) {
  const r = await fetch(path, {method: 'POST', headers: {'Content-Type': 'application/json'},
                               body: JSON.stringify(body)});
  const j = await r.json().catch(() => ({error: `${r.status} ${r.statusText}`}));
  if (!r.ok) throw new Error(j.error || `${path}: ${r.status}`);
  return j;
}

// Uploads what the server lacks of `files` (File objects). `onProgress(sent, total)` after each
// chunk. Returns [{name, sha256}] for makeScene.
export async function uploadFiles(files, {onProgress = () => {}} = {}) {
  const read = [];
  for (const file of files) {
    const buffer = await file.arrayBuffer();
    if (!buffer.byteLength) throw new Error(`${file.name}: the file is empty`);
    read.push({name: file.name, buffer, sha256: await sha256Hex(buffer)});
  }
  const held = await postJson('/api/uploads/check', {sha256: read.map((f) => f.sha256)});
  const start = new Map();
  for (const h of held.files || []) {
    const size = read.find((f) => f.sha256 === h.sha256).buffer.byteLength;
    start.set(h.sha256, h.complete ? size : (Number(h.size) === size ? Number(h.received || 0) : 0));
  }
  const distinct = [...new Map(read.map((f) => [f.sha256, f])).values()];
  const total = distinct.reduce((n, f) => n + f.buffer.byteLength - (start.get(f.sha256) || 0), 0);
  let sent = 0;
  onProgress(sent, total);
  for (const f of distinct) {
    const size = f.buffer.byteLength;
    for (let at = start.get(f.sha256) || 0; at < size; at += CHUNK) {
      const body = f.buffer.slice(at, Math.min(size, at + CHUNK));
      const q = new URLSearchParams({sha256: f.sha256, size: String(size), offset: String(at),
                                     name: f.name});
      const r = await fetch(`/api/uploads/chunk?${q}`, {method: 'POST', body});
      const j = await r.json().catch(() => ({error: `${r.status} ${r.statusText}`}));
      if (!r.ok) throw new Error(j.error || `upload of ${f.name}: ${r.status}`);
      sent += body.byteLength;
      onProgress(sent, total);
    }
  }
  return read.map(({name, sha256}) => ({name, sha256}));
}

export function makeScene(name, uploaded) {
  return postJson('/api/scenes/make', {name, replace: true, files: uploaded});
}

// A scene name from the files: the first file's name up to its first dot, in the letters a
// scene name takes.
export function sceneNameFor(files) {
  const first = [...files].map((f) => f.name).sort((a, b) => a.localeCompare(b))[0] || 'upload';
  const stem = first.split('.')[0].toLowerCase().replace(/[^a-z0-9-]+/g, '-').replace(/^-+|-+$/g, '');
  return `${stem || 'upload'}-upload`;
}
