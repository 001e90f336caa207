// What the page measures of itself: frames drawn per second, the latency from an update
// leaving the page to the frame that reflects it being drawn into the canvas, and the page's own
// share of it (a frame's message arriving to its pixels in the canvas: decode and draw), and
// how far the sound heard is from each picture as it is drawn.
export function percentile(values, p) {
  if (!values.length) return 0;
  const v = [...values].sort((a, b) => a - b);
  return v[Math.min(v.length - 1, Math.round(p * (v.length - 1)))];
}

export class PagePerf {
  constructor() {
    this.drawTimes = [];   // ms, performance.now(), last 2 s
    this.latencies = [];   // ms, last 500 updates
    this.decodeMs = [];    // ms, createImageBitmap, last 500 frames
    this.avOffsets = [];   // ms of wall clock, sound heard minus picture drawn, last 100 frames
    this.framesDrawn = 0;
    this.recorder = null;  // {latencies, decodeMs, frames} while a benchmark records
  }

  frameDrawn(latencyMs, decodeMs, inPageMs) {
    const now = performance.now();
    ++this.framesDrawn;
    this.drawTimes.push(now);
    while (this.drawTimes.length && this.drawTimes[0] < now - 2000) this.drawTimes.shift();
    this.decodeMs.push(decodeMs);
    if (this.decodeMs.length > 500) this.decodeMs.shift();
    if (latencyMs !== null) {
      this.latencies.push(latencyMs);
      if (this.latencies.length > 500) this.latencies.shift();
    }
    if (this.recorder) {
      ++this.recorder.frames;
      this.recorder.decodeMs.push(decodeMs);
      this.recorder.inPageMs.push(inPageMs);
      if (latencyMs !== null) this.recorder.latencies.push(latencyMs);
    }
  }

  // At the moment a frame is drawn: the scene time heard against the frame's, in wall-clock ms
  // (the difference over the play rate). Measured when the picture changes, not between
  // frames, where a slow frame rate would count as drift.
  soundOffset(ms) {
    this.avOffsets.push(ms);
    if (this.avOffsets.length > 100) this.avOffsets.shift();
  }

  fps() {
    const now = performance.now();
    const recent = this.drawTimes.filter((t) => t >= now - 1000);
    return recent.length;
  }

  summary() {
    return {fps: this.fps(), latency_p50_ms: percentile(this.latencies, 0.5),
            latency_p99_ms: percentile(this.latencies, 0.99),
            decode_p50_ms: percentile(this.decodeMs, 0.5), frames: this.framesDrawn,
            sound_offset_p50_ms: this.avOffsets.length ? percentile(this.avOffsets, 0.5) : null};
  }
}
