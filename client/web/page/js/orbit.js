// The page's own camera: orbit about a target, zoom by distance, pan the target; the server's
// framing camera (SceneDescription.framing) is where it starts. Gives a Camera message.
export class Orbit {
  constructor(framing, azimuthDeg = 20, elevationDeg = 20) {
    const t = framing.target ?? {}, e = framing.eye ?? {};
    this.target = [t.x ?? 0, t.y ?? 0, t.z ?? 0];
    const d = [(e.x ?? 0) - this.target[0], (e.y ?? 0) - this.target[1], (e.z ?? 0) - this.target[2]];
    this.home = {distance: Math.hypot(...d) || 20, target: [...this.target]};
    this.distance = this.home.distance;
    this.fov = framing.fov_deg ?? 35;
    this.azimuth = azimuthDeg;
    this.elevation = elevationDeg;
  }

  rotate(dAzimuthDeg, dElevationDeg) {
    this.azimuth = (this.azimuth + dAzimuthDeg) % 360;
    this.elevation = Math.max(-89, Math.min(89, this.elevation + dElevationDeg));
  }

  zoom(factor) {
    const d = this.distance * factor;
    this.distance = Math.max(0.15 * this.home.distance, Math.min(6 * this.home.distance, d));
  }

  // Moves the target by a fraction of the view's height, right (fx) and up (fy).
  pan(fx, fy) {
    const {right, up} = this.axes();
    const height = 2 * this.distance * Math.tan((this.fov * Math.PI) / 360);
    for (let i = 0; i < 3; ++i) this.target[i] += height * (-fx * right[i] + fy * up[i]);
  }

  eye() {
    const a = (this.azimuth * Math.PI) / 180, e = (this.elevation * Math.PI) / 180;
    const v = [Math.sin(a) * Math.cos(e), Math.sin(e), Math.cos(a) * Math.cos(e)];
    return this.target.map((t, i) => t + this.distance * v[i]);
  }

  axes() {
    const eye = this.eye();
    const f = this.target.map((t, i) => t - eye[i]);
    const n = Math.hypot(...f);
    const fwd = f.map((x) => x / n);
    let right = [-fwd[2], 0, fwd[0]];  // forward x (0, 1, 0)
    const rn = Math.hypot(...right) || 1;
    right = right.map((x) => x / rn);
    const up = [right[1] * fwd[2] - right[2] * fwd[1], right[2] * fwd[0] - right[0] * fwd[2],
                right[0] * fwd[1] - right[1] * fwd[0]];
    return {right, up};
  }

  camera() {
    const [x, y, z] = this.eye();
    const [tx, ty, tz] = this.target;
    return {eye: {x, y, z}, target: {x: tx, y: ty, z: tz}, up: {x: 0, y: 1, z: 0},
            fov_deg: this.fov};
  }
}

// Mouse, pen and touch on the canvas: drag orbits, shift-drag (or two fingers) pans, the wheel
// (or a pinch) zooms. onChange() is called after every change.
export function attachPointerControls(canvas, orbit, onChange) {
  const pointers = new Map();
  let pinch = null;
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, {x: e.clientX, y: e.clientY});
    pinch = null;
  });
  const release = (e) => { pointers.delete(e.pointerId); pinch = null; };
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', release);
  canvas.addEventListener('pointermove', (e) => {
    const last = pointers.get(e.pointerId);
    if (!last) return;
    const dx = e.clientX - last.x, dy = e.clientY - last.y;
    pointers.set(e.pointerId, {x: e.clientX, y: e.clientY});
    const h = canvas.clientHeight || 1;
    if (pointers.size >= 2) {
      const [a, b] = [...pointers.values()];
      const span = Math.hypot(a.x - b.x, a.y - b.y);
      if (pinch !== null && span > 0) orbit.zoom(pinch / span);
      pinch = span;
      orbit.pan(dx / h / 2, dy / h / 2);
    } else if (e.shiftKey) {
      orbit.pan(dx / h, dy / h);
    } else {
      orbit.rotate(-dx * 0.4, dy * 0.4);
    }
    onChange();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    orbit.zoom(Math.exp(e.deltaY * 0.0015));
    onChange();
  }, {passive: false});
}
