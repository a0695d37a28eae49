#!/usr/bin/env node
// The viewer in headless Chromium against a real partusd running the neck bench: the canvas
// draws and changes as the sim steps, the plots grow, a parameter set in the panel reaches the
// server, a viewer token gets no controls and its commands are refused, late joiners and
// reconnecting pages catch up, the exports hold the plotted data, and the credit of the real
// pelvis is shown with it.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Daemon, launch, openViewer, status, waitFor, screenshot, runCases, check, ARTIFACTS, ROOT } from './harness.mjs';

const daemon = new Daemon('neck-bench.json');
let browser;

// Paused and reset, the picture at t = 0 (head upright) must differ from the one after 1.5 s of
// steps under the bench's flexion torque.
async function canvas_renders_and_changes() {
  const page = await openViewer(browser, daemon, 'instructor');
  const req = (op, args) => page.evaluate(([o, a]) => window.partus.request(o, a), [op, args || {}]);
  await req('pause');
  await req('reset');
  await waitFor(page, (s) => s.simTime === 0, 'no frame at t = 0 after the reset');
  const a = await page.evaluate(() => window.partus.pixelStats());
  check(a.lit > 0.01, `only ${(100 * a.lit).toFixed(2)} % of the canvas differs from the background`);
  await screenshot(page, 'canvas-t0');
  await req('step', { n: 1500 });
  await waitFor(page, (s) => s.simTime > 1.4, 'no frame after stepping 1.5 s');
  const b = await page.evaluate(() => window.partus.pixelStats());
  await screenshot(page, 'canvas-t1.5');
  check(b.lit > 0.01, 'canvas went blank');
  check(b.checksum !== a.checksum, 'canvas identical after the head turned');
  await req('resume');
  await waitFor(page, (s) => s.running && s.simTime > 2, 'session did not resume');
  await new Promise((r) => setTimeout(r, 3000));
  const s = await status(page);
  console.log(`# canvas ${a.width}x${a.height}, ${(100 * b.lit).toFixed(1)} % lit; ${s.fps.toFixed(1)} fps drawn, ` +
              `${s.frameHz.toFixed(1)} frames/s received, ${s.frameBytes} bytes/frame, pixel ratio ${s.pixelRatio}`);
  await page.close();
}

async function plots_grow() {
  const page = await openViewer(browser, daemon, 'viewer');
  const first = await waitFor(page, (s) => s.plotPoints.flexion > 0, 'flexion plot stayed empty');
  const later = await waitFor(page, (s) => s.plotPoints.flexion > first.plotPoints.flexion + 10, 'flexion plot did not grow');
  check(later.plotPoints.lateral > 0 && later.plotPoints.rotation > 0, `plots of lateral bending and rotation empty: ${JSON.stringify(later.plotPoints)}`);
  // Quantities the neck bench does not compute say so instead of plotting zeros.
  check(later.plotPoints.descent === 0, 'descent plotted though the scenario has no descent metric');
  const title = await page.locator('.plot-descent .u-title').textContent();
  check(/not in this scenario/.test(title), `descent plot title "${title}"`);
  await screenshot(page, 'plots');
  await page.close();
}

// Sets a parameter through the panel's number field and reads it back from the server on a
// second connection.
async function parameter_round_trip() {
  const page = await openViewer(browser, daemon, 'instructor');
  const params = (await page.evaluate(() => window.partus.request('get_params'))).params;
  const p = params.find((x) => x.path !== 'time_scale' && Number.isFinite(x.min) && Number.isFinite(x.max) && x.max > x.min && x.max - x.min < 1e7);
  check(p, `no bounded parameter in ${JSON.stringify(params.map((x) => x.path))}`);
  const panelPaths = await page.locator('.instructor-panel [data-path]').evaluateAll((els) => els.map((e) => e.dataset.path));
  check(params.every((x) => panelPaths.includes(x.path)), `panel lacks parameters: listed ${panelPaths.length} of ${params.length}`);
  const target = Number((p.min + 0.37 * (p.max - p.min)).toPrecision(3));
  const input = page.locator(`.instructor-panel [data-path="${p.path}"] input:not([type=range])`).first();
  await input.fill(String(target));
  await input.press('Enter');
  await input.blur();
  const viewer = await openViewer(browser, daemon, 'viewer');
  let seen = null;
  for (let i = 0; i < 50 && seen !== target; i++) {
    const list = (await viewer.evaluate(() => window.partus.request('get_params'))).params;
    seen = list.find((x) => x.path === p.path).value;
    if (Math.abs(seen - target) > 1e-9 * Math.abs(target)) await new Promise((r) => setTimeout(r, 100));
    else seen = target;
  }
  check(seen === target, `${p.path}: set ${target} in the panel, server reports ${seen}`);
  // A refused command is shown in words and changes nothing: start while running.
  await page.locator('.instructor-panel button', { hasText: 'start' }).click();
  const notice = page.locator('#notices li.error').first();
  await notice.waitFor({ timeout: 20000 });
  const text = await notice.textContent();
  check(/already running/.test(text), `error shown as "${text}"`);
  check((await status(page)).running, 'session stopped after a refused start');
  await screenshot(page, 'panel-after-set');
  await viewer.close();
  await page.close();
}

async function viewer_has_no_controls_and_is_refused() {
  for (const who of ['viewer', 'anonymous']) await readOnly(who);
}

// A viewer token and the plain address (the server's anonymous role is viewer) are read-only.
async function readOnly(who) {
  const page = await openViewer(browser, daemon, who);
  const s = await status(page);
  check(s.role === 'viewer', `role ${s.role}`);
  check(await page.locator('#panel').isHidden(), 'control panel visible to a viewer');
  check(await page.locator('.instructor-panel').count() === 0, 'instructor panel built for a viewer');
  const refusals = await page.evaluate(async () => {
    const out = [];
    for (const [op, args] of [['pause', {}], ['set_param', { path: 'time_scale', value: 2 }], ['reset', {}]]) {
      try { await window.partus.request(op, args); out.push(`${op}: accepted`); } catch (e) { out.push(`${op}: ${e.code}`); }
    }
    return out;
  });
  check(refusals.every((r) => r.endsWith(': forbidden')), `viewer commands: ${refusals.join(', ')}`);
  const t = (await status(page)).simTime;
  await waitFor(page, (x) => x.running && x.simTime > t + 0.5, 'session no longer running after the refused commands');
  await screenshot(page, who);
  await page.close();
}

async function unknown_token_is_refused_in_words() {
  const page = await browser.newPage();
  await page.goto(`http://127.0.0.1:${daemon.port}/?token=not-a-known-token`);
  await page.locator('#conn', { hasText: 'refused the token' }).waitFor({ timeout: 20000 });
  const s = await status(page);
  check(!s.connected && s.frames === 0 && s.role === null, `unknown token got ${JSON.stringify({ role: s.role, frames: s.frames })}`);
  check(await page.locator('#panel').isHidden(), 'panel shown without a role');
  await page.close();
}

async function late_joiner_catches_up() {
  const first = await openViewer(browser, daemon, 'viewer');
  await new Promise((r) => setTimeout(r, 1500));
  const joinedAt = (await first.evaluate(() => window.partus.request('get_state'))).time_s;
  const late = await openViewer(browser, daemon, 'viewer');
  const b = await status(late);
  check(b.simTime > 1, `late joiner starts at t = ${b.simTime} s, not mid-session`);
  await waitFor(late, (s) => s.simTime >= joinedAt, `late joiner never reached the ${joinedAt} s the session had when it joined`);
  const server = await late.evaluate(() => window.partus.request('get_state'));
  check(JSON.stringify(b.bodies) === JSON.stringify(server.bodies.map((x) => x.name)), `late joiner's bodies ${b.bodies}`);
  await first.close();
  await late.close();
}

// Loading a scenario from the panel swaps the model in: a new scene, time from zero, paused;
// start from the panel runs it again.
async function scenario_load_from_panel() {
  const page = await openViewer(browser, daemon, 'instructor');
  const before = await status(page);
  const select = page.locator('.instructor-panel select').first();
  const options = await select.locator('option').allTextContents();
  check(options.includes('neck-bench.json'), `scenario list ${options}`);
  await select.selectOption('neck-bench.json');
  await page.locator('.instructor-panel button', { hasText: 'load scenario' }).click();
  await page.locator('#notices li.info', { hasText: 'load_scenario: done' }).waitFor({ timeout: 20000 });
  const loaded = await waitFor(page, (s) => !s.running && s.simTime < before.simTime, 'scene not reloaded');
  check(loaded.samples <= 2, `plots kept ${loaded.samples} samples of the previous model`);
  await page.locator('.instructor-panel button', { hasText: 'start' }).click();
  await waitFor(page, (s) => s.running && s.simTime > loaded.simTime + 0.5, 'session did not run after start');
  await page.close();
}

// The Visible Human Female pelvis's licence asks for its credit wherever it is shown: the
// page shows the scene's credit line once the instructor loads the scene in that pelvis, and
// none for the neck bench (the VHF part is skipped, with a note, without a mirror of it). The
// header names the scenario loaded.
async function credit_shown_with_the_real_pelvis() {
  const page = await openViewer(browser, daemon, 'instructor');
  await waitFor(page, (s) => s.simTime > 0, 'no frame');
  check(await page.locator('#credit').isHidden(), 'a credit line for the neck bench');
  if (!['assets/anatomy/vhf', '../shared/anatomy/vhf-pelvis'].some((p) => existsSync(join(ROOT, p)))) {
    console.log('# note: no Visible Human Female mirror, the real pelvis skipped');
    await page.close();
    return;
  }
  const req = (op, args) => page.evaluate(([o, a]) => window.partus.request(o, a), [op, args || {}]);
  const session = (await status(page)).session;
  await req('load_scenario', { scenario: 'labour-lot-vhf.json', session });
  const credit = page.locator('#credit', { hasText: 'https://doi.org/10.48539/HBM427.CCRP.887, CC BY 4.0' });
  await credit.waitFor({ state: 'visible', timeout: 20000 });
  console.log(`# credit: ${await credit.textContent()}`);
  await screenshot(page, 'credit-vhf');
  const header = await page.locator('#session').textContent();
  check(header.endsWith('labour-lot-vhf.json'), `the header still says '${header}'`);
  await req('load_scenario', { scenario: 'neck-bench.json', session });
  await page.locator('#credit').waitFor({ state: 'hidden', timeout: 20000 });
  await page.close();
}

// The server dies and comes back on the same port: the page reconnects and draws again without
// a reload (a marker set on the window survives).
async function resync_after_connection_killed() {
  const page = await openViewer(browser, daemon, 'instructor');
  await page.evaluate(() => { window.__sameDocument = true; });
  const before = await status(page);
  await daemon.stop('SIGKILL');
  await waitFor(page, (s) => !s.connected, 'page did not notice the dropped connection');
  await screenshot(page, 'disconnected');
  await daemon.start();
  const after = await waitFor(page, (s) => s.connected && s.connects > before.connects && s.frames > before.frames + 5,
                              'page did not resync after the server came back', 30000);
  check(await page.evaluate(() => window.__sameDocument === true), 'page was reloaded');
  check(await page.locator('.instructor-panel [data-path]').count() > 0, 'panel lost its parameters');
  const px = await page.evaluate(() => window.partus.pixelStats());
  check(px.lit > 0.01, 'canvas blank after the resync');
  await screenshot(page, 'resynced');
  // A connection the page itself loses (network drop) also comes back.
  await page.evaluate(() => window.partus.dropConnection());
  await waitFor(page, (s) => s.connected && s.connects > after.connects && s.frames > after.frames + 5,
                'page did not reconnect after a dropped socket');
  await page.close();
}

async function exports_hold_the_series() {
  const page = await openViewer(browser, daemon, 'viewer');
  await waitFor(page, (s) => s.samples > 20, 'too few samples');
  const [csvDl] = await Promise.all([page.waitForEvent('download'), page.click('#csv')]);
  const csvPath = join(ARTIFACTS, 'series.csv');
  await csvDl.saveAs(csvPath);
  const lines = readFileSync(csvPath, 'utf8').trim().split('\n');
  const head = lines[0].split(',');
  const s = await status(page);
  check(head[0] === 'time_s' && s.metrics.every((m) => head.includes(m)), `CSV header ${lines[0]}`);
  check(lines.length > 20, `CSV has ${lines.length} lines`);
  const times = lines.slice(1).map((l) => Number(l.split(',')[0]));
  check(times.every((t, i) => i === 0 || t > times[i - 1]), 'CSV times not increasing');
  const [pngDl] = await Promise.all([page.waitForEvent('download'), page.click('#png')]);
  const pngPath = join(ARTIFACTS, 'view.png');
  await pngDl.saveAs(pngPath);
  const png = readFileSync(pngPath);
  check(png.subarray(1, 4).toString() === 'PNG' && png.length > 2000, `PNG export of ${png.length} bytes`);
  await page.close();
}

async function push_on_the_head() {
  const page = await openViewer(browser, daemon, 'instructor');
  await page.locator('.instructor-panel button', { hasText: /^push$/ }).click();
  const done = page.locator('#notices li.info', { hasText: 'apply_force: done' });
  await done.waitFor({ timeout: 20000 });
  await page.close();
}

let failed = 1;
try {
  await daemon.start();
  browser = await launch();
  failed = await runCases('e2e_viewer', [canvas_renders_and_changes, plots_grow, parameter_round_trip,
    viewer_has_no_controls_and_is_refused, unknown_token_is_refused_in_words, late_joiner_catches_up, push_on_the_head, exports_hold_the_series,
    scenario_load_from_panel, credit_shown_with_the_real_pelvis, resync_after_connection_killed]);
} catch (e) {
  console.log(`FAIL e2e_viewer/setup: ${e.message}`);
} finally {
  if (browser) await browser.close();
  await daemon.stop();
}
process.exit(failed ? 1 : 0);
