import type { Trajectory1 } from './types';
import { finite, finiteOutput, optionalFinite, timeVector } from './validate';

export interface QuinticOptions {
  /** Initial velocity in units per second (default 0). */
  readonly qd0?: number;
  /** Final velocity in units per second (default 0). */
  readonly qdf?: number;
  /** Initial acceleration in units per second squared (default 0; the toolbox fixes it at 0). */
  readonly qdd0?: number;
  /** Final acceleration in units per second squared (default 0; the toolbox fixes it at 0). */
  readonly qddf?: number;
}

/**
 * Quintic polynomial from q0 to qf over the sample times `t` (seconds, from 0 to tf = last sample).
 *
 * The fifth-order polynomial meeting six constraints, position, velocity and acceleration at both
 * ends (the paper's eq. for q(t) = a0 + a1 t + ... + a5 t^5, section 6, Figs 6-7; Corke, Robotics,
 * Vision & Control in Python, 3e, ch. 3). Solved in normalized time tau = t / tf, with D = qf - q0,
 * v0 = qd0 tf, vf = qdf tf, a0 = qdd0 tf^2, af = qddf tf^2:
 *
 *     q(tau) = q0 + v0 tau + a0/2 tau^2 + c3 tau^3 + c4 tau^4 + c5 tau^5
 *     c3 =  10 D - 6 v0 - 4 vf - (3 a0 - af) / 2
 *     c4 = -15 D + 8 v0 + 7 vf + (3 a0 - 2 af) / 2
 *     c5 =   6 D - 3 v0 - 3 vf - (a0 - af) / 2
 *
 * qd = dq/dtau / tf (per second), qdd = d2q/dtau2 / tf^2 (per second squared). With qdd0 = qddf = 0
 * (the default) this is the Robotics Toolbox's `quintic(q0, qf, t, qd0, qdf)` and matches it to
 * 1e-12 (fixture test). The first and last samples are set to the boundary values exactly.
 *
 * @throws InputError for a bad time vector or non-finite boundary values.
 */
export function quintic(
  q0: number,
  qf: number,
  t: readonly number[],
  options: QuinticOptions = {},
): Trajectory1 {
  finite(q0, 'q0');
  finite(qf, 'qf');
  const tf = timeVector(t);
  const qd0 = optionalFinite(options.qd0, 'qd0', 0);
  const qdf = optionalFinite(options.qdf, 'qdf', 0);
  const qdd0 = optionalFinite(options.qdd0, 'qdd0', 0);
  const qddf = optionalFinite(options.qddf, 'qddf', 0);
  const c = quinticCoefficients(q0, qf, tf, qd0, qdf, qdd0, qddf);
  const n = t.length;
  const q = new Array<number>(n);
  const qd = new Array<number>(n);
  const qdd = new Array<number>(n);
  for (let k = 0; k < n; k++) {
    const s = t[k]! / tf;
    q[k] = evalQuintic(c, s);
    qd[k] = evalQuinticD(c, s) / tf;
    qdd[k] = evalQuinticDD(c, s) / (tf * tf);
  }
  q[0] = q0;
  qd[0] = qd0;
  qdd[0] = qdd0;
  q[n - 1] = qf;
  qd[n - 1] = qdf;
  qdd[n - 1] = qddf;
  finiteOutput('quintic', q, qd, qdd);
  return { t: [...t], q, qd, qdd, source: 'quintic' };
}

/** Coefficients [c0..c5] in normalized time tau = t / tf (see {@link quintic}). @internal */
export function quinticCoefficients(
  q0: number,
  qf: number,
  tf: number,
  qd0: number,
  qdf: number,
  qdd0: number,
  qddf: number,
): [number, number, number, number, number, number] {
  const D = qf - q0;
  const v0 = qd0 * tf;
  const vf = qdf * tf;
  const a0 = qdd0 * tf * tf;
  const af = qddf * tf * tf;
  return [
    q0,
    v0,
    a0 / 2,
    10 * D - 6 * v0 - 4 * vf - (3 * a0 - af) / 2,
    -15 * D + 8 * v0 + 7 * vf + (3 * a0 - 2 * af) / 2,
    6 * D - 3 * v0 - 3 * vf - (a0 - af) / 2,
  ];
}

/** @internal */
export function evalQuintic(c: readonly number[], s: number): number {
  return c[0]! + s * (c[1]! + s * (c[2]! + s * (c[3]! + s * (c[4]! + s * c[5]!))));
}
/** @internal d/dtau */
export function evalQuinticD(c: readonly number[], s: number): number {
  return c[1]! + s * (2 * c[2]! + s * (3 * c[3]! + s * (4 * c[4]! + s * 5 * c[5]!)));
}
/** @internal d2/dtau2 */
export function evalQuinticDD(c: readonly number[], s: number): number {
  return 2 * c[2]! + s * (6 * c[3]! + s * (12 * c[4]! + s * 20 * c[5]!));
}
