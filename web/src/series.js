// The time series of every metric the frames carry (SI units), kept for the plots and the CSV
// export. Halves its resolution when it grows past a bound so long sessions stay light.
const MAX_SAMPLES = 100000;

export class Series {
  constructor() { this.reset([]); }

  reset(names) {
    this.names = names.slice();
    this.t = [];
    this.values = names.map(() => []);
  }

  get length() { return this.t.length; }

  // A sample at sim time t (s); a time before the last one means the session was reset.
  push(t, metrics) {
    if (this.t.length && t < this.t[this.t.length - 1]) this.reset(this.names);
    if (this.t.length && t === this.t[this.t.length - 1]) return false;
    this.t.push(t);
    for (let i = 0; i < this.values.length; i++) this.values[i].push(metrics && i < metrics.length ? metrics[i] : NaN);
    if (this.t.length > MAX_SAMPLES) {
      const keep = (a) => a.filter((_, i) => i % 2 === 0);
      this.t = keep(this.t);
      this.values = this.values.map(keep);
    }
    return true;
  }

  column(i, scale = 1) { return this.values[i].map((v) => (Number.isFinite(v) ? v * scale : null)); }

  csv() {
    const rows = [['time_s', ...this.names].join(',')];
    for (let k = 0; k < this.t.length; k++) {
      rows.push([this.t[k], ...this.values.map((v) => (Number.isFinite(v[k]) ? v[k] : ''))].join(','));
    }
    return rows.join('\n') + '\n';
  }
}
