// The probe's sound: Opus packets (48 kHz mono, 20 ms) decoded by WebCodecs' AudioDecoder and
// scheduled on an AudioContext at their place in the stream, a short jitter buffer ahead, so the
// string is heard at the scene time the frames show. Where the buffer runs dry (packets late) or
// grows (the clocks drift) the schedule is set again.
const RATE = 48000;
const JITTER_S = 0.06;    // scheduled this far ahead of now
const MAX_AHEAD_S = 0.4;  // beyond this the schedule is reset, so sound never lags the picture

export function audioSupport() {
  if (typeof AudioDecoder === 'undefined') {
    return {ok: false, reason: window.isSecureContext
      ? 'this browser has no WebCodecs AudioDecoder: no sound'
      : 'no sound: WebCodecs needs a secure page (https, or http://localhost or 127.0.0.1)'};
  }
  return {ok: true, reason: ''};
}

export class ProbeAudio {
  constructor() {
    this.context = null;
    this.decoder = null;
    this.muted = true;
    this.base = null;          // context time of stream sample 0
    this.timeline = [];        // [{at, sceneTime}] of scheduled chunks, for the A/V offset
    this.sceneTimes = new Map();  // first sample of a packet in the decoder -> its scene time
    this.preSkipLeft = 0;
    this.probe = '';
    this.packets = 0;
  }

  async unmute() {
    if (!audioSupport().ok) return false;
    if (!this.context) this.context = new AudioContext({sampleRate: RATE, latencyHint: 'interactive'});
    await this.context.resume();
    this.muted = false;
    return true;
  }

  mute() {
    this.muted = true;
    this.reset();
  }

  reset() {
    if (this.decoder && this.decoder.state !== 'closed') this.decoder.close();
    this.decoder = null;
    this.base = null;
    this.timeline = [];
    this.sceneTimes.clear();
  }

  ensureDecoder(header) {
    if (this.decoder && this.probe === header.probe) return;
    this.reset();
    this.probe = header.probe;
    this.preSkipLeft = header.pre_skip ?? 0;
    this.decoder = new AudioDecoder({
      output: (data) => this.play(data),
      error: (e) => console.warn('audio decoder:', e.message),
    });
    this.decoder.configure({codec: 'opus', sampleRate: RATE, numberOfChannels: 1});
  }

  push(header, payload) {
    ++this.packets;
    if (this.muted || !this.context) return;
    this.ensureDecoder(header);
    const first = Number(header.first_sample ?? 0);
    this.sceneTimes.set(first, header.scene_time ?? 0);
    this.decoder.decode(new EncodedAudioChunk({
      type: 'key', timestamp: Math.round((first * 1e6) / RATE),
      duration: Math.round(((header.samples ?? 960) * 1e6) / RATE), data: payload}));
  }

  play(data) {
    const frames = data.numberOfFrames;
    const samples = new Float32Array(frames);
    data.copyTo(samples, {planeIndex: 0, format: 'f32-planar'});
    const first = Math.round((data.timestamp * RATE) / 1e6);
    data.close();
    const sceneTime = this.sceneTimes.get(first) ?? null;
    this.sceneTimes.delete(first);
    if (this.muted || !this.context) return;
    let skip = Math.min(this.preSkipLeft, frames);  // the encoder's lookahead
    this.preSkipLeft -= skip;
    if (skip >= frames) return;
    const now = this.context.currentTime;
    const startSample = first + skip;
    let at = this.base === null ? -1 : this.base + startSample / RATE;
    if (at < now || at > now + MAX_AHEAD_S) {
      this.base = now + JITTER_S - startSample / RATE;
      at = now + JITTER_S;
    }
    const buffer = this.context.createBuffer(1, frames - skip, RATE);
    buffer.copyToChannel(skip ? samples.subarray(skip) : samples, 0);
    const source = this.context.createBufferSource();
    source.buffer = buffer;
    source.connect(this.context.destination);
    source.start(at);
    if (sceneTime !== null) this.timeline.push({at, sceneTime});
    if (this.timeline.length > 100) this.timeline.shift();
  }

  // How far the sound heard now is ahead of `sceneTime` (the frame shown), in seconds of scene
  // time; null when nothing plays.
  sceneTimeHeard() {
    if (!this.context || this.muted) return null;
    const now = this.context.currentTime + (this.context.outputLatency ?? 0);
    let heard = null;
    for (const c of this.timeline) if (c.at <= now) heard = c.sceneTime;
    return heard;
  }
}
