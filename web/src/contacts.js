// Contact highlights: a marker at each contact point of the frame's CONTACTS block and a line
// from it along the normal, its length and colour growing with the normal force (the colour
// scale of the tissue legend, full red at FULL_N). Rigid contacts and the soft tissues' contacts
// (at the centroid of the touching nodes) are drawn alike. Buffers are sized once for the
// protocol's 64 contacts and updated in place.
import * as THREE from 'three';
import { colourAt } from './colormap.js';

export const FULL_N = 50;          // force drawn fully red
const MAX = 64;                    // contacts per frame (protocol/SPEC.md, CONTACTS)
const M_PER_N = 0.0015;            // line length per newton
const MAX_LINE_M = 0.06;
const MARKER_M = 0.0025;

export class Contacts {
  constructor() {
    this.group = new THREE.Group();
    this.group.name = 'contacts';
    // drawn over the bodies they sit on: half inside a surface would hide them
    const mat = new THREE.MeshBasicMaterial({ depthTest: false, transparent: true, opacity: 0.95 });
    this.markers = new THREE.InstancedMesh(new THREE.SphereGeometry(MARKER_M, 12, 8), mat, MAX);
    this.markers.instanceColor = new THREE.InstancedBufferAttribute(new Float32Array(3 * MAX), 3);
    this.markers.count = 0;
    this.markers.renderOrder = 3;
    this.markers.frustumCulled = false;
    const geom = new THREE.BufferGeometry();
    geom.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6 * MAX), 3));
    geom.setAttribute('color', new THREE.BufferAttribute(new Float32Array(6 * MAX), 3));
    geom.setDrawRange(0, 0);
    this.lines = new THREE.LineSegments(geom, new THREE.LineBasicMaterial({ vertexColors: true, depthTest: false }));
    this.lines.renderOrder = 3;
    this.lines.frustumCulled = false;
    this.group.add(this.markers, this.lines);
    this.list = [];
    this.perBody = new Map();
  }

  // contacts: the decoded block ([{bodyA, bodyB, tissue, point, normal, force}]).
  set(contacts) {
    const n = Math.min(MAX, contacts.length);
    this.list = contacts.slice(0, n);
    this.perBody = new Map();
    const m = new THREE.Matrix4(), c = [0, 0, 0];
    const pos = this.lines.geometry.attributes.position.array, col = this.lines.geometry.attributes.color.array;
    for (let i = 0; i < n; i++) {
      const { point: p, normal: d, force, bodyA } = this.list[i];
      this.perBody.set(bodyA, (this.perBody.get(bodyA) || 0) + Math.max(0, force));
      colourAt(force / FULL_N, c);
      m.makeTranslation(p[0], p[1], p[2]);
      this.markers.setMatrixAt(i, m);
      this.markers.instanceColor.setXYZ(i, c[0], c[1], c[2]);
      const len = Math.min(MAX_LINE_M, Math.max(0, force) * M_PER_N);
      for (let k = 0; k < 3; k++) {
        pos[6 * i + k] = p[k];
        pos[6 * i + 3 + k] = p[k] + d[k] * len;
        col[6 * i + k] = c[k];
        col[6 * i + 3 + k] = c[k];
      }
    }
    this.markers.count = n;
    this.markers.instanceMatrix.needsUpdate = true;
    this.markers.instanceColor.needsUpdate = true;
    this.lines.geometry.attributes.position.needsUpdate = true;
    this.lines.geometry.attributes.color.needsUpdate = true;
    this.lines.geometry.setDrawRange(0, 2 * n);
  }

  clear() { this.set([]); }

  // Sum of the normal forces on body index b (N) in the last frame.
  forceOn(b) { return this.perBody.get(b) || 0; }

  status() {
    return { shown: this.group.visible, count: this.list.length, drawn: this.group.visible ? this.markers.count : 0,
             tissue: this.list.filter((c) => c.tissue !== null).length,
             maxForce: Math.max(0, ...this.list.map((c) => c.force)),
             totalForce: this.list.reduce((s, c) => s + c.force, 0),
             points: this.list.map((c) => c.point) };
  }
}
