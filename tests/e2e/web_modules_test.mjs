#!/usr/bin/env node
// The viewer's pure modules in node against the definitions they implement: the rotation
// convention of DESIGN.md (0 = LOT, 90 = OA, 180 = ROT, -90 = OP), the colour scale's ends,
// metric lookup by name, the series' reset and CSV, matching events to cardinal movements, and
// which rungs of the quality policy slow frames take when the cause is the page or the link.
import { positionName, stationWords, resolveQuantities } from '../../web/src/quantities.js';
import { colourAt } from '../../web/src/colormap.js';
import { Series } from '../../web/src/series.js';
import { movementOf } from '../../web/src/cardinal.js';
import { Tissue } from '../../web/src/tissues.js';
import { QualityPolicy } from '../../web/src/quality.js';

let failed = 0;
function test(name, fn) {
  try { fn(); console.log(`PASS web_modules/${name}`); } catch (e) { failed++; console.log(`FAIL web_modules/${name}: ${e.message}`); }
}
function eq(a, b, what) { if (JSON.stringify(a) !== JSON.stringify(b)) throw new Error(`${what}: got ${JSON.stringify(a)}, expected ${JSON.stringify(b)}`); }

test('position_names_follow_the_rotation_convention', () => {
  eq([0, 45, 90, 135, 180, -135, -90, -45].map(positionName), ['LOT', 'LOA', 'OA', 'ROA', 'ROT', 'ROP', 'OP', 'LOP'], 'octants');
  eq([360, 405, -270, 20, 23].map(positionName), ['LOT', 'LOA', 'OA', 'LOT', 'LOA'], 'wrapping and rounding');
  eq([2.2, 0, -1.6].map(stationWords), ['station +2', 'station 0', 'station -2'], 'stations');
});

test('colour_scale_runs_blue_to_red_and_clamps', () => {
  eq(colourAt(0, [0, 0, 0]), [0, 0, 1], 'zero');
  eq(colourAt(0.5, [0, 0, 0]), [0, 1, 0], 'middle');
  eq(colourAt(1, [0, 0, 0]), [1, 0, 0], 'top');
  eq(colourAt(7, [0, 0, 0]), [1, 0, 0], 'above the top');
  eq(colourAt(NaN, [0, 0, 0]), [0, 0, 1], 'not a number');
});

test('quantities_found_by_metric_name', () => {
  const neck = ['neck_flexion_rad', 'neck_axial_rad', 'neck_lateral_rad', 'sim_time_s', 'leading_y_m', 'rotation_deg', 'expulsion_n'];
  const q = resolveQuantities(neck, false);
  eq([q.flexion.index, q.lateral.index, q.rotation.index, q.descent.index, q.force.index], [0, 2, 1, -1, -1], 'indices without labour');
  if (Math.abs(q.flexion.scale * Math.PI - 180) > 1e-12) throw new Error('flexion not converted to degrees');
  // With labour, the head's rotation in the pelvis wins over the neck's axial angle.
  const p = resolveQuantities(neck, true);
  eq([p.rotation.name, p.rotation.scale, p.descent.index, p.descent.scale, p.force.index], ['rotation_deg', 1, 4, 1000, 6], 'labour metrics');
});

test('tissue_quantities_only_with_tissue', () => {
  const names = ['sim_time_s', 'tissue_force_n', 'tissue_max_stretch'];
  const without = resolveQuantities(names, false, false);
  eq([without.tissueForce.index, without.stretch.index], [-1, -1], 'a scene without tissue');
  const q = resolveQuantities(names, false, true);
  eq([q.tissueForce.index, q.tissueForce.unit, q.stretch.index, q.stretch.scale], [1, 'N', 2, 1], 'a scene with tissue');
});

test('bone_force_only_with_collision_meshes', () => {
  const names = ['sim_time_s', 'bone_force_n'];
  eq(resolveQuantities(names, false, false, false).boneForce.index, -1, 'a scene without collision meshes');
  const q = resolveQuantities(names, false, false, true);
  eq([q.boneForce.index, q.boneForce.unit, q.boneForce.title], [1, 'N', 'Bone force on the fetus'], 'a scene with them');
});

test('series_resets_when_time_goes_back_and_exports_csv', () => {
  const s = new Series();
  s.reset(['a_m', 'b_rad']);
  s.push(0.1, [1, 2]);
  s.push(0.2, [3, NaN]);
  s.push(0.2, [9, 9]);
  eq(s.csv(), 'time_s,a_m,b_rad\n0.1,1,2\n0.2,3,\n', 'csv');
  s.push(0.05, [5, 6]);
  eq([s.length, s.t, s.values], [1, [0.05], [[5], [6]]], 'after a reset of the session');
});

test('events_matched_to_cardinal_movements', () => {
  eq(movementOf({ event: 'internal_rotation', data: {} }), 'internal_rotation', 'by event name');
  eq(movementOf({ event: 'movement', data: { name: 'External rotation' } }), 'external_rotation', 'by data.name');
  eq(movementOf({ event: 'cardinal', data: { movement: 'head born', time_s: 3 } }), 'head_born', 'engine name with a space');
  eq(movementOf({ event: 'state', data: { change: 'start' } }), null, 'other events');
});

const TETRA = { nodes: [0, 0, 0, 0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01], triangles: [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3] };

test('tissue_moves_by_its_displacements_and_colours_by_magnitude', () => {
  const t = new Tissue({ id: 3 });
  t.setMesh(TETRA, 'tetrahedron');
  eq(Array.from(t.mesh.geometry.attributes.color.array), [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1], 'at rest: all blue');
  // node 1 moves by (1.2, 0, 1.6) mm: |u| = 2 mm, half the 4 mm colour scale
  t.receive(Float32Array.from([0, 0, 0, 0.0012, 0, 0.0016, 0, 0, 0, 0, 0, 0]));
  const max = t.redraw(0.004);
  if (Math.abs(max - 0.002) > 1e-9) throw new Error(`max |u| ${max}`);
  const pos = Array.from(t.mesh.geometry.attributes.position.array.slice(3, 6), (v) => Number(v.toFixed(6)));
  eq(pos, [0.0112, 0, 0.0016], 'moved node');
  const col = Array.from(t.mesh.geometry.attributes.color.array, (v) => Number(v.toFixed(3)));
  eq(col, [0, 0, 1, 0, 1, 0, 0, 0, 1, 0, 0, 1], 'colours');
  // drawn once: a second redraw without new displacements changes nothing, unless asked again
  eq([t.redraw(0.002), t.updates], [max, 1], 'redraw of the same displacements');
  eq(Number(t.redraw(0.002, true).toFixed(4)), 0.002, 'recoloured for another scale');
  eq(Array.from(t.mesh.geometry.attributes.color.array.slice(3, 6)), [1, 0, 0], 'the top of a 2 mm scale');
  const s = t.status();
  eq([s.loaded, s.updates, Number(s.maxDispMm.toFixed(3)), s.maxRed], [true, 2, 2, 1], 'status');
  // A displacement block of another size (a different mesh) leaves the tissue as it was.
  t.receive(new Float32Array(6));
  eq(t.redraw(0.004), max, 'mismatched block');
  eq(Number(t.mesh.geometry.attributes.position.array[3].toFixed(6)), 0.0112, 'position after a mismatched block');
});

test('tissue_draws_what_arrived_before_its_mesh', () => {
  const t = new Tissue({ id: 0, nnode: 4 });
  t.receive(Float32Array.from([0, -0.001, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]));
  eq(t.redraw(0.001), 0, 'nothing to draw on before the mesh');
  t.setMesh(TETRA, 'tetrahedron');
  eq(Number(t.redraw(0.001).toFixed(6)), 0.001, 'drawn once the mesh is there');
  eq(Number(t.mesh.geometry.attributes.position.array[1].toFixed(6)), -0.001, 'node 0 moved down');
  let refused = '';
  try { new Tissue({ id: 1, nnode: 5 }).setMesh(TETRA, 'tetrahedron'); } catch (e) { refused = e.message; }
  if (!/4 nodes, the scene says 5/.test(refused)) throw new Error(`a mesh with the wrong node count: "${refused}"`);
});

// One second per update, 30 frames/s offered, frames arriving at 6/s, drawing within budget:
// with the page's timer on time the link is slow; with it late the page is, whether its timer is
// over the budget that alone takes a rung (300 ms) or only late enough to miss frames (60 ms).
function degrade(lagMs) {
  const did = [];
  const q = new QualityPolicy({ setPixelRatio: (r) => did.push(`ratio ${r}`), setSurfaceOnly: () => did.push('plain'),
                                limitRate: (hz) => did.push(`rate ${hz}`) });
  let ratio = 1;
  for (let t = 0; t < 12; t++) {
    q.update({ now: t * 1000, drawMs: 8, lagMs, fps: 6, frameHz: 6, offeredHz: 30, running: true, pixelRatio: ratio });
    const r = did.findLast((x) => x.startsWith('ratio'));
    if (r) ratio = Number(r.split(' ')[1]);
  }
  return did;
}

test('slow_frames_from_a_busy_page_lower_its_drawing_first', () => {
  eq(degrade(2), ['rate 6'], 'a page on time, frames arriving slowly');
  eq(degrade(300), ['ratio 0.5', 'plain', 'rate 6'], 'a page whose timer is late');
  eq(degrade(60), ['ratio 0.5', 'plain', 'rate 6'], 'a page whose timer is a little late');
});

process.exit(failed ? 1 : 0);
