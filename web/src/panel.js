// The instructor panel: scenario, run controls, every runtime parameter the server lists
// (generated from get_params: path, unit, range, value, doc) and a push on a body.
import GUI from 'lil-gui';

function label(p) {
  const leaf = p.path.split('.').slice(1).join('.') || p.path;
  return p.unit && p.unit !== '1' ? `${leaf} [${p.unit}]` : leaf;
}

function stepFor(min, max) {
  const span = max - min;
  if (!Number.isFinite(span) || span <= 0) return undefined;
  return 10 ** Math.floor(Math.log10(span) - 3);
}

// A range is used for a slider only when it is finite and not astronomically wide.
function sliderRange(p) {
  return Number.isFinite(p.min) && Number.isFinite(p.max) && p.max > p.min && p.max - p.min < 1e7;
}

export class Panel {
  // actions: {load(name), run(op), setParam(path, value), push(body, force, duration)}
  constructor(container, actions) {
    this.actions = actions;
    this.gui = new GUI({ container, title: 'Instructor', width: 330 });
    this.gui.domElement.classList.add('instructor-panel');
    this.session = { scenario: '', load: () => this.actions.load(this.session.scenario) };
    this.run = {
      start: () => this.actions.run('start'),
      pause: () => this.actions.run('pause'),
      reset: () => this.actions.run('reset'),
    };
    this.sessionFolder = this.gui.addFolder('Scenario');
    this.runFolder = this.gui.addFolder('Run');
    this.runFolder.add(this.run, 'start');
    this.runFolder.add(this.run, 'pause');
    this.runFolder.add(this.run, 'reset');
    this.paramFolder = this.gui.addFolder('Parameters');
    this.pushFolder = this.gui.addFolder('Push on the head');
    this.push = { body: 'head', fx: 0, fy: -20, fz: 0, duration_s: 0.5,
                  push: () => this.actions.push(this.push.body, [this.push.fx, this.push.fy, this.push.fz], this.push.duration_s) };
    this.controllers = new Map();
  }

  setScenarios(names, current) {
    for (const c of [...this.sessionFolder.controllers]) c.destroy();
    this.session.scenario = names.includes(current) ? current : names[0] || '';
    this.sessionFolder.add(this.session, 'scenario', names);
    this.sessionFolder.add(this.session, 'load').name('load scenario');
  }

  setBodies(names) {
    for (const c of [...this.pushFolder.controllers]) c.destroy();
    if (!names.includes(this.push.body)) this.push.body = names.find((n) => /head/.test(n)) || names[0] || '';
    this.pushFolder.add(this.push, 'body', names);
    for (const k of ['fx', 'fy', 'fz']) this.pushFolder.add(this.push, k, -200, 200, 1).name(`${k} [N]`);
    this.pushFolder.add(this.push, 'duration_s', 0.01, 10, 0.01).name('duration [s]');
    this.pushFolder.add(this.push, 'push').name('push');
  }

  // params: [{path, unit, min, max, value, doc}] from get_params.
  setParams(params) {
    for (const f of [...this.paramFolder.folders]) f.destroy();
    for (const c of [...this.paramFolder.controllers]) c.destroy();
    this.controllers.clear();
    this.values = {};
    const folders = new Map();
    for (const p of params) {
      const group = p.path.includes('.') ? p.path.split('.')[0] : 'session';
      if (!folders.has(group)) folders.set(group, this.paramFolder.addFolder(group));
      this.values[p.path] = p.value;
      const f = folders.get(group);
      const c = sliderRange(p) ? f.add(this.values, p.path, p.min, p.max, stepFor(p.min, p.max)) : f.add(this.values, p.path);
      c.name(label(p));
      c.domElement.title = `${p.path}: ${p.doc || ''} (${p.min} to ${p.max} ${p.unit})`;
      c.domElement.dataset.path = p.path;
      c.onFinishChange((v) => this.actions.setParam(p.path, v));
      this.controllers.set(p.path, c);
    }
  }

  // Shows a value without sending it (server replies, refusals).
  showValue(path, value) {
    const c = this.controllers.get(path);
    if (!c) return;
    this.values[path] = value;
    c.updateDisplay();
  }

  setRunning(running) {
    this.runFolder.title(running ? 'Run (running)' : 'Run (paused)');
  }
}
