#!/usr/bin/env node
// Soft tissue in the viewer, in headless Chromium against a real partusd running
// assets/scenarios/tissue-demo.json (a sphere on a block of soft tissue): the tissue mesh from
// the scene's mesh_url is drawn, blue at rest; as the sphere presses in (its weight, then the
// scenario's 15 N load) its vertices move down and its colours run towards red with the legend's
// scale in mm, and the picture changes; the tissues toggle hides it and its legend; a page that
// joins later draws the same tissue state.
import { Daemon, launch, openViewer, screenshot, runCases, check } from './harness.mjs';
import { colourAt } from '../../web/src/colormap.js';

const daemon = new Daemon('tissue-demo.json');
let browser;

// The page's status with its tissues as drawn (window.partus.tissues), and polling it as the
// harness's waitFor does.
const read = () => (window.partus ? { ...window.partus.status, tissues: window.partus.tissues } : null);
async function status(page) { return page.evaluate(read); }
async function waitFor(page, pred, what, timeoutMs = 30000) {
  const t0 = Date.now();
  let s = null;
  while (Date.now() - t0 < timeoutMs) {
    s = await page.evaluate(read);
    if (s && pred(s)) return s;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`${what}; last status ${JSON.stringify(s)}`);
}

const tissue = (s) => s.tissues.list[0];
// The red of the reddest vertex: that of the largest displacement on the legend's scale.
const reddest = (s) => colourAt(tissue(s).maxDispMm / s.tissues.legendMaxMm, [0, 0, 0])[0];

async function stepTo(page, steps) {
  const req = (op, args) => page.evaluate(([o, a]) => window.partus.request(o, a), [op, args || {}]);
  await req('reset');
  await req('step', { n: steps });
  const t = (await req('get_state')).time_s;
  // the state the page has drawn, not only received
  return waitFor(page, (s) => Math.abs(s.tissues.simTime - t) < 1e-9, `no tissue drawn at t = ${t} s`);
}

async function tissue_is_drawn_and_follows_the_sphere() {
  const page = await openViewer(browser, daemon, 'instructor');
  const loaded = await waitFor(page, (s) => s.tissues.list.length === 1 && tissue(s).loaded, 'the tissue mesh never loaded');
  check(tissue(loaded).name === 'block' && tissue(loaded).nnode > 0, `tissue ${JSON.stringify(tissue(loaded))}`);
  check(loaded.tissues.legendShown, 'no colour legend beside a scene with tissue');
  await page.evaluate(() => window.partus.request('pause'));

  const rest = await stepTo(page, 1);
  const r = tissue(rest);
  check(r.maxDispMm < 0.02 && r.maxRed < 0.05, `at t = 0 the tissue is not at rest and blue: ${JSON.stringify(r)}`);
  const a = await page.evaluate(() => window.partus.pixelStats());
  check(a.lit > 0.01, 'nothing drawn');
  await screenshot(page, 'tissue-t0');

  const weight = await stepTo(page, 2500); // the sphere rests on the tissue under its weight
  const w = tissue(weight);
  check(w.maxDispMm > 1 && w.maxDispMm < 3, `under the sphere's weight the tissue moved ${w.maxDispMm} mm`);
  check(w.positionSum < r.positionSum, 'the vertices did not move down');
  check(Math.abs(w.maxRed - reddest(weight)) < 1e-3 && w.meanColour[2] < r.meanColour[2],
        `colours do not follow the displacement: ${JSON.stringify([r, w, weight.tissues.legendMaxMm])}`);
  // the legend's top only grows, in whole millimetres, and covers what is drawn
  check(weight.tissues.legendMaxMm >= w.maxDispMm && Number.isInteger(Math.round(weight.tissues.legendMaxMm * 1e6) / 1e6),
        `legend up to ${weight.tissues.legendMaxMm} mm for ${w.maxDispMm} mm`);
  const b = await page.evaluate(() => window.partus.pixelStats());
  check(b.checksum !== a.checksum, 'the picture did not change as the sphere pressed in');
  await screenshot(page, 'tissue-t2.5');

  const pressed = await stepTo(page, 5000); // 2 s into the 15 N load
  const p = tissue(pressed);
  check(p.maxDispMm > w.maxDispMm * 1.5, `the load pressed the tissue ${p.maxDispMm} mm, its weight alone ${w.maxDispMm} mm`);
  check(p.positionSum < w.positionSum, 'the vertices did not move further down under the load');
  check(pressed.tissues.legendMaxMm >= p.maxDispMm, 'the legend did not grow with the displacement');
  check(Math.abs(p.maxRed - reddest(pressed)) < 1e-3 && p.meanColour[2] < w.meanColour[2],
        `colours do not follow the displacement: ${JSON.stringify([w, p, pressed.tissues.legendMaxMm])}`);
  const c = await page.evaluate(() => window.partus.pixelStats());
  check(c.checksum !== b.checksum, 'the picture did not change under the load');
  await screenshot(page, 'tissue-t5-pressed');
  // from above with the sphere hidden: the colour map of the indentation
  await page.locator('[data-preset="top"]').click();
  await page.locator('[data-show="fetus"]').uncheck();
  await screenshot(page, 'tissue-t5-pressed-top');
  await page.locator('[data-show="fetus"]').check();
  await page.locator('[data-preset="front"]').click();

  // the toggle hides the tissue and its legend, and shows them again as they are now
  await page.locator('[data-show="tissues"]').uncheck();
  const hidden = await status(page);
  check(!tissue(hidden).visible && !hidden.tissues.legendShown, 'the tissue is still shown');
  const h = await page.evaluate(() => window.partus.pixelStats());
  check(h.lit < c.lit, `hiding the tissue left ${(100 * h.lit).toFixed(1)} % of the canvas lit (${(100 * c.lit).toFixed(1)} % with it)`);
  await screenshot(page, 'tissue-hidden');
  await page.locator('[data-show="tissues"]').check();
  const shown = await status(page);
  check(tissue(shown).visible && Math.abs(tissue(shown).positionSum - p.positionSum) < 1e-6, 'the tissue came back in another state');

  // a page that joins now (paused, the latest frame a delta or a keyframe) draws the same state
  const late = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await late.goto(daemon.url('viewer'), { waitUntil: 'domcontentloaded', timeout: 60000 });
  const l = tissue(await waitFor(late, (s) => s.tissues.list.length && tissue(s).loaded && s.tissues.simTime === pressed.tissues.simTime,
                                 `the late page never drew the state at t = ${pressed.tissues.simTime} s`, 45000));
  check(Math.abs(l.positionSum - p.positionSum) < 1e-6 && Math.abs(l.maxDispMm - p.maxDispMm) < 1e-6,
        `the late page draws ${JSON.stringify(l)}, the first ${JSON.stringify(p)}`);
  await screenshot(late, 'tissue-late-joiner');
  await late.close();
  await page.evaluate(() => window.partus.request('resume'));
  await page.close();
}

// The rendering keeps up with a running scene: the tissue is redrawn as frames arrive.
async function running_scene_redraws_the_tissue() {
  const page = await openViewer(browser, daemon, 'instructor');
  if (!(await status(page)).running) await page.evaluate(() => window.partus.request('resume'));
  const first = await waitFor(page, (s) => s.running && tissue(s)?.updates > 0, 'no tissue drawn while running');
  const later = await waitFor(page, (s) => tissue(s).updates > tissue(first).updates + 20, 'the tissue is not redrawn while running');
  console.log(`# ${tissue(later).updates - tissue(first).updates} tissue redraws; ${later.fps.toFixed(1)} fps drawn, ` +
              `${later.frameHz.toFixed(1)} frames/s received, ${later.frameBytes} bytes/frame`);
  const errors = (await status(page)).errors;
  check(errors.length === 0, `errors shown: ${errors.join('; ')}`);
  await page.close();
}

let failed = 1;
try {
  await daemon.start();
  browser = await launch();
  failed = await runCases('e2e_tissue', [tissue_is_drawn_and_follows_the_sphere, running_scene_redraws_the_tissue]);
} catch (e) {
  console.log(`FAIL e2e_tissue/setup: ${e.message}`);
} finally {
  if (browser) await browser.close();
  await daemon.stop();
}
process.exit(failed ? 1 : 0);
