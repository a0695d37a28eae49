#!/usr/bin/env node
// The browser viewer's draw time per frame, the default labour scene (assets/scenarios/labour-lot.json,
// coarse pelvic floor) beside the same scene at the thesis's full tissue resolution, each against
// a real partusd with the session running, in headless Debian Chromium:
//   viewer.draw_ms.coarse, .full       the viewer's own measure (quality.js): milliseconds spent
//                                      applying the newest frame and drawing it, per drawn frame,
//                                      over VIEWER_BENCH_SECONDS of live frames
//   viewer.draw_ms_ratio.full_over_coarse
//   viewer.fps.coarse, .full           frames the page drew per second over the same window
//   viewer.frame_hz.coarse, .full      frames partusd delivered per second (the page draws only
//                                      when something changed, so fps is at most this)
//   viewer.triangles.coarse, .full     triangles of the tissue surfaces drawn
//   viewer.pixel_ratio.*, viewer.surface_only.*  the quality the page drew at by the window's end
//                                      (quality.js lowers it when drawing is over its budget)
// Headless Chromium draws WebGL with SwiftShader on the CPU, so the times are an upper bound on a
// laptop GPU's; the ratio of the two scenes is what transfers. The draw time is what the page's
// script spends (vertex updates, normals, issuing the draw); the rasterising runs after it in
// Chromium's GPU process and shows in fps falling below frame_hz. partusd shares the machine, and
// at full resolution it can deliver frames slower than the page would draw them (frame_hz).
import { mkdtempSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Daemon, ROOT, launch, openViewer } from '../e2e/harness.mjs';

const SECONDS = Number(process.env.VIEWER_BENCH_SECONDS || 10);
const SETTLE_S = 4; // past the first meshes' shader compiles (quality.js SETTLE_MS)
process.env.PARTUS_DATA_DIR ||= join(ROOT, 'assets', 'data'); // a scenario outside assets/scenarios

const read = () => ({ ...window.partus.status, tissues: window.partus.tissues });
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function waitFor(page, pred, what, timeoutMs) {
  const t0 = Date.now();
  while (Date.now() - t0 < timeoutMs) {
    const s = await page.evaluate(read);
    if (pred(s)) return s;
    await sleep(250);
  }
  throw new Error(what);
}

// The page's per-second measures (each a new {fps, drawMs} pair in its status) over SECONDS.
async function measure(browser, daemon) {
  const page = await openViewer(browser, daemon, 'instructor');
  await waitFor(page, (s) => s.tissues.list.length > 0 && s.tissues.list.every((t) => t.loaded), 'tissue meshes never loaded', 60000);
  await page.evaluate(() => window.partus.request('start').catch(() => {})); // partusd may have started it
  await waitFor(page, (s) => s.running, 'the session never ran', 10000);
  await sleep(SETTLE_S * 1000);
  const seconds = [];
  let last = await page.evaluate(read);
  while (seconds.length < SECONDS) {
    await sleep(200);
    const s = await page.evaluate(read);
    if (s.fps !== last.fps || s.drawMs !== last.drawMs) seconds.push(s);
    last = s;
  }
  await page.close();
  const frames = seconds.reduce((n, s) => n + s.fps, 0);
  return {
    drawMs: seconds.reduce((n, s) => n + s.fps * s.drawMs, 0) / frames, // per drawn frame, not per second
    fps: frames / seconds.length,
    frameHz: seconds.reduce((n, s) => n + s.frameHz, 0) / seconds.length,
    triangles: last.tissues.list.reduce((n, t) => n + t.triangles, 0),
    pixelRatio: last.pixelRatio,
    surfaceOnly: last.surfaceOnly ? 1 : 0,
  };
}

async function scene(browser, name, scenario, dir) {
  const daemon = new Daemon(scenario, dir);
  await daemon.start();
  try {
    return await measure(browser, daemon);
  } catch (e) {
    throw new Error(`${name}: ${e.message}; partusd: ${daemon.log()}`);
  } finally {
    await daemon.stop();
  }
}

const dir = mkdtempSync(join(tmpdir(), 'partus-viewer-bench-'));
const lot = readFileSync(join(ROOT, 'assets', 'scenarios', 'labour-lot.json'), 'utf8');
const full = lot.replace('"resolution": "coarse"', '"resolution": "full"');
if (full === lot) throw new Error('labour-lot.json has no coarse tissue resolution to raise');
writeFileSync(join(dir, 'labour-lot-full.json'), full);
const browser = await launch();
try {
  const r = {
    coarse: await scene(browser, 'coarse', 'labour-lot.json'),
    full: await scene(browser, 'full', 'labour-lot-full.json', dir),
  };
  for (const [k, m] of Object.entries(r)) {
    console.log(`viewer.draw_ms.${k} ${m.drawMs.toFixed(3)}`);
    console.log(`viewer.fps.${k} ${m.fps.toFixed(2)}`);
    console.log(`viewer.frame_hz.${k} ${m.frameHz.toFixed(2)}`);
    console.log(`viewer.triangles.${k} ${m.triangles}`);
    console.log(`viewer.pixel_ratio.${k} ${m.pixelRatio}`);
    console.log(`viewer.surface_only.${k} ${m.surfaceOnly}`);
  }
  console.log(`viewer.draw_ms_ratio.full_over_coarse ${(r.full.drawMs / r.coarse.drawMs).toFixed(3)}`);
} finally {
  await browser.close();
  rmSync(dir, { recursive: true, force: true });
}
