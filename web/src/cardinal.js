// The cardinal movements of labour in the order they happen (the engine's events, labour.h,
// where "internal rotation" arrives with a space), and matching pushed events to them. An event counts when its name, or data.name / data.movement, is one of these.
export const MOVEMENTS = [
  ['engagement', 'Engagement'],
  ['descent', 'Descent'],
  ['flexion', 'Flexion'],
  ['internal_rotation', 'Internal rotation'],
  ['extension', 'Extension'],
  ['head_born', 'Head born'],
  ['restitution', 'Restitution'],
  ['external_rotation', 'External rotation'],
  ['expulsion', 'Expulsion'],
  ['arrest', 'Arrest'],
];

const KNOWN = new Set(MOVEMENTS.map((m) => m[0]));

export function movementOf(msg) {
  const d = msg.data || {};
  for (const n of [msg.event, d.name, d.movement, d.kind]) {
    const k = typeof n === 'string' ? n.toLowerCase().replace(/[\s-]+/g, '_') : '';
    if (KNOWN.has(k)) return k;
  }
  return null;
}
