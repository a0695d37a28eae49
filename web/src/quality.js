// The viewer's response to a slow machine or link, measured once a second: the time this page
// spends applying a frame and drawing it (its mean over HOLD_MS against DRAW_BUDGET_MS), how late
// a timer of this page fires (its mean over HOLD_MS against LAG_BUDGET_MS: a main thread kept busy
// by anything, decoding and plots included), and the rate frames arrive at (below SLOW_FRAMES_HZ
// for HOLD_MS). Each rung is taken in this order, at most one per HOLD_MS, and kept:
//   drawing over budget or a late timer: half the pixel ratio (down to MIN_PIXEL_RATIO), then
//   tissues as plain surfaces (no displacement colours, no per-frame normals), then frames
//   limited to the rate this page draws;
//   frames arriving below SLOW_FRAMES_HZ from a server that offers more, to a page whose timer
//   is on time (within LINK_LAG_MS): frames limited to the rate that arrives, so the server
//   paces them instead of replacing them in its queue. A page too busy to read its socket sees
//   slow frames too, with its timer late though drawing may be within budget; that is its
//   machine, not its link, and takes the first rungs.
export const DRAW_BUDGET_MS = 20;
export const LAG_BUDGET_MS = 100;
export const LINK_LAG_MS = 25;
export const SLOW_FRAMES_HZ = 10;
export const HOLD_MS = 2000;
export const SETTLE_MS = 3000;     // drawing is not judged this long after the scene changed
export const MIN_PIXEL_RATIO = 0.5;
export const MIN_RATE_HZ = 2;

export class QualityPolicy {
  // actions: {setPixelRatio(r), setSurfaceOnly(), limitRate(hz)}
  constructor(actions) {
    this.a = actions;
    this.draws = [];     // drawMs of the last seconds
    this.lags = [];      // lagMs of the last seconds
    this.lagMs = 0;      // their mean
    this.cause = '';     // why frames arrive slowly: 'page', 'link' or '' (they do not)
    this.slowSince = 0;
    this.surfaceOnly = false;
    this.rateHz = 0;
  }

  // m: {now, drawMs (mean per drawn frame over the last second, null while the scene settles:
  // new meshes and materials compile their shaders on first draw), lagMs (mean lateness of the
  // page's timer over the last second), fps, frameHz, offeredHz, running, pixelRatio}.
  update(m) {
    // drawing is judged on its mean over the hold time: single slow seconds (a mesh arriving, a
    // collection of garbage) take no rung
    if (m.drawMs === null) this.draws = [];
    else this.draws.push(m.drawMs);
    if (this.draws.length > HOLD_MS / 1000) this.draws.shift();
    this.lags.push(m.lagMs || 0);
    if (this.lags.length > HOLD_MS / 1000) this.lags.shift();
    const mean = (xs) => xs.reduce((s, x) => s + x, 0) / xs.length;
    this.lagMs = mean(this.lags);
    const late = this.lagMs > LAG_BUDGET_MS;
    const slowFrames = m.running && m.frameHz > 0 && m.frameHz < SLOW_FRAMES_HZ && m.offeredHz > SLOW_FRAMES_HZ;
    this.cause = !slowFrames ? '' : this.lagMs > LINK_LAG_MS ? 'page' : 'link';
    const held = this.draws.length >= HOLD_MS / 1000;
    const busy = held && (mean(this.draws) > DRAW_BUDGET_MS || late || this.cause === 'page');
    const slow = this.cause === 'link';
    this.slowSince = slow ? this.slowSince || m.now : 0;
    if (busy) {
      this.draws = [];
      this.lags = [];
      if (m.pixelRatio > MIN_PIXEL_RATIO) this.a.setPixelRatio(Math.max(MIN_PIXEL_RATIO, m.pixelRatio / 2));
      else if (!this.surfaceOnly) { this.surfaceOnly = true; this.a.setSurfaceOnly(); }
      else this.limit(m.fps);
    }
    if (this.slowSince && m.now - this.slowSince >= HOLD_MS) {
      this.slowSince = m.now;
      this.limit(m.frameHz);
    }
  }

  limit(hz) {
    const rate = Math.max(MIN_RATE_HZ, Math.floor(hz));
    if (this.rateHz && rate >= this.rateHz) return;
    this.rateHz = rate;
    this.a.limitRate(rate);
  }

  // A new subscription (reconnection, another session) starts at the server's full rate.
  resubscribed() { this.rateHz = 0; this.slowSince = 0; }
}
