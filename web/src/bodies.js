// Three.js objects for the bodies a scene lists: analytic shapes from shape + size_m
// (half-extents / semi-axes) centred on the centre of mass, which is what the pose block
// positions, or a triangle mesh from mesh_url in the body frame, whose origin sits at
// pose - R com (protocol/SPEC.md, scene description).
import * as THREE from 'three';
import { STLLoader } from 'three/addons/loaders/STLLoader.js';
import { OBJLoader } from 'three/addons/loaders/OBJLoader.js';

const PALETTE = { head: 0xf2c6a0, trunk: 0xe0a989, bone: 0xefe6d2 };

function isBone(name) { return /pelvis|hip|ilium|sacrum|coccyx|pubis|ischium|bone/i.test(name); }

export function bodyColour(name) {
  if (isBone(name)) return PALETTE.bone;
  return /head/i.test(name) ? PALETTE.head : PALETTE.trunk;
}

function shapeGeometry(shape, size) {
  const [a, b, c] = size;
  switch (shape) {
    case 'sphere': return new THREE.SphereGeometry(a, 48, 32);
    case 'ellipsoid': { const g = new THREE.SphereGeometry(1, 48, 32); g.scale(a, b, c); return g; }
    case 'box': return new THREE.BoxGeometry(2 * a, 2 * b, 2 * c);
    // capsule and cylinder: radius a, half-length b along +y
    case 'capsule': return new THREE.CapsuleGeometry(a, 2 * b, 12, 32);
    case 'cylinder': return new THREE.CylinderGeometry(a, a, 2 * b, 40);
    default: return null;
  }
}

async function meshGeometry(url) {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`mesh ${url}: HTTP ${res.status}`);
  if (/\.stl$/i.test(url)) return new STLLoader().parse(await res.arrayBuffer());
  if (/\.obj$/i.test(url)) {
    const group = new OBJLoader().parse(await res.text());
    let geom = null;
    group.traverse((o) => { if (!geom && o.isMesh) geom = o.geometry; });
    if (!geom) throw new Error(`mesh ${url}: no triangles`);
    return geom;
  }
  throw new Error(`mesh ${url}: only .stl and .obj meshes are understood`);
}

// Returns a THREE.Object3D for one scene body; meshes load in the background (onLoaded() then).
export function makeBody(desc, onError, onLoaded = () => {}) {
  const group = new THREE.Group();
  group.name = desc.name;
  group.userData.bone = isBone(desc.name);
  const material = new THREE.MeshStandardMaterial({ color: bodyColour(desc.name), roughness: 0.65, metalness: 0.0,
                                                    transparent: group.userData.bone, opacity: group.userData.bone ? 0.85 : 1 });
  group.userData.material = material;
  const add = (geom) => {
    geom.computeVertexNormals();
    const mesh = new THREE.Mesh(geom, material);
    group.add(mesh);
  };
  const com = desc.com_m || [0, 0, 0];
  if (desc.mesh_url) meshGeometry(desc.mesh_url).then((g) => { add(g.translate(-com[0], -com[1], -com[2])); onLoaded(); }, onError);
  else {
    const geom = shapeGeometry(desc.shape, desc.size_m || [0.05, 0.05, 0.05]);
    // the shape's own axes in the body frame (the parametric head's tilted ellipsoid)
    const q = desc.shape_quat;
    if (geom && q) geom.applyQuaternion(new THREE.Quaternion(q[0], q[1], q[2], q[3]));
    if (geom) add(geom);
  }
  // A small axis triad shows orientation (the face is +z, the vertex +y).
  if (!group.userData.bone) {
    const r = Math.max(...(desc.size_m || [0.05])) * 1.25;
    const axes = new THREE.AxesHelper(r);
    axes.material.depthTest = false;
    axes.renderOrder = 2;
    group.add(axes);
  }
  return group;
}
