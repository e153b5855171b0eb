/**
 * Forward kinematics of the 3R planar arm (paper section 3.ii, eqs 3-8).
 */
import type { ArmModel, JointVector, Pose } from '../arm/model';
import { ensureArm } from '../arm/validate';
import { checkJoints } from './check';
import { armParams } from './params';
import { identity } from './mat4';
import type { Mat4 } from './mat4';
import { sincos } from '../math/trig';
import { wrapNear } from '../math/angle';

/** sin, cos of theta1, theta1 + theta2, theta1 + theta2 + theta3 ({@link sincos} layout). */
const sc = new Float64Array(6);

/**
 * Writes sin and cos of theta1, theta1 + theta2 and theta1 + theta2 + theta3 to sc[0..5] and
 * returns theta1 + theta2 + theta3. One sincos call site in a loop rather than three calls: V8
 * then inlines sincos once, which leaves its inlining budget for the rest of the caller (with
 * three copies the third was not inlined).
 */
function chainSincos(q: JointVector): number {
  let t = 0;
  for (let j = 0; j < 3; j++) {
    t = j === 0 ? q[0] : t + q[j]!;
    sincos(t, sc, 2 * j);
  }
  return t;
}

/**
 * The pen pose for joint angles q (eq 8, equivalently eqs 10-12):
 * ```
 * x   = a1 c1 + a2 c12 + a3 c123
 * y   = a1 s1 + a2 s12 + a3 s123
 * phi = theta1 + theta2 + theta3        (wrapped to (-pi, pi])
 * ```
 * with c12 = cos(theta1 + theta2) etc. x, y in cm, phi in radians. The sines and cosines are
 * {@link sincos}'s (within 1.6e-16 of the exact values, like Math.sin / Math.cos, and cheaper).
 */
export function forward(arm: ArmModel, q: JointVector): Pose {
  const p = armParams(arm);
  checkJoints(q);
  const t123 = chainSincos(q);
  return {
    x: p[0]! * sc[1]! + p[1]! * sc[3]! + p[2]! * sc[5]!,
    y: p[0]! * sc[0]! + p[1]! * sc[2]! + p[2]! * sc[4]!,
    phi: wrapNear(t123),
  };
}

/**
 * Allocation-free {@link forward}: writes [x (cm), y (cm), phi (rad, wrapped)] into `out` and
 * returns it. For hot loops (plots, samplers); same maths as eq 8.
 */
export function forwardInto<T extends Float64Array | number[]>(arm: ArmModel, q: JointVector, out: T): T {
  const p = armParams(arm);
  checkJoints(q);
  const t123 = chainSincos(q);
  out[0] = p[0]! * sc[1]! + p[1]! * sc[3]! + p[2]! * sc[5]!;
  out[1] = p[0]! * sc[0]! + p[1]! * sc[2]! + p[2]! * sc[4]!;
  out[2] = wrapNear(t123);
  return out;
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
export function forwardFrames(arm: ArmModel, q: JointVector): Mat4[] {
  ensureArm(arm);
  checkJoints(q);
  const [a1, a2, a3] = arm.links;
  chainSincos(q);
  const s1 = sc[0]!,
    c1 = sc[1]!,
    s12 = sc[2]!,
    c12 = sc[3]!,
    s123 = sc[4]!,
    c123 = sc[5]!;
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
