// Body segments from node labels and the joints between them. Labels in
// either form the simulator and users write: "thigh_l" or "left_thigh".
export const SEGMENTS = ['pelvis', 'thigh_l', 'shank_l', 'foot_l', 'thigh_r', 'shank_r', 'foot_r', 'trunk', 'head'];

export function segmentOf(label) {
  const text = (label || '').toLowerCase();
  if (SEGMENTS.includes(text)) return text;
  const m = text.match(/^(left|right)_(thigh|shank|foot)$/);
  if (m) return `${m[2]}_${m[1][0]}`;
  return null;
}

// Proximal, distal segment and the joint's name.
export const JOINTS = [
  ['pelvis', 'thigh_l', 'hip_l'],
  ['thigh_l', 'shank_l', 'knee_l'],
  ['shank_l', 'foot_l', 'ankle_l'],
  ['pelvis', 'thigh_r', 'hip_r'],
  ['thigh_r', 'shank_r', 'knee_r'],
  ['shank_r', 'foot_r', 'ankle_r'],
];

// Flexion of distal relative to proximal, degrees: the rotation of
// q_p^-1 q_d about the proximal segment's y (medio-lateral) axis, the same
// definition as the simulator's knee angle. Quaternions are [w, x, y, z].
export function flexionDeg(qp, qd) {
  const [pw, px, py, pz] = qp;
  const [dw, dx, dy, dz] = qd;
  // conj(p) * d
  const w = pw * dw + px * dx + py * dy + pz * dz;
  const y = pw * dy + px * dz - py * dw - pz * dx;
  return (2 * Math.atan2(y, w) * 180) / Math.PI;
}
