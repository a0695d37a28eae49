// What the plots show, found in whatever metrics the scene lists (protocol/SPEC.md, section 5).
// Each quantity takes the first metric name it knows; names carry their unit as a suffix (_m,
// _rad, _deg, _n), converted here to the units of the thesis's figures (mm, degrees, N).
const DEG = 180 / Math.PI;

// labour: the engine reports these only for a scene with a labour section (0 otherwise);
// tissue: only for a scene with soft tissue; contact: only for a scene with collision meshes.
export const QUANTITIES = [
  { key: 'descent', title: 'Descent: leading point y', unit: 'mm', names: ['leading_y_m'], scale: 1000, labour: true },
  { key: 'rotation', title: 'Rotation (0 = LOT, 90 = OA)', unit: 'deg', names: ['rotation_deg'], scale: 1, labour: true },
  { key: 'rotation', title: 'Axial rotation of the neck', unit: 'deg', names: ['neck_axial_rad'], scale: DEG },
  { key: 'flexion', title: 'Flexion (+) / extension (-)', unit: 'deg', names: ['neck_flexion_rad'], scale: DEG },
  { key: 'lateral', title: 'Lateral bending', unit: 'deg', names: ['neck_lateral_rad'], scale: DEG },
  { key: 'force', title: 'Expulsion force', unit: 'N', names: ['expulsion_n'], scale: 1, labour: true },
  { key: 'tissueForce', title: 'Tissue force on the fetus', unit: 'N', names: ['tissue_force_n'], scale: 1, tissue: true },
  { key: 'stretch', title: 'Pelvic floor: largest stretch', unit: 'ratio', names: ['tissue_max_stretch'], scale: 1, tissue: true },
  { key: 'boneForce', title: 'Bone force on the fetus', unit: 'N', names: ['bone_force_n'], scale: 1, contact: true },
];

export const PLOT_KEYS = ['descent', 'rotation', 'flexion', 'lateral', 'force', 'tissueForce', 'stretch', 'boneForce'];
// Metrics that are non-zero in a scene with a labour section.
export const LABOUR_SIGNS = ['leading_y_m', 'station_cm'];

// For each plot key: {title, unit, index (into the metrics block) or -1, scale, name}.
export function resolveQuantities(metricNames, labour, tissues = false, contact = false) {
  const out = {};
  for (const key of PLOT_KEYS) {
    out[key] = { key, title: QUANTITIES.find((q) => q.key === key).title, unit: '', index: -1, scale: 1 };
    for (const q of QUANTITIES.filter((c) => c.key === key && (labour || !c.labour) && (tissues || !c.tissue) && (contact || !c.contact))) {
      const name = q.names.find((n) => metricNames.includes(n));
      if (name) { out[key] = { key, title: q.title, unit: q.unit, index: metricNames.indexOf(name), scale: q.scale, name, labour: !!q.labour }; break; }
    }
  }
  return out;
}

// Occiput direction in the transverse plane (0 deg = LOT, 90 = OA, 180 = ROT, -90 = OP) in words.
const POSITIONS = ['LOT', 'LOA', 'OA', 'ROA', 'ROT', 'ROP', 'OP', 'LOP'];
export function positionName(rotationDeg) {
  const k = Math.round((((rotationDeg % 360) + 360) % 360) / 45) % 8;
  return POSITIONS[k];
}

// Station in cm relative to the interspinous plane, as clinicians say it: -2, 0, +3.
export function stationWords(stationCm) {
  const s = Math.round(stationCm);
  return `station ${s > 0 ? '+' : ''}${s}`;
}

export function metricIndex(metricNames, candidates) {
  for (const n of candidates) { const i = metricNames.indexOf(n); if (i >= 0) return i; }
  return -1;
}
