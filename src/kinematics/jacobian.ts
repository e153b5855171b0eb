/**
 * Velocity kinematics: the Jacobian of (x, y, phi) with respect to (theta1, theta2, theta3).
 */
import type { Chain, JointVector } from '../arm/model';
import { InputError, describeValue } from '../errors';
import { checkJoints } from './check';
import { SINGULAR_TOL } from './branches';
import { chainParams } from './params';
import { ensureChain } from '../arm/validate';

/**
 * The 3x3 Jacobian J = d(x, y, phi) / d(theta1, theta2, theta3) of eqs 10-12, rows (x, y, phi),
 * columns joints 1..3; x, y rows in cm/rad:
 * ```
 * | -(a1 s1 + a2 s12 + a3 s123)   -(a2 s12 + a3 s123)   -a3 s123 |
 * |   a1 c1 + a2 c12 + a3 c123      a2 c12 + a3 c123      a3 c123 |
 * |              1                          1                 1    |
 * ```
 */
export function jacobian(chain: Chain, q: JointVector): number[][] {
  const p = chainParams(chain);
  checkJoints(q);
  const a1 = p[0]!,
    a2 = p[1]!,
    a3 = p[2]!;
  const t1 = q[0],
    t12 = t1 + q[1],
    t123 = t12 + q[2];
  const x3 = a3 * Math.cos(t123),
    y3 = a3 * Math.sin(t123);
  const x2 = a2 * Math.cos(t12) + x3,
    y2 = a2 * Math.sin(t12) + y3;
  const x1 = a1 * Math.cos(t1) + x2,
    y1 = a1 * Math.sin(t1) + y2;
  return [
    [-y1, -y2, -y3],
    [x1, x2, x3],
    [1, 1, 1],
  ];
}

/**
 * Yoshikawa's manipulability |det J|. For this arm det J = a1 a2 sin(theta2) (cm^2): zero when
 * the arm is stretched (theta2 = 0) or folded (theta2 = +-pi), largest at theta2 = +-pi/2.
 */
export function manipulability(chain: Chain, q: JointVector): number {
  const p = chainParams(chain);
  checkJoints(q);
  return Math.abs(p[0]! * p[1]! * Math.sin(q[1]));
}

/**
 * True when the arm is at (or within `tol` of) a singularity: |sin theta2| <= tol (default
 * {@link SINGULAR_TOL}, the threshold inverse() uses), i.e. stretched or folded, where the two elbow
 * branches meet and the Jacobian loses rank.
 */
export function isSingular(chain: Chain, q: JointVector, tol: number = SINGULAR_TOL): boolean {
  ensureChain(chain);
  checkJoints(q);
  if (!(Number.isFinite(tol) && tol >= 0)) {
    throw new InputError(
      `tol must be a finite number >= 0 (|sin theta2| threshold), got ${describeValue(tol)}`,
      'tol',
    );
  }
  return Math.abs(Math.sin(q[1])) <= tol;
}
