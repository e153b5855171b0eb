/**
 * Forward kinematics of the 3R planar arm (paper section 3.ii, eqs 3-8).
 */
import type { Chain, JointVector, Pose } from '../arm/model';
import { wrapAngle } from '../arm/units';
import { checkJoints } from './check';
import { chainParams, type ChainParams } from './params';
import { identity } from './mat4';
import type { Mat4 } from './mat4';

/**
 * The pen pose for joint angles q (eq 8, equivalently eqs 10-12):
 * ```
 * x   = a1 c1 + a2 c12 + a3 c123
 * y   = a1 s1 + a2 s12 + a3 s123
 * phi = theta1 + theta2 + theta3        (wrapped to (-pi, pi])
 * ```
 * with c12 = cos(theta1 + theta2) etc. x, y in cm, phi in radians. `chain` is `{ links, limits? }`
 * (limits are not used): `forward({ links: [10.5, 9.8, 1] }, [0, 0, 0])` is (21.3, 0, 0).
 * @throws InputError on a non-finite q or an invalid chain.
 */
export function forward(chain: Chain, q: JointVector): Pose {
  // Its own small record (no scratch array shared between calls).
  const out = eq8Into(chainParams(chain), q, [0, 0, 0]);
  return { x: out[0]!, y: out[1]!, phi: out[2]! };
}

/**
 * Eq 8 on a checked chain's link lengths `p` (kinematics-internal: forward, forwardInto and
 * ArmSolver.forwardInto): writes [x, y, phi] into `out`.
 * @throws InputError on a non-finite q.
 */
export function eq8Into<T extends Float64Array | number[]>(p: ChainParams, q: JointVector, out: T): T {
  checkJoints(q);
  const t1 = q[0],
    t12 = t1 + q[1],
    t123 = t12 + q[2];
  out[0] = p[0]! * Math.cos(t1) + p[1]! * Math.cos(t12) + p[2]! * Math.cos(t123);
  out[1] = p[0]! * Math.sin(t1) + p[1]! * Math.sin(t12) + p[2]! * Math.sin(t123);
  out[2] = wrapAngle(t123);
  return out;
}

/**
 * Allocation-free {@link forward}: writes [x (cm), y (cm), phi (rad, wrapped)] into `out` and
 * returns it. For hot loops (plots, samplers); same maths as eq 8.
 */
export function forwardInto<T extends Float64Array | number[]>(chain: Chain, q: JointVector, out: T): T {
  return eq8Into(chainParams(chain), q, out);
}

/** Writes the planar frame (rotation angle theta about z, origin (px, py)) as a column-major Mat4. */
function planar(m: Float64Array, c: number, s: number, px: number, py: number): Float64Array {
  m[0] = c;
  m[1] = s;
  m[4] = -s;
  m[5] = c;
  m[10] = 1;
  m[12] = px;
  m[13] = py;
  m[15] = 1;
  return m;
}

/**
 * Every frame of the chain as a 4x4 transform from the base, for the views to draw. Returns five
 * column-major {@link Mat4}s (three.js `Matrix4.elements` order):
 *
 * - `[0]` base: the identity;
 * - `[1]` 0T1 (eq 3): on joint 1's axis (the shoulder, at the origin), rotated by theta1;
 * - `[2]` 0T2 = 0T1 1T2 (eq 4): on joint 2's axis (the elbow, a1 along link 1), rotated theta1 + theta2;
 * - `[3]` 0T3 = 0T2 2T3 (eqs 5, 7): on joint 3's axis (the wrist), rotated theta1 + theta2 + theta3;
 * - `[4]` 0Ttool = 0T3 3Ttool (eqs 6, 8): the pen tip, a3 along link 3.
 *
 * So the origins (m[12], m[13]) of frames 1..4 are shoulder, elbow, wrist and pen, and frame 4
 * equals the product of the standard DH link transforms `dhTransform(a_i, 0, 0, theta_i)`, i = 1..3.
 */
export function forwardFrames(chain: Chain, q: JointVector): Mat4[] {
  const p = chainParams(chain);
  checkJoints(q);
  const a1 = p[0]!,
    a2 = p[1]!,
    a3 = p[2]!;
  const t1 = q[0],
    t12 = t1 + q[1],
    t123 = t12 + q[2];
  const s1 = Math.sin(t1),
    c1 = Math.cos(t1),
    s12 = Math.sin(t12),
    c12 = Math.cos(t12),
    s123 = Math.sin(t123),
    c123 = Math.cos(t123);
  const ex = a1 * c1,
    ey = a1 * s1;
  const wx = ex + a2 * c12,
    wy = ey + a2 * s12;
  return [
    identity(),
    planar(new Float64Array(16), c1, s1, 0, 0),
    planar(new Float64Array(16), c12, s12, ex, ey),
    planar(new Float64Array(16), c123, s123, wx, wy),
    planar(new Float64Array(16), c123, s123, wx + a3 * c123, wy + a3 * s123),
  ];
}
