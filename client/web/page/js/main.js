// The hvcast browser client: one tab, one Interact stream through the gateway. The view is the
// server's JPEG frames drawn into a canvas; every control becomes a ClientUpdate.
import {audioSupport, ProbeAudio} from './audio.js';
import {drawLegend} from './legend.js';
import {codeName, Link, nowUs} from './link.js';
import {attachPointerControls, Orbit} from './orbit.js';
import {PagePerf, percentile} from './perf.js';
import {makeScene, sceneNameFor, uploadFiles} from './upload.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);

const state = {
  scene: params.get('scene') || 'hcn-hnc',
  sessionId: params.get('session') || '',
  token: params.get('token') || '',
  fixedSize: parseSize(params.get('size')),
  role: '',                 // from the server: private, presenter, viewer, detached
  description: null,
  orbit: null,
  time: Number(params.get('time') || 0),
  playing: false,
  rate: 0.1,
  effects: null,            // the effects asked for; null: the scene's own
  sound: false,
  probe: '',
  cameraDirty: false,
  lastUpdateSeen: 0,        // newest update_sequence a frame reflected
  lastFrame: null,
  lastAudio: null,
  errors: [],
  notices: [],
  closed: null,
};
const perf = new PagePerf();
const audio = new ProbeAudio();
let link = null;

function parseSize(text) {
  const m = /^(\d+)x(\d+)$/.exec(text || '');
  return m ? {width: Number(m[1]), height: Number(m[2])} : null;
}

// ---- messages on the page -----------------------------------------------------------------

let bannerTimer = 0;
function banner(text, {info = false, sticky = false} = {}) {
  const b = $('banner');
  clearTimeout(bannerTimer);
  b.textContent = text;
  b.className = info ? 'info' : '';
  b.hidden = !text;
  if (text && !sticky) bannerTimer = setTimeout(() => { b.hidden = true; }, 6000);
}

function showError(text, sticky = false) {
  state.errors.push(text);
  banner(text, {sticky});
}

// ---- the view -----------------------------------------------------------------------------

const canvas = $('frame');
const context2d = canvas.getContext('2d');

function imageSize() {
  if (state.fixedSize) return state.fixedSize;
  const dpr = Math.min(window.devicePixelRatio || 1, 2);
  let w = Math.round(canvas.clientWidth * dpr), h = Math.round(canvas.clientHeight * dpr);
  const scale = Math.min(1, Math.sqrt((1920 * 1080) / Math.max(1, w * h)));  // the server's cap
  w = Math.max(64, Math.round(w * scale));
  h = Math.max(64, Math.round(h * scale));
  return {width: w - (w % 2), height: h - (h % 2)};
}

function fitCanvas() {
  const dpr = Math.min(window.devicePixelRatio || 1, 2);
  canvas.width = Math.max(1, Math.round(canvas.clientWidth * dpr));
  canvas.height = Math.max(1, Math.round(canvas.clientHeight * dpr));
}

let decoding = false;
let waiting = null;  // the newest frame that arrived while one was decoding (latest wins)

function onFrame(header, jpeg) {
  const item = {header, jpeg, arrivedUs: nowUs()};
  if (decoding) { waiting = item; return; }
  decodeAndDraw(item);
}

// WebCodecs' ImageDecoder reads the bytes where they are; createImageBitmap needs a Blob, whose
// read goes through the browser process (about 5 ms more per frame, measured in Chromium).
async function decodeJpeg(bytes) {
  if (typeof ImageDecoder !== 'undefined') {
    const decoder = new ImageDecoder({data: bytes, type: 'image/jpeg'});
    try {
      return (await decoder.decode()).image;
    } finally {
      decoder.close();
    }
  }
  return createImageBitmap(new Blob([bytes], {type: 'image/jpeg'}));
}

async function decodeAndDraw(item) {
  decoding = true;
  const t0 = performance.now();
  try {
    const bitmap = await decodeJpeg(item.jpeg);
    const decodeMs = performance.now() - t0;
    const bw = bitmap.displayWidth ?? bitmap.width, bh = bitmap.displayHeight ?? bitmap.height;
    const s = Math.min(canvas.width / bw, canvas.height / bh);
    const w = bw * s, h = bh * s;
    context2d.fillStyle = '#000';
    context2d.fillRect(0, 0, canvas.width, canvas.height);
    context2d.drawImage(bitmap, (canvas.width - w) / 2, (canvas.height - h) / 2, w, h);
    bitmap.close();
    frameShown(item.header, decodeMs, item.arrivedUs);
  } catch (e) {
    showError(`a frame could not be decoded: ${e.message}`);
  }
  decoding = false;
  if (waiting) {
    const next = waiting;
    waiting = null;
    decodeAndDraw(next);
  }
}

function frameShown(f, decodeMs, arrivedUs) {
  const seq = Number(f.update_sequence ?? 0), sent = Number(f.update_client_time_us ?? 0);
  let latency = null;
  // Only this page's own updates are on this page's clock (a viewer's frames carry the
  // presenter's).
  if (drives() && seq > state.lastUpdateSeen && sent > 0) {
    state.lastUpdateSeen = seq;
    latency = (nowUs() - sent) / 1000;
  }
  perf.frameDrawn(latency, decodeMs, (nowUs() - arrivedUs) / 1000);
  state.lastFrame = {...f, drawn_us: nowUs()};
  const t = f.scene_time ?? 0;
  const heard = audio.sceneTimeHeard();
  if (heard !== null && state.playing && state.rate) {
    perf.soundOffset(((heard - t) / state.rate) * 1000);
  }
  $('scene-time').textContent =
    `t = ${t.toFixed(3)} · ${(f.quality || '').toLowerCase()} · ${f.width}×${f.height}`;
  if (state.playing || state.role === 'viewer') $('time').value = t;
  state.time = t;
}

function showPerf() {
  const s = perf.summary();
  let av = '';
  if (s.sound_offset_p50_ms !== null && state.playing) {
    av = ` · sound ${s.sound_offset_p50_ms.toFixed(0)} ms from picture`;
  }
  $('perf').textContent = `${s.fps} fps · update→frame p50 ${s.latency_p50_ms.toFixed(1)} ms,` +
    ` p99 ${s.latency_p99_ms.toFixed(1)} ms · decode ${s.decode_p50_ms.toFixed(1)} ms${av}`;
}

// ---- audio --------------------------------------------------------------------------------

function onAudio(header, opus) {
  state.lastAudio = header;
  audio.push(header, opus);
  $('probe-info').textContent = `${header.probe}: ${(header.length_bohr ?? 0).toFixed(4)} bohr,` +
    ` ${(header.pitch_hz ?? 0).toFixed(1)} Hz`;
}

async function setSound(on) {
  if (on && !(await audio.unmute())) {
    showError(audioSupport().reason, true);
    on = false;
  }
  if (!on) audio.mute();
  state.sound = on;
  $('sound').setAttribute('aria-pressed', String(on));
  $('sound').textContent = on ? 'sound on' : 'sound off';
  if (drives()) link?.send({probe: on ? state.probe : ''});
}

// ---- the stream ---------------------------------------------------------------------------

function drives() { return state.role !== 'viewer'; }

function sendCamera() { link?.send({camera: state.orbit.camera()}); }

function sendEffects() {
  if (state.effects) link?.send({effects: {set: true, effects: state.effects}});
}

function attach(reconnected) {
  if (state.sessionId) {
    link.send({attach: {session_id: state.sessionId, token: state.token,
                        take_over: reconnected}});
  } else {
    link.send({attach: {scene: state.scene, time: state.time, camera: state.orbit.camera(),
                        image: imageSize(), audio: false}});
  }
}

// What the attach itself cannot say: sent once the role is known.
function restoreDrivenState() {
  if (!drives()) return;
  if (state.sessionId) {  // a presenter: the session keeps its own time and camera
    sendCamera();
    link.send({image: imageSize()});
  }
  sendEffects();
  if (state.sound) link.send({probe: state.probe});
  if (state.playing) link.send({play: {rate: state.rate, loop: true}});
}

function connect() {
  const url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
  link = new Link(url, {
    onOpen: attach,
    onFrame,
    onAudio,
    onNotice: (n) => {
      state.notices.push(n);
      const roleChanged = n.role && n.role !== state.role;
      if (n.role) state.role = n.role;
      $('role').textContent = state.role;
      document.body.dataset.role = state.role;
      for (const id of ['time', 'play', 'rate', 'probe', 'fx-scattering', 'fx-shading',
                        'fx-highlight', 'fx-balls', 'share']) {
        $(id).disabled = !drives() || (id === 'share' && state.role !== 'private');
      }
      if (roleChanged) restoreDrivenState();
      if (n.role === 'viewer' && n.presenter_present === false) {
        banner('the presenter has left; the view holds until they return', {info: true});
      } else if (/ignored/.test(n.message || '')) {
        banner(n.message, {info: true});
      }
    },
    onUpdateError: (e) => showError(`the server refused an update (${codeName(e.code)}): ` +
                                    `${e.message}`),
    onGatewayError: (m) => showError(`gateway: ${m}`),
    onClosed: (code, message, permanent) => {
      state.closed = {code, message, permanent};
      state.role = '';
      if (permanent) showError(`${codeName(code)}: ${message}`, true);
      else banner(`the server ended the stream (${codeName(code)}): ${message}; reconnecting…`,
                  {sticky: true});
    },
    onState: (text) => {
      if (text) banner(text, {sticky: true});
      else if (!state.closed?.permanent) banner('');
    },
  });
  link.open();
}

// ---- controls -----------------------------------------------------------------------------

function effectsFromToggles() {
  return {
    optical_model: $('fx-scattering').checked ? 'SINGLE_SCATTERING' : 'EMISSION_ABSORPTION',
    shading: $('fx-shading').checked,
    isosurface_highlight: $('fx-highlight').checked,
    balls_and_sticks: $('fx-balls').checked,
    audio: state.description.effects?.audio ?? false,
  };
}

function setUpControls() {
  const d = state.description;
  const fx = d.effects ?? {};
  $('fx-scattering').checked = fx.optical_model === 'SINGLE_SCATTERING';
  $('fx-shading').checked = !!fx.shading;
  $('fx-highlight').checked = !!fx.isosurface_highlight;
  $('fx-balls').checked = !!fx.balls_and_sticks;
  for (const id of ['fx-scattering', 'fx-shading', 'fx-highlight', 'fx-balls']) {
    $(id).addEventListener('change', () => { state.effects = effectsFromToggles(); sendEffects(); });
  }
  const probes = $('probe');
  probes.replaceChildren(...(d.probes ?? []).map((p) => {
    const o = document.createElement('option');
    o.value = p.id;
    o.textContent = `${p.id} (${(p.length_bohr_at_start ?? 0).toFixed(3)} bohr)`;
    return o;
  }));
  state.probe = d.probes?.[0]?.id ?? '';
  probes.addEventListener('change', () => {
    state.probe = probes.value;
    if (state.sound && drives()) link.send({probe: state.probe});
  });
  $('sound').disabled = !state.probe;
  $('sound').addEventListener('click', () => setSound(!state.sound));
  const support = audioSupport();
  $('audio-support').textContent = support.ok ? '' : support.reason;

  $('time').value = state.time;
  $('time').addEventListener('input', () => {
    state.time = Number($('time').value);
    link.send({time: state.time});
  });
  $('rate').addEventListener('change', () => {
    state.rate = Number($('rate').value);
    if (state.playing) link.send({play: {rate: state.rate, loop: true}});
  });
  $('play').addEventListener('click', () => {
    state.playing = !state.playing;
    $('play').textContent = state.playing ? '❚❚' : '▶';
    link.send({play: {rate: state.playing ? state.rate : 0, loop: true}});
  });
  $('share').addEventListener('click', share);

  attachPointerControls(canvas, state.orbit, () => {
    if (drives()) state.cameraDirty = true;
  });
  let resizeTimer = 0;
  new ResizeObserver(() => {
    fitCanvas();
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => { if (drives()) link?.send({image: imageSize()}); }, 200);
  }).observe(canvas);
}

// Turns this private view into a shared session this tab presents, and shows both links.
async function share() {
  const body = {scene: state.scene, time: state.time, camera: state.orbit.camera(),
                image: imageSize()};
  const r = await fetch('/api/sessions', {method: 'POST', body: JSON.stringify(body)});
  const j = await r.json();
  if (!r.ok) { showError(`share: ${j.error}`); return; }
  const base = `${location.origin}${location.pathname}?scene=${encodeURIComponent(state.scene)}` +
               `&session=${j.session_id}`;
  const presenter = `${base}&token=${j.presenter_token}`;
  $('presenter-link').value = presenter;
  $('viewer-link').value = `${base}&token=${j.viewer_token}`;
  $('share-dialog').showModal();
  state.sessionId = j.session_id;
  state.token = j.presenter_token;
  history.replaceState(null, '', presenter);
  link.stop();
  state.role = '';
  connect();
}

// The camera goes out at most once per animation frame, however fast the pointer moves.
// ---- scenes: the server's, and one made from your files -----------------------------------

function openScene(name) {
  const q = new URLSearchParams(location.search);
  q.set('scene', name);
  for (const key of ['session', 'token', 'time']) q.delete(key);
  location.search = q.toString();
}

async function setUpScenes() {
  const picker = $('scene-picker');
  try {
    const r = await fetch('/api/scenes');
    const j = await r.json();
    for (const s of j.scenes || []) {
      const option = new Option(s.name, s.name, false, s.name === state.scene);
      option.title = s.description || '';
      picker.add(option);
    }
  } catch (e) {
    picker.add(new Option(state.scene, state.scene, true, true));
  }
  picker.addEventListener('change', () => openScene(picker.value));
  const input = $('file-input');
  $('open-files').addEventListener('click', () => input.click());
  input.addEventListener('change', () => { if (input.files.length) loadFiles(input.files); });
  const view = $('view');
  view.addEventListener('dragover', (e) => {
    e.preventDefault();
    view.classList.add('dropping');
  });
  view.addEventListener('dragleave', () => view.classList.remove('dropping'));
  view.addEventListener('drop', (e) => {
    e.preventDefault();
    view.classList.remove('dropping');
    if (e.dataTransfer?.files?.length) loadFiles(e.dataTransfer.files);
  });
  showMadeScene();
}

async function loadFiles(fileList) {
  const files = [...fileList];
  const bar = $('upload-progress'), status = $('upload-status');
  const mib = (n) => (n / 1048576).toFixed(2);
  bar.hidden = false;
  bar.value = 0;
  try {
    status.textContent = `reading ${files.length} files…`;
    const uploaded = await uploadFiles(files, {onProgress: (sent, total) => {
      bar.value = total ? sent / total : 1;
      status.textContent = total ? `uploading ${mib(sent)} of ${mib(total)} MiB`
                                 : 'the server has these files already';
    }});
    status.textContent = 'making the scene…';
    const name = sceneNameFor(files);
    const made = await makeScene(name, uploaded);
    sessionStorage.setItem('hvcast-made', JSON.stringify({name, guesses: made.guesses || []}));
    openScene(name);
  } catch (e) {
    bar.hidden = true;
    status.textContent = '';
    showError(`open files: ${e.message}`, true);
  }
}

// After a scene was made from files: what the server guessed, once.
function showMadeScene() {
  const made = JSON.parse(sessionStorage.getItem('hvcast-made') || 'null');
  if (!made || made.name !== state.scene) return;
  sessionStorage.removeItem('hvcast-made');
  window.hvcast.made = made;
  $('made-title').textContent = `Scene ${made.name}, made from your files. The server guessed:`;
  const list = $('made-guesses');
  for (const g of made.guesses) list.append(Object.assign(document.createElement('li'), {textContent: g}));
  $('made-dialog').showModal();
}

function animationLoop() {
  if (state.cameraDirty && link?.connected()) {
    state.cameraDirty = false;
    sendCamera();
  }
  requestAnimationFrame(animationLoop);
}

// ---- start --------------------------------------------------------------------------------

async function describeScene() {
  for (let attempt = 0; ; ++attempt) {
    try {
      const r = await fetch(`/api/scenes/${encodeURIComponent(state.scene)}`);
      const j = await r.json();
      if (r.ok) return j;
      if (r.status !== 503 && r.status !== 504) {
        showError(`scene ${state.scene}: ${j.error}`, true);
        return null;
      }
      banner(`the server is not reachable (${j.error}); retrying…`, {sticky: true});
    } catch (e) {
      banner(`the gateway is not reachable; retrying…`, {sticky: true});
    }
    await new Promise((resolve) => setTimeout(resolve, Math.min(5000, 250 * 2 ** attempt)));
  }
}

// Scripted orbit at `rate` updates per second for `seconds`, as hvcast-client interact does:
// the benchmark's figures on the page's own clock.
async function benchmark({rate = 60, seconds = 10, warmupSeconds = 0.3} = {}) {
  const recorder = {latencies: [], decodeMs: [], inPageMs: [], frames: 0};
  const start = performance.now();
  const timer = setInterval(() => {
    const elapsed = (performance.now() - start) / 1000;
    if (elapsed >= warmupSeconds && !perf.recorder) perf.recorder = recorder;
    state.orbit.azimuth = 20 + 30 * elapsed;
    sendCamera();
  }, 1000 / rate);
  await new Promise((resolve) => setTimeout(resolve, seconds * 1000));
  clearInterval(timer);
  perf.recorder = null;
  const measured = seconds - warmupSeconds;
  return {frames: recorder.frames, fps: recorder.frames / measured,
          latency_p50_ms: percentile(recorder.latencies, 0.5),
          latency_p99_ms: percentile(recorder.latencies, 0.99), updates: recorder.latencies.length,
          decode_p50_ms: percentile(recorder.decodeMs, 0.5),
          decode_p99_ms: percentile(recorder.decodeMs, 0.99),
          in_page_p50_ms: percentile(recorder.inPageMs, 0.5),
          in_page_p99_ms: percentile(recorder.inPageMs, 0.99)};
}

async function main() {
  window.hvcast = {state, perf, audio, benchmark, summary: () => perf.summary()};
  fitCanvas();
  state.description = await describeScene();
  if (!state.description) return;
  const d = state.description;
  $('scene-name').textContent = d.name;
  document.title = `hvcast · ${d.name}`;
  drawLegend($('legend'), d.legend);
  state.orbit = new Orbit(d.framing ?? {});
  setUpControls();
  await setUpScenes();
  connect();
  requestAnimationFrame(animationLoop);
  setInterval(showPerf, 250);
}

main();
