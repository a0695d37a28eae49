// The displacement colour scale (blue, cyan, green, yellow, red, as in the thesis's contour
// figures) and its legend.
const STOPS = [
  [0.0, [0.0, 0.0, 1.0]],
  [0.25, [0.0, 1.0, 1.0]],
  [0.5, [0.0, 1.0, 0.0]],
  [0.75, [1.0, 1.0, 0.0]],
  [1.0, [1.0, 0.0, 0.0]],
];

// t in [0, 1] (clamped) to [r, g, b] in [0, 1], written into out at offset.
export function colourAt(t, out, offset = 0) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0));
  let i = 1;
  while (i < STOPS.length - 1 && x > STOPS[i][0]) i++;
  const [t0, c0] = STOPS[i - 1];
  const [t1, c1] = STOPS[i];
  const f = (x - t0) / (t1 - t0);
  for (let k = 0; k < 3; k++) out[offset + k] = c0[k] + f * (c1[k] - c0[k]);
  return out;
}

// Draws the legend: a vertical gradient with the range in mm.
export function drawLegend(canvas, maxMm) {
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height, bar = 16, top = 18, bottom = h - 10;
  ctx.clearRect(0, 0, w, h);
  const c = [0, 0, 0];
  for (let y = top; y <= bottom; y++) {
    colourAt(1 - (y - top) / (bottom - top), c);
    ctx.fillStyle = `rgb(${c.map((v) => Math.round(255 * v)).join(',')})`;
    ctx.fillRect(4, y, bar, 1);
  }
  ctx.fillStyle = '#ddd';
  ctx.font = '11px sans-serif';
  ctx.fillText('|u| (mm)', 2, 11);
  for (let k = 0; k <= 4; k++) {
    const y = top + (k / 4) * (bottom - top);
    ctx.fillText((maxMm * (1 - k / 4)).toFixed(maxMm < 10 ? 1 : 0), bar + 8, y + 4);
  }
}
