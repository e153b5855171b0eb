import { InputError } from '../errors';
import type { Phase, Trajectory1 } from './types';
import { finite, finiteOutput, positive, timeVector } from './validate';

export interface LspbOptions {
  /**
   * Cruise velocity of the linear segment, per second. Used as |V| sign(qf - q0), so its sign does
   * not matter; it must lie in [|qf - q0| / tf, 2 |qf - q0| / tf]. Default 1.5 (qf - q0) / tf, as
   * the Robotics Toolbox.
   */
  readonly V?: number;
}

/**
 * A move of at most 1e-12 times max(1, |q0|, |qf|) (1e-12 rad for joint angles) counts as
 * motionless: lspb holds q0 and ends at qf, and time scaling ignores the joint. @internal
 */
export function negligibleMove(q0: number, qf: number): boolean {
  return Math.abs(qf - q0) <= 1e-12 * Math.max(1, Math.abs(q0), Math.abs(qf));
}

/** The parameters of one trapezoidal (LSPB) profile. */
export interface LspbProfile {
  readonly q0: number;
  readonly qf: number;
  /** Duration in seconds. */
  readonly tf: number;
  /** Signed cruise velocity, per second (0 for a motionless profile). */
  readonly V: number;
  /** Blend duration in seconds, 0 <= tb <= tf / 2. */
  readonly tb: number;
  /** Signed blend acceleration V / tb, per second squared (0 when tb = 0 or motionless). */
  readonly a: number;
}

/**
 * The allowed range of the cruise speed |V| for a move of `distance` in `tf` seconds:
 * [|D| / tf, 2 |D| / tf]. At the lower bound the blends vanish (constant velocity, the speed steps
 * at both ends); at the upper bound the cruise vanishes (a triangle).
 */
export function lspbSpeedRange(distance: number, tf: number): { min: number; max: number } {
  finite(distance, 'distance');
  positive(tf, 'tf', 's');
  const d = Math.abs(distance);
  return { min: d / tf, max: (2 * d) / tf };
}

/**
 * Solves a trapezoidal profile: the blend time tb = (q0 - qf + V tf) / V = tf - D / V and the
 * blend acceleration a = V / tb (Corke, RVC 3e, ch. 3; the toolbox's `trapezoidal_func`).
 * V within 1e-9 (relative) of a bound counts as that bound, so tf = 50, D = 1, V = 0.02 is the
 * zero-blend profile, which the toolbox divides by zero on; here it is exact.
 *
 * @throws InputError if V is outside [|D| / tf, 2 |D| / tf], with the range in the message.
 */
export function lspbProfile(q0: number, qf: number, tf: number, V?: number): LspbProfile {
  finite(q0, 'q0');
  finite(qf, 'qf');
  const D = qf - q0;
  if (!Number.isFinite(D)) throw new InputError('qf - q0 overflows: the positions are too large', 'qf');
  if (negligibleMove(q0, qf)) {
    return { q0, qf, tf, V: 0, tb: 0, a: 0 };
  }
  const sign = Math.sign(D);
  const { min, max } = lspbSpeedRange(D, tf);
  let speed: number;
  if (V === undefined) {
    speed = 1.5 * min;
  } else {
    finite(V, 'V', 'a finite velocity per second');
    speed = Math.abs(V);
    const tol = 1e-9 * max;
    if (speed < min - tol || speed > max + tol) {
      throw new InputError(
        `V must lie in [${fmt(min)}, ${fmt(max)}] per second for a move of ${fmt(Math.abs(D))} in ${fmt(tf)} s ` +
          `(from |qf - q0| / tf, constant velocity, to 2 |qf - q0| / tf, a triangle), got ${V}` +
          (speed < min ? ': too slow to arrive in time' : ': the blends would overlap'),
        'V',
      );
    }
    speed = Math.min(max, Math.max(min, speed));
  }
  const v = sign * speed;
  // The toolbox's expression, so that a sample on a phase boundary falls in the same phase.
  let tb = (q0 - qf + v * tf) / v;
  if (tb <= 1e-12 * tf) tb = 0;
  if (tb >= tf / 2 - 1e-12 * tf) tb = tf / 2;
  return { q0, qf, tf, V: v, tb, a: tb === 0 ? 0 : v / tb };
}

/**
 * Evaluates a trapezoidal profile at time t (0 <= t <= tf) into out[0..2] = (q, qd, qdd):
 *
 *     q = q0 + a/2 t^2                       0 <= t <= tb          (accel)
 *     q = (qf + q0 - V tf)/2 + V t           tb < t <= tf - tb     (cruise)
 *     q = qf - a/2 (tf - t)^2                tf - tb < t <= tf     (decel)
 *
 * which is the paper's LSPB (section 6) and the toolbox's piecewise definition; the decel branch is
 * written in (tf - t) so that q(tf) = qf without cancellation. With tb = 0 the velocity is V for
 * 0 < t < tf and 0 at both ends, and the acceleration (an impulse at the ends) is reported as 0.
 * @internal
 */
export function evalLspb(p: LspbProfile, t: number, out: number[], offset = 0): void {
  const { q0, qf, tf, V, tb, a } = p;
  if (V === 0) {
    out[offset] = t >= tf ? qf : q0;
    out[offset + 1] = 0;
    out[offset + 2] = 0;
  } else if (t <= 0) {
    out[offset] = q0;
    out[offset + 1] = 0;
    out[offset + 2] = a;
  } else if (t >= tf) {
    out[offset] = qf;
    out[offset + 1] = 0;
    out[offset + 2] = -a;
  } else if (t <= tb) {
    out[offset] = q0 + (a / 2) * t * t;
    out[offset + 1] = a * t;
    out[offset + 2] = a;
  } else if (t <= tf - tb) {
    out[offset] = (qf + q0 - V * tf) / 2 + V * t;
    out[offset + 1] = V;
    out[offset + 2] = 0;
  } else {
    const r = tf - t;
    out[offset] = qf - (a / 2) * r * r;
    out[offset + 1] = a * r;
    out[offset + 2] = -a;
  }
}

/** The accel / cruise / decel phases of a profile, leaving out those of zero length. @internal */
export function lspbPhases(p: LspbProfile, joint?: number): Phase[] {
  if (p.V === 0) return [];
  const j = joint === undefined ? {} : { joint };
  const out: Phase[] = [];
  if (p.tb > 0) out.push({ name: 'accel', t0: 0, t1: p.tb, ...j });
  if (p.tf - 2 * p.tb > 0) out.push({ name: 'cruise', t0: p.tb, t1: p.tf - p.tb, ...j });
  if (p.tb > 0) out.push({ name: 'decel', t0: p.tf - p.tb, t1: p.tf, ...j });
  return out;
}

/**
 * Linear segment with parabolic blends (LSPB, the trapezoidal velocity profile) from q0 to qf over
 * the sample times `t` (seconds from 0; tf = last sample): accelerate at a constant a for tb
 * seconds, cruise at V, decelerate at -a for the last tb seconds (see {@link evalLspb} for the
 * formulas, {@link lspbProfile} for tb and a). Rest to rest. Matches the Robotics Toolbox's
 * `trapezoidal(q0, qf, t, V)` to 1e-12 (fixture test), including its default V = 1.5 (qf - q0) / tf
 * and its use of |V| sign(qf - q0), but also works where the toolbox fails: V at the lower bound
 * (zero blend). q0 = qf is motionless and accepts any V (as the toolbox: |V| sign(0) = 0); so is a
 * move of at most 1e-12 max(1, |q0|, |qf|) (its only change is the last sample, which is qf).
 *
 * The result carries `phases` (accel / cruise / decel), `blendTime` (tb) and the signed `V` used.
 *
 * @throws InputError for a bad time vector, non-finite values, or V outside [|D| / tf, 2 |D| / tf].
 */
export function lspb(q0: number, qf: number, t: readonly number[], options: LspbOptions = {}): Trajectory1 {
  const tf = timeVector(t);
  const p = lspbProfile(q0, qf, tf, options.V);
  const n = t.length;
  const q = new Array<number>(n);
  const qd = new Array<number>(n);
  const qdd = new Array<number>(n);
  const out = [0, 0, 0];
  for (let k = 0; k < n; k++) {
    evalLspb(p, t[k]!, out);
    q[k] = out[0]!;
    qd[k] = out[1]!;
    qdd[k] = out[2]!;
  }
  finiteOutput('lspb', q, qd, qdd);
  return { t: [...t], q, qd, qdd, source: 'lspb', phases: lspbPhases(p), blendTime: p.tb, V: p.V };
}

/** The toolbox's name for {@link lspb}. */
export const trapezoidal = lspb;

function fmt(x: number): string {
  return Number(x.toPrecision(6)).toString();
}
