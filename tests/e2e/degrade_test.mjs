#!/usr/bin/env node
// partus-test: alone (a page at ease must keep full quality)
// Graceful degradation in headless Chromium against a real partusd running
// assets/scenarios/tissue-demo.json: a page whose CPU is slowed (CDP CPU throttling) lowers its
// resolution, then draws the tissues as plain surfaces (no displacement colours or legend), and
// asks the server for fewer frames, which the server confirms; a page whose frames arrive slowly
// (a low-rate subscription standing in for a slow link) says so and limits the rate to what
// arrives. A page at ease keeps full quality.
import { Daemon, launch, openViewer, screenshot, runCases, check, status } from './harness.mjs';

const daemon = new Daemon('tissue-demo.json');
let browser;
const read = () => ({ ...window.partus.status, tissues: window.partus.tissues, quality: document.getElementById('quality').textContent });
async function waitFor(page, pred, what, timeoutMs) {
  const t0 = Date.now();
  let s = null;
  while (Date.now() - t0 < timeoutMs) {
    s = await page.evaluate(read);
    if (pred(s)) return s;
    await new Promise((r) => setTimeout(r, 250));
  }
  throw new Error(`${what}; last status ${JSON.stringify({ ...s, tissues: undefined })}`);
}

async function slow_cpu_degrades_step_by_step() {
  const page = await openViewer(browser, daemon, 'viewer', { width: 640, height: 480 });
  await new Promise((r) => setTimeout(r, 6000)); // past the settling of the first meshes
  const easy = await page.evaluate(read);
  check(!easy.surfaceOnly && easy.rateHz === 0 && easy.pixelRatio === 1 && easy.tissues.legendShown,
        `degraded without load: ${JSON.stringify({ ...easy, tissues: undefined })}`);
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setCPUThrottlingRate', { rate: 15 });
  try {
    const t0 = Date.now();
    const rung = (what, s) => console.log(`# ${what} after ${((Date.now() - t0) / 1000).toFixed(1)} s: timers ${s.lagMs.toFixed(0)} ms late, drawing ${s.drawMs.toFixed(1)} ms, ${s.frameHz.toFixed(1)} frames/s`);
    const plain = await waitFor(page, (s) => s.surfaceOnly, 'the throttled page never drew plain surfaces', 120000);
    rung('plain surfaces', plain);
    check(plain.pixelRatio === 0.5, `plain surfaces before the resolution was lowered (pixel ratio ${plain.pixelRatio})`);
    const t = await page.evaluate(read);
    check(t.tissues.surfaceOnly && !t.tissues.legendShown && t.tissues.list.every((x) => x.plain), `tissues ${JSON.stringify(t.tissues)}`);
    check(t.quality.includes('tissues as plain surfaces') && t.quality.includes('reduced resolution'), `notice "${t.quality}"`);
    const limited = await waitFor(page, (s) => s.rateHz > 0, 'the throttled page never limited its frames', 120000);
    rung('frames limited', limited);
    check(limited.rateHz >= 2 && limited.rateHz < 30, `rate ${limited.rateHz}`);
  } finally {
    await cdp.send('Emulation.setCPUThrottlingRate', { rate: 1 });
  }
  // the server holds the page to the rate it asked for: its subscription answers with it
  const s = await status(page);
  const r = await page.evaluate((hz) => window.partus.request('subscribe', { session: 1, rate_hz: hz }), s.rateHz);
  check(r.rate_hz === s.rateHz, `subscription at ${r.rate_hz} Hz`);
  await screenshot(page, 'degraded-plain-surfaces');
  await page.close();
}

async function slow_frames_limit_the_rate() {
  const page = await openViewer(browser, daemon, 'viewer', { width: 640, height: 480 });
  await page.evaluate(() => window.partus.request('start').catch(() => {})); // running (viewers may not start it)
  await page.evaluate(() => window.partus.request('subscribe', { session: 1, rate_hz: 4 }));
  const slow = await waitFor(page, (s) => s.rateHz > 0 && s.quality.includes('slow link'), 'slow frames were not noticed',
                             60000);
  // The arrival rate is measured on a shared machine, where frames can bunch: the viewer must ask
  // for far less than the server's 30 Hz (below the 10 Hz slow-link threshold), not exactly 4.
  check(slow.rateHz > 0 && slow.rateHz < 10 && !slow.surfaceOnly, `rate ${slow.rateHz}, plain ${slow.surfaceOnly}`);
  await page.close();
}

await daemon.start();
browser = await launch();
const failures = await runCases('degrade', [slow_frames_limit_the_rate, slow_cpu_degrades_step_by_step]);
await browser.close();
await daemon.stop();
process.exit(failures ? 1 : 0);
