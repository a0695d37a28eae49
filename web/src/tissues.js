// Soft tissues: a surface mesh from the scene (mesh_url: JSON {nodes: nnode x 3 rest
// positions in m, triangles: indices}, protocol/SPEC.md section 1) moved by the displacement
// frames and coloured by displacement magnitude. The vertex buffers are updated in place.
import * as THREE from 'three';
import { colourAt } from './colormap.js';

const PLAIN_COLOUR = 0xc98f8f;

export class Tissue {
  constructor(desc) {
    this.id = desc.id;
    this.name = desc.name || `tissue ${desc.id}`;
    this.nnode = desc.nnode;
    this.group = new THREE.Group();
    this.group.name = this.name;
    this.rest = null;
    this.maxDisp = 0;
    this.last = null;     // the newest displacements received (Float32Array nnode x 3, m)
    this.stale = false;   // `last` is not drawn yet (mesh still loading, or hidden)
    this.updates = 0;
    this.plain = false;   // a plain surface: no displacement colours, normals from the faces
  }

  setPlain(on) {
    this.plain = on;
    if (!this.mesh) return;
    const mat = this.mesh.material;
    mat.vertexColors = !on;
    mat.flatShading = on;
    mat.color.set(on ? PLAIN_COLOUR : 0xffffff);
    mat.needsUpdate = true;
    this.stale = true;
  }

  async load(url) {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`tissue mesh ${url}: HTTP ${res.status} ${(await res.text()).trim()}`);
    this.setMesh(await res.json(), url);
  }

  // m: {nodes: nnode x 3 (m), triangles: indices into nodes}.
  setMesh(m, where) {
    if (!Array.isArray(m.nodes) || !Array.isArray(m.triangles) || m.nodes.length % 3) throw new Error(`tissue mesh ${where}: nodes and triangles expected`);
    if (Number.isInteger(this.nnode) && m.nodes.length !== 3 * this.nnode) throw new Error(`tissue mesh ${where}: ${m.nodes.length / 3} nodes, the scene says ${this.nnode}`);
    this.rest = Float32Array.from(m.nodes);
    const geom = new THREE.BufferGeometry();
    geom.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(this.rest), 3));
    const colour = new THREE.BufferAttribute(new Float32Array(this.rest.length), 3);
    for (let i = 0; i < this.rest.length; i += 3) colourAt(0, colour.array, i);
    geom.setAttribute('color', colour);
    geom.setIndex(m.triangles);
    geom.computeVertexNormals();
    const mat = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.8, side: THREE.DoubleSide });
    this.mesh = new THREE.Mesh(geom, mat);
    this.group.add(this.mesh);
    this.setPlain(this.plain);
  }

  // disp: Float32Array nnode x 3 (m), the newest displacements; drawn by redraw().
  receive(disp) {
    this.last = disp;
    this.stale = true;
  }

  // Draws the newest displacements received unless they are drawn already (or `again`), with
  // colours scaled to scaleMax (m). Returns the largest |u| drawn (m).
  redraw(scaleMax, again = false) {
    const disp = this.last;
    if (!this.rest || !(this.stale || again) || !disp || disp.length !== this.rest.length) return this.maxDisp;
    const pos = this.mesh.geometry.attributes.position;
    const col = this.mesh.geometry.attributes.color;
    let max = 0;
    for (let i = 0; i < disp.length; i += 3) {
      const ux = disp[i], uy = disp[i + 1], uz = disp[i + 2];
      pos.array[i] = this.rest[i] + ux; pos.array[i + 1] = this.rest[i + 1] + uy; pos.array[i + 2] = this.rest[i + 2] + uz;
      const u = Math.hypot(ux, uy, uz);
      if (u > max) max = u;
      if (!this.plain) colourAt(u / scaleMax, col.array, i);
    }
    pos.needsUpdate = true;
    if (!this.plain) {
      col.needsUpdate = true;
      this.mesh.geometry.computeVertexNormals();
    }
    this.mesh.geometry.computeBoundingSphere();
    this.maxDisp = max;
    this.stale = false;
    this.updates++;
    return max;
  }

  // What is drawn, for scripts and tests: the surface's triangles, the largest displacement, the
  // reddest vertex colour, the mean colour and a sum over the vertex positions.
  status() {
    const out = { id: this.id, name: this.name, nnode: this.nnode, loaded: !!this.rest, visible: this.group.visible, plain: this.plain,
                  triangles: this.mesh ? this.mesh.geometry.index.count / 3 : 0,
                  updates: this.updates, maxDispMm: 1000 * this.maxDisp, maxRed: 0, meanColour: [0, 0, 0], positionSum: 0 };
    if (!this.rest) return out;
    const col = this.mesh.geometry.attributes.color.array, pos = this.mesh.geometry.attributes.position.array;
    for (let i = 0; i < col.length; i += 3) {
      out.maxRed = Math.max(out.maxRed, col[i]);
      for (let k = 0; k < 3; k++) out.meanColour[k] += (3 * col[i + k]) / col.length;
    }
    for (let i = 0; i < pos.length; i++) out.positionSum += pos[i];
    return out;
  }
}
