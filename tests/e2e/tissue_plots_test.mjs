#!/usr/bin/env node
// The tissue plots in headless Chromium against a real partusd running
// assets/scenarios/tissue-demo.json: the force of the soft tissue on the fetus rises to the
// sphere's weight as it comes to rest on the block and to weight + load under the scenario's
// load; the largest stretch leaves 1 as the block is pressed; both are what the server reports
// and are in the CSV export. A scene without soft tissue says it has neither (and, without
// collision meshes, no bone force). In labour-lot the bones' force on the fetus is plotted as
// the server reports it.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Daemon, ROOT, ARTIFACTS, launch, openViewer, screenshot, runCases, check, waitFor } from './harness.mjs';

const G = 9.81;
let browser;
const req = (page, op, args) => page.evaluate(([o, a]) => window.partus.request(o, a), [op, args || {}]);

async function tissue_force_and_stretch_are_plotted_and_exported() {
  const spec = JSON.parse(readFileSync(join(ROOT, 'assets', 'scenarios', 'tissue-demo.json'), 'utf8'));
  const weight = spec.bodies[0].mass_kg * G, load = -spec.loads[0].force_n[1];
  const daemon = await new Daemon('tissue-demo.json').start();
  try {
    const page = await openViewer(browser, daemon, 'instructor');
    const title = await page.locator('.plot-tissueForce .u-title').textContent();
    check(title === 'Tissue force on the fetus (N)', `tissue force plot titled "${title}"`);
    check((await page.locator('.plot-stretch .u-title').textContent()).startsWith('Pelvic floor: largest stretch'), 'stretch plot title');
    // The scene starts running on its own once loaded; pause it after that, so that only the
    // step commands below advance it.
    await waitFor(page, (x) => x.running, 'the scene never started running');
    await req(page, 'pause');
    await req(page, 'reset');
    await waitFor(page, (x) => !x.running && x.simTime === 0, 'the scene did not stay paused at 0 after reset');
    // one frame, so one sample, per step command: 2.5 s at rest under the weight, then 2 s of load
    const plotted = async (t) => {
      const s = await waitFor(page, (x) => Math.abs(x.simTime - t) < 1e-9 && x.plotLast.tissueForce !== null && x.plotPoints.tissueForce >= x.samples, `plots never reached t = ${t} s`);
      const m = await req(page, 'get_metrics');
      return { s, m };
    };
    let t = 0;
    for (let k = 0; k < 5; k++) t = (await req(page, 'step', { n: 500 })).time_s;
    const rest = await plotted(t);
    check(Math.abs(rest.s.plotLast.tissueForce - weight) < 0.03 * weight, `at rest the tissue force is ${rest.s.plotLast.tissueForce} N, the weight ${weight} N`);
    check(Math.abs(rest.s.plotLast.tissueForce - rest.m.tissue_force_n) < 1e-4 * weight, 'the plot is not what the server reports');
    check(rest.s.plotLast.stretch > 1.001 && Math.abs(rest.s.plotLast.stretch - rest.m.tissue_max_stretch) < 1e-6,
          `largest stretch ${rest.s.plotLast.stretch}, server ${rest.m.tissue_max_stretch}`);
    for (let k = 0; k < 4; k++) t = (await req(page, 'step', { n: 500 })).time_s;
    const pressed = await plotted(t);
    check(Math.abs(pressed.s.plotLast.tissueForce - (weight + load)) < 0.05 * (weight + load),
          `under the load the tissue force is ${pressed.s.plotLast.tissueForce} N, weight + load ${weight + load} N`);
    check(pressed.s.plotLast.stretch > rest.s.plotLast.stretch, 'the load did not stretch the tissue further');
    check(pressed.s.plotPoints.tissueForce >= 9 && pressed.s.plotPoints.stretch === pressed.s.plotPoints.tissueForce, `plot points ${JSON.stringify(pressed.s.plotPoints)}`);
    await screenshot(page, 'tissue-plots');

    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#csv')]);
    const path = join(ARTIFACTS, 'tissue-series.csv');
    await dl.saveAs(path);
    const lines = readFileSync(path, 'utf8').trim().split('\n');
    const head = lines[0].split(','), last = lines[lines.length - 1].split(',').map(Number);
    const col = (n) => last[head.indexOf(n)];
    check(head.includes('tissue_force_n') && head.includes('tissue_max_stretch'), `CSV header ${lines[0]}`);
    check(Math.abs(col('time_s') - t) < 1e-9, `the CSV ends at ${col('time_s')} s, not ${t} s`);
    check(Math.abs(col('tissue_force_n') - pressed.s.plotLast.tissueForce) < 1e-9 &&
          Math.abs(col('tissue_max_stretch') - pressed.s.plotLast.stretch) < 1e-9, `CSV row ${lines[lines.length - 1]}`);
    await page.close();
  } finally {
    await daemon.stop();
  }
}

async function no_tissue_no_tissue_plots() {
  const daemon = await new Daemon('neck-bench.json').start();
  try {
    const page = await openViewer(browser, daemon, 'viewer');
    await waitFor(page, (s) => s.samples > 5 && s.plotPoints.flexion > 0, 'no samples');
    const s = await waitFor(page, (x) => x.plotPoints.tissueForce === 0, 'tissue force plotted');
    check(s.plotPoints.stretch === 0, 'stretch plotted for a scene without tissue');
    const title = await page.locator('.plot-tissueForce .u-title').textContent();
    check(title.endsWith('not in this scenario'), `title "${title}"`);
    const bone = await page.locator('.plot-boneForce .u-title').textContent();
    check(bone.endsWith('not in this scenario'), `a scene without collision meshes has a bone force plot titled "${bone}"`);
    await page.close();
  } finally {
    await daemon.stop();
  }
}

// The bones' push on the fetus in labour-lot: nothing before the head reaches the inlet, then,
// once it rests on the sacrum, coccyx and hip bones at 40 s, what the server reports as
// bone_force_n.
async function bone_force_is_plotted() {
  const daemon = await new Daemon('labour-lot.json').start();
  try {
    const page = await openViewer(browser, daemon, 'instructor');
    const title = await page.locator('.plot-boneForce .u-title').textContent();
    check(title === 'Bone force on the fetus (N)', `bone force plot titled "${title}"`);
    await waitFor(page, (x) => x.running, 'the scene never started running');
    await req(page, 'pause');
    await req(page, 'reset');
    await waitFor(page, (x) => !x.running && x.simTime === 0, 'the scene did not stay paused at 0 after reset');
    // Stepped 5 s of simulation per request: each must be answered within the viewer's 10 s,
    // on a loaded machine too.
    const at = async (n) => {
      let t;
      for (let left = n; left > 0; left -= 2500) t = (await req(page, 'step', { n: Math.min(left, 2500) })).time_s;
      const s = await waitFor(page, (x) => Math.abs(x.simTime - t) < 1e-9 && x.plotLast.boneForce !== null && x.plotPoints.boneForce >= x.samples,
                              `plots never reached t = ${t} s`);
      return { s, m: await req(page, 'get_metrics') };
    };
    const early = await at(500);
    check(early.s.plotLast.boneForce === 0 && early.m.bone_force_n === 0, `bone force ${early.s.plotLast.boneForce} N at 1 s, above the inlet`);
    const later = await at(19500);
    check(later.m.bone_force_n > 1, `the server reports ${later.m.bone_force_n} N of bone force at 40 s`);
    check(Math.abs(later.s.plotLast.boneForce - later.m.bone_force_n) < 1e-4 * later.m.bone_force_n,
          `plotted ${later.s.plotLast.boneForce} N, the server reports ${later.m.bone_force_n} N`);
    await page.close();
  } finally {
    await daemon.stop();
  }
}

browser = await launch();
const failures = await runCases('tissue_plots', [tissue_force_and_stretch_are_plotted_and_exported, no_tissue_no_tissue_plots,
                                                 bone_force_is_plotted]);
await browser.close();
process.exit(failures ? 1 : 0);
