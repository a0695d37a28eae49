// Live plots in the layout of the thesis's figures: descent, rotation, flexion/extension and
// lateral bending over time, the expulsion force beneath, beside it the soft tissues' force on the
// fetus, the pelvic floor's largest stretch and the bones' force on the fetus. A quantity the
// scenario does not provide shows as an empty plot saying so.
import uPlot from 'uplot';
import { PLOT_KEYS } from './quantities.js';

const COLOURS = { descent: '#4fc3f7', rotation: '#ffb74d', flexion: '#81c784', lateral: '#e57373', force: '#ba68c8',
                  tissueForce: '#f06292', stretch: '#4db6ac', boneForce: '#fff176' };

export class Plots {
  constructor(container) {
    this.container = container;
    this.plots = new Map();
    this.quantities = null;
    new ResizeObserver(() => this.resize()).observe(container);
  }

  setQuantities(quantities) {
    this.quantities = quantities;
    for (const p of this.plots.values()) p.plot.destroy();
    this.plots.clear();
    this.container.replaceChildren();
    for (const key of PLOT_KEYS) {
      const q = quantities[key];
      const cell = document.createElement('div');
      cell.className = `plot plot-${key}`;
      cell.dataset.key = key;
      this.container.append(cell);
      const label = q.index >= 0 ? `${q.title} (${q.unit})` : `${q.title}: not in this scenario`;
      const opts = {
        title: label, width: 300, height: 150,
        legend: { show: false },
        cursor: { drag: { x: true, y: false } },
        scales: { x: { time: false } },
        axes: [{ stroke: '#aab', grid: { stroke: '#333a48' }, label: 'time (s)', labelSize: 18, size: 34 },
               { stroke: '#aab', grid: { stroke: '#333a48' }, size: 50 }],
        series: [{}, { label: q.title, stroke: COLOURS[key], width: 1.5, spanGaps: true }],
      };
      const plot = new uPlot(opts, [[], []], cell);
      this.plots.set(key, { plot, cell, q });
    }
    this.resize();
  }

  resize() {
    for (const { plot, cell } of this.plots.values()) {
      const w = Math.max(150, cell.clientWidth), h = Math.max(110, cell.clientHeight - 30);
      plot.setSize({ width: w, height: h });
    }
  }

  // Redraws from the series (called at most a few times per second).
  update(series) {
    for (const { plot, q } of this.plots.values()) {
      const y = q.index >= 0 ? series.column(q.index, q.scale) : [];
      plot.setData([q.index >= 0 ? series.t.slice() : [], y]);
    }
  }

  points(key) {
    const p = this.plots.get(key);
    return p ? p.plot.data[0].length : 0;
  }

  // The newest value plotted (in the plot's unit), or null.
  last(key) {
    const p = this.plots.get(key);
    const y = p ? p.plot.data[1] : [];
    return y.length ? y[y.length - 1] : null;
  }
}
