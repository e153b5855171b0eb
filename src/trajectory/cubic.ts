import type { Trajectory1 } from './types';
import { finite, finiteOutput, optionalFinite, timeVector } from './validate';

export interface CubicOptions {
  /** Initial velocity in units per second (default 0). */
  readonly qd0?: number;
  /** Final velocity in units per second (default 0). */
  readonly qdf?: number;
}

/**
 * Cubic polynomial from q0 to qf over the sample times `t` (seconds, from 0 to tf = last sample).
 *
 * The third-order polynomial meeting four constraints, position and velocity at both ends (the
 * paper's "cubic trajectory", section 6; Spong, Hutchinson & Vidyasagar, Robot Modeling and Control,
 * ch. 5): with tau = t / tf, D = qf - q0, v0 = qd0 tf, vf = qdf tf,
 *
 *     q(tau) = q0 + v0 tau + (3 D - 2 v0 - vf) tau^2 + (-2 D + v0 + vf) tau^3
 *
 * and qd = dq/dtau / tf, qdd = d2q/dtau2 / tf^2 (per second, per second squared). Solving in
 * normalized time keeps the coefficients well scaled for any tf. The acceleration is not zero at the
 * ends (it jumps from and to 0 there: infinite jerk); use {@link quintic} when that matters.
 * The first and last samples are set to the boundary values exactly.
 *
 * @throws InputError for a bad time vector or non-finite boundary values.
 */
export function cubic(q0: number, qf: number, t: readonly number[], options: CubicOptions = {}): Trajectory1 {
  finite(q0, 'q0');
  finite(qf, 'qf');
  const tf = timeVector(t);
  const qd0 = optionalFinite(options.qd0, 'qd0', 0);
  const qdf = optionalFinite(options.qdf, 'qdf', 0);
  const D = qf - q0;
  const v0 = qd0 * tf;
  const vf = qdf * tf;
  const c2 = 3 * D - 2 * v0 - vf;
  const c3 = -2 * D + v0 + vf;
  const n = t.length;
  const q = new Array<number>(n);
  const qd = new Array<number>(n);
  const qdd = new Array<number>(n);
  for (let k = 0; k < n; k++) {
    const s = t[k]! / tf;
    q[k] = q0 + s * (v0 + s * (c2 + s * c3));
    qd[k] = (v0 + s * (2 * c2 + s * 3 * c3)) / tf;
    qdd[k] = (2 * c2 + s * 6 * c3) / (tf * tf);
  }
  q[0] = q0;
  qd[0] = qd0;
  q[n - 1] = qf;
  qd[n - 1] = qdf;
  finiteOutput('cubic', q, qd, qdd);
  return { t: [...t], q, qd, qdd, source: 'cubic' };
}
