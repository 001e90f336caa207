// The colour legend of the transfer function (SceneDescription.legend): the renderer's own
// colours at evenly spaced values, the quantity and its unit.
const NAMES = {esp: 'electrostatic potential', density: 'electron density'};

export function drawLegend(figure, legend) {
  if (!legend || !legend.stops || legend.stops.length < 2) return;
  const bar = figure.querySelector('#legend-bar');
  const g = bar.getContext('2d');
  const gradient = g.createLinearGradient(0, bar.height, 0, 0);  // min at the bottom
  const n = legend.stops.length;
  legend.stops.forEach((s, i) => {
    // The renderer writes these values to its 8-bit pixels as they are (no transfer curve).
    const rgb = [s.red ?? 0, s.green ?? 0, s.blue ?? 0].map((c) => Math.round(255 * c));
    gradient.addColorStop(i / (n - 1), `rgb(${rgb.join(',')})`);
  });
  g.fillStyle = gradient;
  g.fillRect(0, 0, bar.width, bar.height);
  const unit = legend.unit ?? '';
  figure.querySelector('#legend-title').textContent =
    `${NAMES[legend.quantity] ?? legend.quantity ?? ''} (${unit})`;
  const min = legend.min ?? 0, max = legend.max ?? 0;
  const labels = figure.querySelector('#legend-labels');
  labels.replaceChildren(...[max, (min + max) / 2, min].map((v) => {
    const d = document.createElement('div');
    d.textContent = `${v >= 0 ? '+' : ''}${v.toFixed(3)}`;
    return d;
  }));
  figure.hidden = false;
}
