// Soft tissues: a surface mesh from the scene (mesh_url: JSON {nodes: nnode x 3 rest
// positions in m, triangles: indices}) moved by the displacement frames and coloured by
// displacement magnitude.
import * as THREE from 'three';
import { colourAt } from './colormap.js';

export class Tissue {
  constructor(desc) {
    this.id = desc.id;
    this.name = desc.name || `tissue ${desc.id}`;
    this.group = new THREE.Group();
    this.group.name = this.name;
    this.rest = null;
    this.maxDisp = 0;
  }

  async load(url) {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`tissue mesh ${url}: HTTP ${res.status}`);
    this.setMesh(await res.json(), url);
  }

  // m: {nodes: nnode x 3 (m), triangles: indices into nodes}.
  setMesh(m, where) {
    if (!Array.isArray(m.nodes) || !Array.isArray(m.triangles) || m.nodes.length % 3) throw new Error(`tissue mesh ${where}: nodes and triangles expected`);
    this.rest = Float32Array.from(m.nodes);
    const geom = new THREE.BufferGeometry();
    geom.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(this.rest), 3));
    geom.setAttribute('color', new THREE.BufferAttribute(new Float32Array(this.rest.length), 3));
    geom.setIndex(m.triangles);
    geom.computeVertexNormals();
    const mat = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.8, side: THREE.DoubleSide });
    this.mesh = new THREE.Mesh(geom, mat);
    this.group.add(this.mesh);
  }

  // disp: Float32Array nnode x 3 (m). scaleMax: colour scale top (m). Returns max |u| (m).
  update(disp, scaleMax) {
    if (!this.rest || disp.length !== this.rest.length) return this.maxDisp;
    const pos = this.mesh.geometry.attributes.position;
    const col = this.mesh.geometry.attributes.color;
    let max = 0;
    for (let i = 0; i < disp.length; i += 3) {
      const ux = disp[i], uy = disp[i + 1], uz = disp[i + 2];
      pos.array[i] = this.rest[i] + ux; pos.array[i + 1] = this.rest[i + 1] + uy; pos.array[i + 2] = this.rest[i + 2] + uz;
      const u = Math.hypot(ux, uy, uz);
      if (u > max) max = u;
      colourAt(u / scaleMax, col.array, i);
    }
    pos.needsUpdate = true;
    col.needsUpdate = true;
    this.mesh.geometry.computeVertexNormals();
    this.maxDisp = max;
    return max;
  }
}
