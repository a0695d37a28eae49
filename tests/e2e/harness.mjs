// Shared by the e2e suites: a real partusd on a free loopback port with instructor and viewer
// tokens, serving the built viewer (web/dist); headless Debian Chromium through playwright-core;
// PASS/FAIL lines; screenshots kept under $PARTUS_BUILD/test-artifacts/e2e.
import { spawn } from 'node:child_process';
import { mkdtempSync, mkdirSync, writeFileSync, existsSync, createWriteStream, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createInterface } from 'node:readline';
import { chromium } from 'playwright-core';

export const ROOT = process.env.PARTUS_ROOT || new URL('../..', import.meta.url).pathname;
export const BUILD = process.env.PARTUS_BUILD || join(ROOT, 'build');
export const ARTIFACTS = join(BUILD, 'test-artifacts', 'e2e');
export const TOKENS = { instructor: 'instructor-token-e2e-0001', viewer: 'viewer-token-e2e-0001' };
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--no-first-run', '--use-gl=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'];

export class Daemon {
  // scenario: a file of assets/scenarios, or of scenarioDir when given.
  constructor(scenario = 'neck-bench.json', scenarioDir = join(ROOT, 'assets', 'scenarios')) {
    this.dir = mkdtempSync(join(tmpdir(), 'partus-e2e-'));
    this.config = join(this.dir, 'partusd.json');
    writeFileSync(this.config, JSON.stringify({
      port: 0, bind: '127.0.0.1', web_root: join(ROOT, 'web', 'dist'),
      scenario_dir: scenarioDir, state_dir: '', record_dir: join(this.dir, 'rec'),
      checkpoint_s: 0, anonymous_role: 'viewer', frame_rate_hz: 30,
      tokens: [{ token: TOKENS.instructor, role: 'instructor' }, { token: TOKENS.viewer, role: 'viewer' }],
    }));
    this.scenario = scenario;
    this.port = 0;
  }

  // Starts partusd (on the same port as before when restarting) and waits for its banner.
  async start() {
    const exe = join(BUILD, 'partusd');
    if (!existsSync(exe)) throw new Error(`${exe} is not built`);
    const args = ['--config', this.config, '--scenario', this.scenario, '--port', String(this.port)];
    const log = createWriteStream(join(this.dir, 'partusd.log'), { flags: 'a' });
    this.proc = spawn(exe, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    this.proc.stderr.pipe(log);
    const line = await new Promise((resolve, reject) => {
      const rl = createInterface({ input: this.proc.stdout });
      const timer = setTimeout(() => reject(new Error('partusd printed no banner in 10 s')), 10000);
      rl.once('line', (l) => { clearTimeout(timer); resolve(l); });
      this.proc.once('exit', (code) => reject(new Error(`partusd exited with ${code}: ${this.log()}`)));
    });
    const m = line.match(/:(\d+)\//);
    if (!m) throw new Error(`partusd banner without a port: ${line}`);
    this.port = Number(m[1]);
    return this;
  }

  log() { try { return readFileSync(join(this.dir, 'partusd.log'), 'utf8').slice(-2000); } catch { return ''; } }

  // The page's address for a role; 'anonymous' is the plain address students get.
  url(role) { return `http://127.0.0.1:${this.port}/${role === 'anonymous' ? '' : `?token=${TOKENS[role]}`}`; }

  async stop(signal = 'SIGTERM') {
    if (!this.proc || this.proc.exitCode !== null) return;
    const done = new Promise((r) => this.proc.once('exit', r));
    this.proc.kill(signal);
    const timer = setTimeout(() => this.proc.kill('SIGKILL'), 5000);
    await done;
    clearTimeout(timer);
  }
}

export async function launch() {
  return chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: CHROMIUM_ARGS });
}

// Opens the viewer and waits until it draws frames of a session.
export async function openViewer(browser, daemon, role, size = { width: 1280, height: 800 }) {
  const page = await browser.newPage({ viewport: size, acceptDownloads: true });
  page.on('pageerror', (e) => console.log(`# page error (${role}): ${e.message}`));
  await page.goto(daemon.url(role), { waitUntil: 'domcontentloaded', timeout: 60000 });
  await waitFor(page, (s) => s.frames > 2 && s.bodies.length > 0, `${role} page never received frames`, 45000);
  return page;
}

export async function status(page) { return page.evaluate(() => window.partus.status); }

// Polls the page's status until pred(status) holds.
// Deadlines are generous: SwiftShader on a loaded machine is slow, and nothing here is timed.
export async function waitFor(page, pred, what, timeoutMs = 30000) {
  const t0 = Date.now();
  let s = null;
  while (Date.now() - t0 < timeoutMs) {
    s = await page.evaluate(() => (window.partus ? window.partus.status : null));
    if (s && pred(s)) return s;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`${what}; last status ${JSON.stringify(s)}`);
}

export async function screenshot(page, name) {
  mkdirSync(ARTIFACTS, { recursive: true });
  await page.screenshot({ path: join(ARTIFACTS, `${name}.png`) });
}

let failures = 0;
export async function runCases(suite, cases) {
  for (const fn of cases) {
    const name = `${suite}/${fn.name}`;
    const t0 = Date.now();
    try {
      await Promise.race([fn(), new Promise((_, rej) => setTimeout(() => rej(new Error('timed out after 180 s')), 180000))]);
      console.log(`PASS ${name}`);
      console.log(`# ${name}: ${((Date.now() - t0) / 1000).toFixed(1)} s`);
    } catch (e) {
      failures++;
      console.log(`FAIL ${name}: ${e.message}`);
    }
  }
  return failures;
}

export function check(cond, what) { if (!cond) throw new Error(what); }
