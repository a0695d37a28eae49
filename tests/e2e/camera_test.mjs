#!/usr/bin/env node
// Camera framing in headless Chromium against a real partusd running
// assets/scenarios/tissue-demo.json, with the tissue mesh held back until the test lets it
// through: without a user move the view frames itself again when the mesh arrives; an orbit the
// user made before the mesh arrived is kept; a preset button afterwards frames the whole scene.
import { Daemon, launch, status, waitFor, screenshot, runCases, check } from './harness.mjs';

const daemon = new Daemon('tissue-demo.json');
let browser;

const near = (a, b, tol = 1e-9) => a.every((x, i) => Math.abs(x - b[i]) <= tol);
const same = (a, b) => near(a.position_m, b.position_m) && near(a.target_m, b.target_m) && near(a.up, b.up);

// A viewer page whose tissue mesh request waits until release() is called.
async function pageWithHeldMesh() {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('pageerror', (e) => console.log(`# page error: ${e.message}`));
  let release;
  const held = new Promise((r) => { release = r; });
  await page.route('**/tissues/*.json', async (route) => { await held; await route.continue(); });
  await page.goto(daemon.url('viewer'), { waitUntil: 'domcontentloaded', timeout: 60000 });
  const s = await waitFor(page, (x) => x.frames > 2 && x.bodies.length > 0, 'no frames', 45000);
  check(!(await page.evaluate(() => window.partus.tissues.list[0].loaded)), 'the mesh came through the hold');
  return { page, release, framed: s.camera };
}

const meshLoaded = (page) =>
  page.waitForFunction(() => window.partus.tissues.list[0]?.loaded, null, { timeout: 30000 });

// A drag across the canvas, as a user orbits.
async function orbit(page) {
  const box = await page.locator('#view').boundingBox();
  const x = box.x + box.width / 2, y = box.y + box.height / 2;
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) await page.mouse.move(x + 18 * k, y + 6 * k);
  await page.mouse.up();
}

async function mesh_arrival_frames_an_untouched_view() {
  const { page, release, framed } = await pageWithHeldMesh();
  release();
  await meshLoaded(page);
  const after = await waitFor(page, (s) => !same(s.camera, framed), 'the view did not frame the tissue when it arrived');
  // the block is wider than the sphere: the framing moved back, still looking from the front
  const dist = (c) => Math.hypot(...c.position_m.map((v, i) => v - c.target_m[i]));
  check(dist(after.camera) > dist(framed), `camera ${dist(after.camera)} m from its target, ${dist(framed)} m before the mesh`);
  await page.close();
}

async function orbit_before_the_mesh_is_kept() {
  const { page, release, framed } = await pageWithHeldMesh();
  await orbit(page);
  const moved = await waitFor(page, (s) => !same(s.camera, framed), 'the drag did not orbit the camera');
  release();
  await meshLoaded(page);
  const n = (await status(page)).frames;
  const later = await waitFor(page, (s) => s.frames > n + 10, 'no frames after the mesh');
  check(same(later.camera, moved.camera), `the mesh undid the orbit: ${JSON.stringify(moved.camera.position_m)} -> ${JSON.stringify(later.camera.position_m)}`);
  await screenshot(page, 'camera-orbit-kept');
  // a preset is the user's own request for a framing: it takes the mesh into account
  await page.click('[data-preset="front"]');
  const front = await status(page);
  check(!same(front.camera, moved.camera) && Math.abs(front.camera.position_m[1] - front.camera.target_m[1]) < 1e-9,
        `front preset gave ${JSON.stringify(front.camera)}`);
  await page.close();
}

await daemon.start();
browser = await launch();
const failures = await runCases('camera', [mesh_arrival_frames_an_untouched_view, orbit_before_the_mesh_is_kept]);
await browser.close();
await daemon.stop();
process.exit(failures ? 1 : 0);
