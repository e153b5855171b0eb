/**
 * Time scaling: the shortest duration for a move that keeps every joint within its speed and
 * acceleration limits, all joints synchronised (they start and arrive together), sampled at the
 * fixed period the firmware streams at.
 */
import type { ArmModel, Pose } from '../arm/model';
import { ensureArm } from '../arm/validate';
import { ctraj, type CtrajOptions } from './ctraj';
import type { CartesianResult } from './follow';
import { jtraj } from './jtraj';
import { negligibleMove } from './lspb';
import { fixedRateDuration, time, timeVector } from './time';
import type { Profile, TrajectoryN } from './types';
import { positive, profile as checkProfile, vector } from './validate';

export interface JointLimits {
  /** Largest speed of each joint, rad/s (> 0), e.g. arm.maxSpeed. */
  readonly maxSpeed: readonly number[];
  /** Largest acceleration of each joint, rad/s^2 (> 0), e.g. arm.maxAccel. */
  readonly maxAccel: readonly number[];
}

export interface MinDurationOptions extends JointLimits {
  /** Default 'quintic' (as jtraj). */
  readonly profile?: Profile;
}

/**
 * Peak |sd| tf and peak |sdd| tf^2 of the rest-to-rest normalized profiles s: 0 -> 1 in tf:
 * cubic 3 tau^2 - 2 tau^3: 1.5 and 6 (at the ends); quintic 10 tau^3 - 15 tau^4 + 6 tau^5: 15/8 and
 * 10 / sqrt(3) (at tau = 1/2 -+ sqrt(3)/6). lspb is solved exactly instead (see {@link timing}).
 */
export const PROFILE_PEAKS: Readonly<Record<'cubic' | 'quintic', { speed: number; accel: number }>> = {
  cubic: { speed: 1.5, accel: 6 },
  quintic: { speed: 15 / 8, accel: 10 / Math.sqrt(3) },
};

/** The result of {@link timing}. */
export interface MoveTiming {
  /** The shortest duration in seconds (0 when no joint moves). */
  readonly tf: number;
  /** The joint whose limit sets tf, and which limit (null when nothing moves). */
  readonly limitedBy: { readonly joint: number; readonly limit: 'speed' | 'accel' } | null;
}

function checkLimits(q0: readonly number[], qf: readonly number[], o: JointLimits) {
  const a = vector(q0, 'q0');
  const b = vector(qf, 'qf', a.length);
  const v = vector(o?.maxSpeed, 'maxSpeed', a.length);
  const acc = vector(o?.maxAccel, 'maxAccel', a.length);
  v.forEach((x, j) => positive(x, `maxSpeed[${j}]`, 'rad/s'));
  acc.forEach((x, j) => positive(x, `maxAccel[${j}]`, 'rad/s^2'));
  return { a, b, v, acc };
}

/**
 * Every joint follows the same normalized profile s(t), q_j = q0_j + D_j s(t), so the joints move
 * in step (a straight line in joint space) and the limits become limits on s:
 *
 *     sd  <= vs = min_j maxSpeed_j / |D_j|,    sdd <= as = min_j maxAccel_j / |D_j|
 *
 * (joints with D_j = 0, or negligible, drop out, so a joint that does not move never divides by
 * zero). Then
 * - cubic / quintic: tf = max(kv / vs, sqrt(ka / as)) with the peaks kv, ka of {@link PROFILE_PEAKS};
 * - lspb: the time-optimal trapezoid for s, tf = 1 / vs + vs / as when it reaches vs
 *   (vs^2 <= as), else the triangle tf = 2 / sqrt(as).
 */
export function timing(
  q0: readonly number[],
  qf: readonly number[],
  options: MinDurationOptions,
): MoveTiming {
  const { a, b, v, acc } = checkLimits(q0, qf, options);
  const prof = checkProfile(options.profile, 'profile', 'quintic');
  let vs = Infinity,
    as = Infinity,
    jv = -1,
    ja = -1;
  for (let j = 0; j < a.length; j++) {
    const D = Math.abs(b[j]! - a[j]!);
    if (negligibleMove(a[j]!, b[j]!)) continue;
    if (v[j]! / D < vs) {
      vs = v[j]! / D;
      jv = j;
    }
    if (acc[j]! / D < as) {
      as = acc[j]! / D;
      ja = j;
    }
  }
  if (jv < 0) return { tf: 0, limitedBy: null };
  if (prof === 'lspb') {
    if (vs * vs <= as) return { tf: 1 / vs + vs / as, limitedBy: { joint: jv, limit: 'speed' } };
    return { tf: 2 / Math.sqrt(as), limitedBy: { joint: ja, limit: 'accel' } };
  }
  const k = PROFILE_PEAKS[prof];
  const tv = k.speed / vs;
  const ta = Math.sqrt(k.accel / as);
  return tv >= ta
    ? { tf: tv, limitedBy: { joint: jv, limit: 'speed' } }
    : { tf: ta, limitedBy: { joint: ja, limit: 'accel' } };
}

/** The cruise speed of s in the time-optimal lspb: vs, or sqrt(as) for the triangle. */
function lspbOptimalSpeed(a: readonly number[], b: readonly number[], o: JointLimits): number {
  let vs = Infinity,
    as = Infinity;
  for (let j = 0; j < a.length; j++) {
    if (negligibleMove(a[j]!, b[j]!)) continue;
    const D = Math.abs(b[j]! - a[j]!);
    vs = Math.min(vs, o.maxSpeed[j]! / D);
    as = Math.min(as, o.maxAccel[j]! / D);
  }
  return vs * vs <= as ? vs : Math.sqrt(as);
}

/**
 * The shortest duration (s) of a rest-to-rest move from q0 to qf with the given profile such that no
 * joint exceeds its speed or acceleration limit, all joints synchronised to the slowest (see
 * {@link timing} for the maths and which joint limits it). 0 when no joint moves.
 * @throws InputError for mismatched lengths, non-finite values or limits that are not positive.
 */
export function minDuration(
  q0: readonly number[],
  qf: readonly number[],
  options: MinDurationOptions,
): number {
  return timing(q0, qf, options).tf;
}

export interface ScaledOptions extends MinDurationOptions {
  /** Sample period in seconds (default 0.02, the firmware's streaming period). */
  readonly dt?: number;
}

/**
 * A joint-space move at the servos' limits, sampled at a fixed rate: tf = {@link minDuration}
 * rounded up to a whole number of periods (at least one, so a motionless move is two identical
 * samples), t = 0, dt, ..., tf exactly, then {@link jtraj}. Rounding tf up stretches the optimal
 * profile in time, scaling speeds by tmin / tf and accelerations by (tmin / tf)^2, so every sample
 * stays within the limits (for lspb the joints share one blend time, tb / tf as at the optimum).
 */
export function scaledJtraj(
  q0: readonly number[],
  qf: readonly number[],
  options: ScaledOptions,
): TrajectoryN {
  const dt = options.dt === undefined ? 0.02 : positive(options.dt, 'dt', 's');
  const { tf: tmin } = timing(q0, qf, options);
  const prof = checkProfile(options.profile, 'profile', 'quintic');
  const tf = fixedRateDuration(tmin, dt);
  const t = time(tf, dt);
  if (prof !== 'lspb' || tmin === 0) return jtraj(q0, qf, t, { profile: prof === 'lspb' ? 'quintic' : prof });
  // The optimal profile stretched in time by tf / tmin: the cruise speed of s scales by tmin / tf
  // (and its acceleration by (tmin / tf)^2), the blend keeps its share of the duration.
  const { a, b } = checkLimits(q0, qf, options);
  const Vopt = lspbOptimalSpeed(a, b, options);
  const Vs = (Vopt * tmin) / tf;
  return jtraj(a, b, t, { profile: 'lspb', V: a.map((x, j) => (b[j]! - x) * Vs) });
}

export interface ScaledCtrajOptions extends CtrajOptions {
  /** Sample period in seconds (default 0.02). */
  readonly dt?: number;
  /** Joint speed limits, rad/s (default arm.maxSpeed). */
  readonly maxSpeed?: readonly number[];
  /** Joint acceleration limits, rad/s^2 (default arm.maxAccel). */
  readonly maxAccel?: readonly number[];
}

/**
 * A Cartesian straight line ({@link ctraj}) at the joints' limits, sampled at a fixed rate.
 *
 * Along the line q(t) = Q(s(t / tf)) for a fixed profile shape s, so the joint velocities scale
 * exactly as 1 / tf and the accelerations as 1 / tf^2 (qd = Q' s' / tf, qdd = (Q'' s'^2 + Q' s'') / tf^2).
 * The line is therefore generated once at tf = 1 s on 1001 samples, its peaks |qd_j|, |qdd_j| are
 * measured, and
 *
 *     tf = max_j max(peak|qd_j| / maxSpeed_j, sqrt(peak|qdd_j| / maxAccel_j))      (seconds)
 *
 * rounded up to whole periods dt. The line is generated at that rate and checked: tf is stretched
 * by the excess while a sample exceeds a limit, and shrunk while the samples leave room, keeping
 * the shortest tf that passed (at most 12 generations). Singular samples (listed in `singularSamples`, e.g. a start at
 * full stretch, where the joint velocity steps and the acceleration is an impulse) are left out of
 * the acceleration check: no duration fixes those.
 *
 * Returns ctraj's result plus `tf`; a line that cannot be followed is returned as ctraj returns it.
 */
export function scaledCtraj(
  arm: ArmModel,
  pose0: Pose,
  pose1: Pose,
  options: ScaledCtrajOptions = {},
): CartesianResult & { readonly tf?: number } {
  ensureArm(arm);
  const dt = options.dt === undefined ? 0.02 : positive(options.dt, 'dt', 's');
  const vmax = vector(options.maxSpeed ?? arm.maxSpeed, 'maxSpeed', 3);
  const amax = vector(options.maxAccel ?? arm.maxAccel, 'maxAccel', 3);
  vmax.forEach((x, j) => positive(x, `maxSpeed[${j}]`, 'rad/s'));
  amax.forEach((x, j) => positive(x, `maxAccel[${j}]`, 'rad/s^2'));
  checkProfile(options.profile, 'profile', 'lspb');
  const probe = ctraj(arm, pose0, pose1, timeVector(1, 1001), options);
  if (!probe.ok) return probe;
  let tf = excessOf(probe, vmax, amax);
  // Generate at the rate, then correct: stretch while a sample exceeds a limit, shrink while the
  // sampled peaks leave room (the probes can overestimate a peak the 20 ms samples never reach,
  // e.g. the unbounded acceleration right after a start at a singular pose).
  tf = fixedRateDuration(tf, dt);
  let best: (CartesianResult & { ok: true }) | null = null;
  let bestTf = Infinity;
  for (let iter = 0; iter < 12; iter++) {
    const r = ctraj(arm, pose0, pose1, time(tf, dt), options);
    if (!r.ok) return r;
    const excess = excessOf(r, vmax, amax);
    // excess holds |qd| / max and sqrt(|qdd| / max): both scale as 1 / tf.
    if (excess <= 1 + 1e-9) {
      if (tf < bestTf) {
        best = r;
        bestTf = tf;
      }
      const next = fixedRateDuration(tf * excess, dt);
      if (next >= tf) break;
      tf = next;
    } else {
      const next = fixedRateDuration(tf * excess * 1.0001, dt);
      tf = best && next >= bestTf ? bestTf : Math.max(next, tf + dt);
      if (best && tf === bestTf) break;
    }
  }
  if (best) return { ...best, tf: bestTf };
  // Not converged (pathological): the last, slowest attempt.
  const r = ctraj(arm, pose0, pose1, time(tf, dt), options);
  return r.ok ? { ...r, tf } : r;
}

/** max over samples and joints of |qd| / maxSpeed and sqrt(|qdd| / maxAccel) (singular samples: qd only). */
function excessOf(
  r: CartesianResult & { ok: true },
  vmax: readonly number[],
  amax: readonly number[],
): number {
  let e = 0;
  const singular = new Set(r.singularSamples);
  r.traj.qd.forEach((row) => row.forEach((v, j) => (e = Math.max(e, Math.abs(v) / vmax[j]!))));
  r.traj.qdd.forEach((row, i) => {
    if (!singular.has(i)) row.forEach((v, j) => (e = Math.max(e, Math.sqrt(Math.abs(v) / amax[j]!))));
  });
  return e;
}
