// The 3-D view: whatever bodies and tissues the scene message lists, posed by the frames, in the
// pelvis frame (+y cranial along the inlet axis, +z anterior, +x maternal left; metres).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { makeBody } from './bodies.js';
import { Tissue } from './tissues.js';
import { Contacts, FULL_N } from './contacts.js';
import { drawLegend } from './colormap.js';

const PRESETS = {
  front: { dir: [0, 0, 1], up: [0, 1, 0] },
  side: { dir: [1, 0, 0], up: [0, 1, 0] },
  top: { dir: [0, 1, 0], up: [0, 0, 1] },
};
const GLIDE_MS = 300; // a camera that follows the instructor's glides to each new view in this time

export class SceneView {
  constructor(canvas, legend, onError) {
    this.canvas = canvas;
    this.legend = legend;
    this.onError = onError;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
    this.renderer.setClearColor(0x1d2330);
    this.pixelRatio = Math.min(2, window.devicePixelRatio || 1);
    this.renderer.setPixelRatio(this.pixelRatio);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.005, 20);
    this.controls = new OrbitControls(this.camera, canvas);
    // Hooks: the camera moved by this page's own means (orbit, preset, framing, following a
    // body); the user took hold of the camera (drag or wheel).
    this.onCameraChange = () => {};
    this.onUserCamera = () => {};
    this.controls.addEventListener('change', () => { this.dirty = true; this.onCameraChange(); });
    this.controls.addEventListener('end', () => this.onCameraChange());
    this.controls.addEventListener('start', () => { this.userMoved = true; this.onUserCamera(); });
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x445566, 1.6));
    const key = new THREE.DirectionalLight(0xffffff, 1.8);
    key.position.set(0.6, 1.0, 0.9);
    this.scene.add(key);
    this.grid = new THREE.GridHelper(0.6, 12, 0x556070, 0x343c4a);
    this.grid.position.y = -0.25;
    this.scene.add(this.grid);
    this.root = new THREE.Group();
    this.scene.add(this.root);
    this.bodies = [];
    this.tissues = new Map();
    this.contacts = new Contacts();
    this.scene.add(this.contacts.group);
    this.show = { bones: true, tissues: true, fetus: true, contacts: true };
    this.surfaceOnly = false; // tissues drawn as plain surfaces (quality.js)
    this.changedAt = performance.now(); // when meshes, materials or the resolution last changed
    this.follow = null;
    this.guide = null; // the instructor's view the camera follows, or null
    this.userMoved = false; // the user orbited, panned or zoomed: meshes arriving later leave the camera be
    this.glide = null;
    this.dirty = true;
    this.renders = 0;
    this.legendMax = 0;
    this.setPreset('front');
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
    this.resize();
  }

  resize() {
    const el = this.canvas.parentElement;
    const w = Math.max(1, el.clientWidth), h = Math.max(1, el.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  setPixelRatio(r) {
    this.changedAt = performance.now();
    this.pixelRatio = r;
    this.renderer.setPixelRatio(r);
    this.resize();
  }

  // Builds the objects of a scene description (the "scene" event's data).
  setScene(desc) {
    this.root.clear();
    this.bodies = [];
    this.tissues.clear();
    this.contacts.clear();
    for (const b of desc.bodies || []) {
      const obj = makeBody(b, this.onError, () => this.meshLoaded());
      this.root.add(obj);
      this.bodies.push(obj);
    }
    this.legendMax = 0;
    for (const t of desc.tissues || []) {
      const tissue = new Tissue(t);
      tissue.setPlain(this.surfaceOnly);
      this.tissues.set(t.id, tissue);
      this.root.add(tissue.group);
      if (t.mesh_url) tissue.load(t.mesh_url).then(() => this.tissueLoaded(), this.onError);
    }
    if (this.tissues.size) drawLegend(this.legend, 1);
    this.applyVisibility();
    this.changedAt = performance.now();
    this.framed = false;
    this.dirty = true;
  }

  applyVisibility() {
    for (const b of this.bodies) b.visible = b.userData.bone ? this.show.bones : this.show.fetus;
    for (const t of this.tissues.values()) t.group.visible = this.show.tissues;
    this.contacts.group.visible = this.show.contacts;
    this.legend.hidden = this.tissues.size === 0 || !this.show.tissues || this.surfaceOnly;
    this.drawTissues();
    this.dirty = true;
  }

  // A tissue mesh arrived: draw the newest displacements on it and frame the view again with it.
  tissueLoaded() {
    this.drawTissues();
    this.meshLoaded();
  }

  meshLoaded() {
    this.changedAt = performance.now();
    this.frameBounds();
    this.dirty = true;
  }

  // Draws the shown tissues' newest displacements. The legend's top only grows (in 1 mm steps)
  // so colours stay comparable across frames; when it grows, the tissues are coloured again.
  drawTissues() {
    const shown = [...this.tissues.values()].filter((t) => t.group.visible);
    const scale = () => Math.max(this.legendMax, 1e-3);
    const max = Math.max(0, ...shown.map((t) => t.redraw(scale())));
    if (max <= this.legendMax) return;
    this.legendMax = Math.ceil(max * 1000) / 1000;
    drawLegend(this.legend, this.legendMax * 1000);
    for (const t of shown) t.redraw(scale(), true);
  }

  tissueStatus() {
    return { shown: this.show.tissues, surfaceOnly: this.surfaceOnly, legendMaxMm: 1000 * this.legendMax, legendShown: !this.legend.hidden, simTime: this.drawnTime,
             list: [...this.tissues.values()].map((t) => t.status()) };
  }

  setShown(what, on) { this.show[what] = on; this.applyVisibility(); }

  // Tissues drawn as plain surfaces: shaded by face, one colour, no displacement legend.
  setSurfaceOnly(on) {
    this.changedAt = performance.now();
    this.surfaceOnly = on;
    for (const t of this.tissues.values()) t.setPlain(on);
    this.applyVisibility();
  }

  contactStatus() { return this.contacts.status(); }

  bodyByName(name) { return this.bodies.find((b) => b.name === name) || null; }

  // frame: a decoded partus.v1 frame (poses, displacements, metrics).
  applyFrame(frame) {
    const p = frame.poses;
    for (let i = 0; p && i < Math.min(frame.nbody, this.bodies.length); i++) {
      const o = this.bodies[i];
      o.position.set(p[7 * i], p[7 * i + 1], p[7 * i + 2]);
      o.quaternion.set(p[7 * i + 3], p[7 * i + 4], p[7 * i + 5], p[7 * i + 6]);
    }
    if (frame.contacts) {
      this.contacts.set(frame.contacts);
      // a touched fetal body glows with the force on it, while contacts are shown
      for (let i = 0; i < this.bodies.length; i++) {
        const glow = this.show.contacts && !this.bodies[i].userData.bone ? Math.min(1, this.contacts.forceOn(i) / FULL_N) : 0;
        this.bodies[i].userData.material.emissive.setRGB(0.6 * glow, 0.04 * glow, 0.04 * glow);
      }
    }
    for (const [id, disp] of frame.displacements || []) {
      const t = this.tissues.get(id);
      if (t && disp) t.receive(disp);
    }
    this.drawTissues();
    this.drawnTime = frame.header.simTime;
    // The camera frames the bodies where the first frame puts them.
    if (!this.framed) { this.framed = true; this.frameBounds(); }
    if (this.follow) this.followBody();
    this.dirty = true;
  }

  // Presets frame what the scene holds so far; the camera itself moves only while the user has
  // not taken it, so an orbit made before a mesh arrived stays.
  frameBounds() {
    const box = new THREE.Box3().setFromObject(this.root);
    this.radius = box.isEmpty() ? 0.2 : Math.max(0.08, box.getBoundingSphere(new THREE.Sphere()).radius);
    this.centre = box.isEmpty() ? new THREE.Vector3() : box.getCenter(new THREE.Vector3());
    if (this.preset && !this.follow && !this.guide && !this.userMoved) this.setPreset(this.preset);
  }

  // A preset button: the user asks for this framing, which later meshes may refine again.
  choosePreset(name) {
    this.userMoved = false;
    this.setPreset(name);
  }

  setPreset(name) {
    if (name === 'follow') {
      this.follow = this.bodyByName('head') || this.bodies[this.bodies.length - 1] || null;
      this.followBody(true);
      return;
    }
    this.follow = null;
    this.preset = name;
    const { dir, up } = PRESETS[name];
    const d = (this.radius || 0.2) * 4.2;
    const c = this.centre || new THREE.Vector3();
    this.camera.up.set(...up);
    this.camera.position.set(c.x + dir[0] * d, c.y + dir[1] * d, c.z + dir[2] * d);
    this.controls.target.copy(c);
    this.controls.update();
    this.dirty = true;
    this.onCameraChange();
  }

  // Keeps the camera's offset from the followed body while the user may still orbit.
  followBody(reset = false) {
    if (!this.follow) return;
    const target = this.follow.getWorldPosition(new THREE.Vector3());
    const offset = reset ? new THREE.Vector3(0.15, 0.12, 0.3) : this.camera.position.clone().sub(this.controls.target);
    this.controls.target.copy(target);
    this.camera.position.copy(target).add(offset);
    this.controls.update();
    this.onCameraChange();
  }

  // The camera as set_view and the view event carry it (pelvis frame, metres).
  cameraView() {
    return { position_m: this.camera.position.toArray(), target_m: this.controls.target.toArray(),
             up: this.camera.up.toArray(), fov_deg: this.camera.fov };
  }

  // Follows a view from the server: the camera glides there from where it is, turning about the
  // target, and ends on the view's own numbers. Body following and the framing of new scenes
  // leave the camera alone until stopGuide().
  guideTo(v) {
    this.follow = null;
    this.guide = v;
    const c = this.camera, t = this.controls.target;
    const from = { target: t.clone(), offset: c.position.clone().sub(t), up: c.up.clone().normalize(), fov: c.fov };
    const to = { target: new THREE.Vector3(...v.target_m), up: new THREE.Vector3(...v.up).normalize(), fov: v.fov_deg };
    to.offset = new THREE.Vector3(...v.position_m).sub(to.target);
    const turn = new THREE.Quaternion().setFromUnitVectors(from.offset.clone().normalize(), to.offset.clone().normalize());
    this.glide = { from, to, turn, t0: performance.now() };
    this.dirty = true;
  }

  stopGuide() {
    this.guide = null;
    this.glide = null;
  }

  stepGlide(now) {
    const { from, to, turn, t0 } = this.glide;
    const a = Math.min(1, (now - t0) / GLIDE_MS);
    const s = a * a * (3 - 2 * a);
    const c = this.camera, t = this.controls.target;
    if (a < 1) {
      t.lerpVectors(from.target, to.target, s);
      const len = from.offset.length() + s * (to.offset.length() - from.offset.length());
      const dir = from.offset.clone().normalize().applyQuaternion(new THREE.Quaternion().slerp(turn, s));
      c.position.copy(t).addScaledVector(dir, len);
      c.up.lerpVectors(from.up, to.up, s);
      c.fov = from.fov + s * (to.fov - from.fov);
    } else {
      const v = this.guide;
      t.set(...v.target_m);
      c.position.set(...v.position_m);
      c.up.set(...v.up);
      c.fov = v.fov_deg;
      this.glide = null;
    }
    c.lookAt(t);
    c.updateProjectionMatrix();
    this.dirty = true;
  }

  render(force = false) {
    if (this.glide) this.stepGlide(performance.now());
    if (!this.dirty && !force) return false;
    this.renderer.render(this.scene, this.camera);
    this.dirty = false;
    this.renders++;
    return true;
  }

  // The current view as a PNG data URL (rendered in the same task so the buffer is intact).
  png() {
    this.render(true);
    return this.canvas.toDataURL('image/png');
  }

  // Share of pixels that differ from the background, and a checksum of the image, read back
  // right after rendering.
  pixelStats() {
    this.render(true);
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const bg = [0x1d, 0x23, 0x30];
    let lit = 0, sum = 0;
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - bg[0]) + Math.abs(px[i + 1] - bg[1]) + Math.abs(px[i + 2] - bg[2]) > 24) lit++;
      sum = (sum * 31 + px[i] + 7 * px[i + 1] + 13 * px[i + 2]) >>> 0;
    }
    return { width: w, height: h, lit: lit / (w * h), checksum: sum };
  }
}
