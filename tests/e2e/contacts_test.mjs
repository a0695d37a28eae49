#!/usr/bin/env node
// Contact highlights in headless Chromium against a real partusd: a ball resting on a floor gets
// markers at the floor under it whose forces add up to its weight; a sphere resting on soft
// tissue (assets/scenarios/tissue-demo.json) gets the tissue's contact, carrying its weight,
// and none while it still falls; the markers change the picture and the "contacts" toggle
// hides them.
import { mkdtempSync, writeFileSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Daemon, ROOT, launch, openViewer, screenshot, runCases, check } from './harness.mjs';

const G = 9.81;
let browser;

const read = () => (window.partus ? { ...window.partus.status, contacts: window.partus.contacts } : null);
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

const req = (page, op, args) => page.evaluate(([o, a]) => window.partus.request(o, a), [op, args || {}]);

// The state after `steps` steps from the start, once the page has drawn it.
async function stepTo(page, steps) {
  await req(page, 'pause').catch(() => {});
  await req(page, 'reset');
  const t = (await req(page, 'step', { n: steps })).time_s;
  await waitFor(page, (s) => Math.abs(s.simTime - t) < 1e-9, `no frame at t = ${t} s`);
  await page.evaluate(() => window.partus.pixelStats()); // draws the newest frame
  return page.evaluate(read);
}

async function withPage(daemon, fn) {
  await daemon.start();
  try {
    const page = await openViewer(browser, daemon, 'instructor');
    await fn(page);
    await page.close();
  } finally {
    await daemon.stop();
  }
}

async function ball_on_the_floor_shows_its_contacts() {
  const dir = mkdtempSync(join(tmpdir(), 'partus-e2e-scenes-'));
  const mass = 1.3;
  writeFileSync(join(dir, 'ball.json'), JSON.stringify({
    name: 'ball', time_step_s: 0.001, gravity: true,
    bodies: [{ name: 'floor', mass_kg: 1, fixed: true, inertia_kg_m2: [1, 1, 1] },
             { name: 'head', mass_kg: mass, linear_damping_ns_per_m: 20, position_m: [0.01, 0.042, 0],
               shape: { type: 'sphere', size_m: [0.04, 0, 0] } }],
    contact: { meshes: [{ body: 'floor', grid: { size_m: [0.4, 0, 0.4], cells: [8, 0, 8] } }] },
  }));
  await withPage(new Daemon('ball.json', dir), async (page) => {
    const s = await stepTo(page, 1500);
    const c = s.contacts;
    check(c.count > 0 && c.drawn === c.count && c.tissue === 0, `contacts ${JSON.stringify(c)}`);
    check(Math.abs(c.totalForce - mass * G) < 0.01 * mass * G, `contact forces ${c.totalForce} N for a ${mass * G} N ball`);
    check(c.points.every((p) => Math.abs(p[1]) < 2e-3 && Math.hypot(p[0] - 0.01, p[2]) < 5e-3), `points ${JSON.stringify(c.points)}`);
    await screenshot(page, 'contacts-ball');
  });
}

async function tissue_contact_is_drawn_and_toggles() {
  const spec = JSON.parse(readFileSync(join(ROOT, 'assets', 'scenarios', 'tissue-demo.json'), 'utf8'));
  const weight = spec.bodies[0].mass_kg * G;
  await withPage(new Daemon('tissue-demo.json'), async (page) => {
    const falling = await stepTo(page, 1); // 5 mm above the tissue
    check(falling.contacts.count === 0 && falling.contacts.drawn === 0, `contacts while falling ${JSON.stringify(falling.contacts)}`);
    const resting = await stepTo(page, 2500);
    const c = resting.contacts;
    check(c.count === 1 && c.tissue === 1 && c.drawn === 1, `contacts at rest ${JSON.stringify(c)}`);
    check(Math.abs(c.maxForce - weight) < 0.03 * weight, `the tissue carries ${c.maxForce} N of a ${weight} N sphere`);
    const on = await page.evaluate(() => window.partus.pixelStats());
    await screenshot(page, 'contacts-tissue');
    await page.locator('[data-show="contacts"]').uncheck();
    const hidden = await waitFor(page, (s) => !s.contacts.shown && s.contacts.drawn === 0, 'the toggle did not hide the contacts');
    check(hidden.contacts.count === 1, 'hiding dropped the contact itself');
    const off = await page.evaluate(() => window.partus.pixelStats());
    check(off.checksum !== on.checksum, 'the contact markers did not change the picture');
    await page.locator('[data-show="contacts"]').check();
    await waitFor(page, (s) => s.contacts.shown && s.contacts.drawn === 1, 'the toggle did not show the contacts again');
    const again = await page.evaluate(() => window.partus.pixelStats());
    check(again.checksum === on.checksum, 'showing the contacts again did not restore the picture');
  });
}

browser = await launch();
const failures = await runCases('contacts', [ball_on_the_floor_shows_its_contacts, tissue_contact_is_drawn_and_toggles]);
await browser.close();
process.exit(failures ? 1 : 0);
