/**
 * Time scaling: the shortest duration for a move that keeps every joint within its speed and
 * acceleration limits, all joints synchronised (they start and arrive together), sampled at the
 * fixed period the firmware streams at.
 */
import type { ArmModel, Pose } from '../arm/model';
import { InputError } from '../errors';
import { ensureArm } from '../arm/validate';
import { ctraj, linePath, type CtrajOptions } from './ctraj';
import { followPath, type CartesianResult, type FollowOptions } from './follow';
import { sampleTiming, timeAlongLine } from './path-timing';
import { jtraj } from './jtraj';
import { negligibleMove } from './lspb';
import { checkPeriod, longestSampled } from './bounds';
import {
  checkTrajectory,
  type Feasibility,
  type FeasibilityOptions,
  type JointBounds,
  type Violation,
} from './feasibility';
import { fixedRateDuration, time, timeVector } from './time';
import { PROFILE_TABLE, checkProfile } from './profiles';
import { evalScurve, scurveFixed, scurveOptimal, type ScurveProfile } from './scurve';
import type { Profile, TrajectoryN } from './types';
import { positive, vector } from './validate';
import { jointRows } from './rows';

export interface JointLimits {
  /** Largest speed of each joint, rad/s (> 0), e.g. arm.maxSpeed. */
  readonly maxSpeed: readonly number[];
  /** Largest acceleration of each joint, rad/s^2 (> 0), e.g. arm.maxAccel. */
  readonly maxAccel: readonly number[];
  /** Largest jerk of each joint, rad/s^3 (> 0), e.g. arm.maxJerk: needed by the 'jerk' profile only. */
  readonly maxJerk?: readonly number[];
}

export interface MinDurationOptions extends JointLimits {
  /** Default 'quintic' (as jtraj). */
  readonly profile?: Profile;
  /**
   * Start and end joint velocities, rad/s (each within maxSpeed; default zeros). Only profiles
   * whose table entry lists them in `timedAccepts` take them (the jerk-limited one).
   */
  readonly qd0?: readonly number[];
  readonly qdf?: readonly number[];
}

/** The result of {@link timing}. */
export interface MoveTiming {
  /** The shortest duration in seconds (0 when no joint moves). */
  readonly tf: number;
  /** The joint whose limit sets tf, and which limit (null when nothing moves). */
  readonly limitedBy: { readonly joint: number; readonly limit: 'speed' | 'accel' | 'jerk' } | null;
}

function checkLimits(q0: readonly number[], qf: readonly number[], o: JointLimits) {
  const a = vector(q0, 'q0');
  const b = vector(qf, 'qf', a.length);
  const v = vector(o?.maxSpeed, 'maxSpeed', a.length);
  const acc = vector(o?.maxAccel, 'maxAccel', a.length);
  v.forEach((x, j) => positive(x, `maxSpeed[${j}]`, 'rad/s'));
  acc.forEach((x, j) => positive(x, `maxAccel[${j}]`, 'rad/s^2'));
  a.forEach((x, j) => {
    if (!Number.isFinite(b[j]! - x))
      throw new InputError(`qf[${j}] - q0[${j}] overflows: the joint values are too large`, 'qf');
  });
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
  const entry = PROFILE_TABLE[prof];
  boundarySpeeds(options, prof, a.length);
  let r: MoveTiming;
  switch (prof) {
    case 'jerk':
      r = jerkTiming(jerkProfiles(a, b, options));
      break;
    case 'cubic':
    case 'quintic':
    case 'lspb': {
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
      if (entry.timing.kind === 'exact') {
        // lspb: the time-optimal trapezoid of s.
        r =
          vs * vs <= as
            ? { tf: 1 / vs + vs / as, limitedBy: { joint: jv, limit: 'speed' } }
            : { tf: 2 / Math.sqrt(as), limitedBy: { joint: ja, limit: 'accel' } };
      } else {
        const k = entry.timing;
        const tv = k.speed / vs;
        const ta = Math.sqrt(k.accel / as);
        r =
          tv >= ta
            ? { tf: tv, limitedBy: { joint: jv, limit: 'speed' } }
            : { tf: ta, limitedBy: { joint: ja, limit: 'accel' } };
      }
      break;
    }
    default: {
      const never: never = prof;
      throw new InputError(`unknown profile ${String(never)}`, 'profile');
    }
  }
  if (!Number.isFinite(r.tf))
    throw new InputError('the move is too long to time: its duration overflows', 'qf');
  return r;
}

/** qd0 / qdf checked: refused for a profile that does not take them, each within maxSpeed. */
function boundarySpeeds(o: MinDurationOptions, prof: Profile, nj: number) {
  const takes: readonly string[] = PROFILE_TABLE[prof].timedAccepts;
  const out: number[][] = [];
  for (const name of ['qd0', 'qdf'] as const) {
    const x = o[name];
    if (x === undefined) {
      out.push(new Array<number>(nj).fill(0));
      continue;
    }
    if (!takes.includes(name))
      throw new InputError(
        `${name} cannot be given to a '${prof}' move timed to the limits (it is rest to rest); the jerk-limited profile takes it`,
        name,
      );
    const w = vector(x, name, nj);
    w.forEach((y, j) => {
      if (Math.abs(y) > o.maxSpeed[j]!)
        throw new InputError(
          `${name}[${j}] must lie within the joint's speed limit ±${o.maxSpeed[j]} rad/s, got ${y}`,
          `${name}[${j}]`,
        );
    });
    out.push(w);
  }
  return { qd0: out[0]!, qdf: out[1]! };
}

/** Each joint's own time-optimal jerk-limited profile (scurve.ts). */
function jerkProfiles(a: readonly number[], b: readonly number[], o: MinDurationOptions): ScurveProfile[] {
  const jm = vector(o.maxJerk, 'maxJerk', a.length);
  jm.forEach((x, j) => positive(x, `maxJerk[${j}]`, 'rad/s^3'));
  const { qd0, qdf } = boundarySpeeds(o, 'jerk', a.length);
  return a.map((x, j) => {
    const moving = !negligibleMove(x, b[j]!) || qd0[j] !== 0 || qdf[j] !== 0;
    return scurveOptimal(x, moving ? b[j]! - x : 0, qd0[j]!, qdf[j]!, {
      V: o.maxSpeed[j]!,
      A: o.maxAccel[j]!,
      J: jm[j]!,
    });
  });
}

/**
 * The synchronised shortest duration: the slowest joint's own shortest (every other joint can take
 * longer, see {@link scaledJtraj}), with the limit that binds it: speed if it cruises at its
 * limit, else acceleration if it reaches it, else jerk.
 */
function jerkTiming(ps: readonly ScurveProfile[]): MoveTiming {
  let jmax = -1,
    tf = 0;
  ps.forEach((p, j) => {
    if (p.tf > tf) {
      tf = p.tf;
      jmax = j;
    }
  });
  if (jmax < 0) return { tf: 0, limitedBy: null };
  const p = ps[jmax]!;
  const cruises = p.phases.some((ph, i) => ph.j === 0 && Math.abs(p.starts[4 * i + 3]!) === 0);
  const atAccel = p.phases.some((ph, i) => ph.j === 0 && Math.abs(p.starts[4 * i + 3]!) > 0);
  return { tf, limitedBy: { joint: jmax, limit: cruises ? 'speed' : atAccel ? 'accel' : 'jerk' } };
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
  const dt = options.dt === undefined ? 0.02 : checkPeriod(options.dt, 'dt');
  const { tf: tmin } = timing(q0, qf, options);
  const prof = checkProfile(options.profile, 'profile', 'quintic');
  const tf = fixedRateDuration(tmin, dt);
  const t = time(tf, dt);
  if (prof === 'jerk') return scaledJerk(q0, qf, t, tf, options);
  if (prof !== 'lspb' || tmin === 0) return jtraj(q0, qf, t, { profile: prof === 'lspb' ? 'quintic' : prof });
  // The optimal profile stretched in time by tf / tmin: the cruise speed of s scales by tmin / tf
  // (and its acceleration by (tmin / tf)^2), the blend keeps its share of the duration.
  const { a, b } = checkLimits(q0, qf, options);
  const Vopt = lspbOptimalSpeed(a, b, options);
  const Vs = (Vopt * tmin) / tf;
  return jtraj(a, b, t, { profile: 'lspb', V: a.map((x, j) => (b[j]! - x) * Vs) });
}

/**
 * The jerk-limited move over t (tf at least every joint's shortest): each joint re-solved to take
 * exactly tf (its peak speed lowered, its cruise lengthened; scurveFixed), so all arrive together.
 */
function scaledJerk(
  q0: readonly number[],
  qf: readonly number[],
  t: readonly number[],
  tf: number,
  o: MinDurationOptions,
): TrajectoryN {
  const { a, b } = checkLimits(q0, qf, o);
  const jm = vector(o.maxJerk, 'maxJerk', a.length);
  const { qd0, qdf } = boundarySpeeds(o, 'jerk', a.length);
  const ps = a.map((x, j) => {
    const moving = !negligibleMove(x, b[j]!) || qd0[j] !== 0 || qdf[j] !== 0;
    const p = scurveFixed(
      x,
      moving ? b[j]! - x : 0,
      qd0[j]!,
      qdf[j]!,
      { V: o.maxSpeed[j]!, A: o.maxAccel[j]!, J: jm[j]! },
      tf,
    );
    if (!p)
      throw new InputError(
        `joint ${j} cannot arrive with the others in ${tf} s with these start and end velocities: give it other velocities`,
        `qdf[${j}]`,
      );
    return p;
  });
  const n = t.length,
    nj = a.length;
  const q: number[][] = new Array(n),
    qd: number[][] = new Array(n),
    qdd: number[][] = new Array(n);
  // A joint that needs less than tf is motionless after its own end (its profile is then qf).
  jointRows(n, nj, (k, j, out) => evalScurve(ps[j]!, k === n - 1 ? Infinity : t[k]!, out), q, qd, qdd);
  return { t: [...t], q, qd, qdd, source: 'jtraj' };
}

export interface StretchOptions extends FeasibilityOptions {
  /** Sample period, s: every duration tried is a whole number of periods (default 0.02). */
  readonly dt?: number;
  /** Most plans generated (default 16). */
  readonly maxTries?: number;
  /**
   * The longest duration to try, s (default and at most the longest the period samples,
   * MAX_SAMPLES - 1 periods: 1200 s at 20 ms); rounded down to whole periods. The page passes its
   * 300 s per move, or less where a fixed cruise speed allows no longer.
   */
  readonly maxDuration?: number;
}

/** What {@link stretchToFit} returns: the shortest plan found that fits, or why none does. */
export type Stretched<P> =
  | {
      readonly ok: true;
      readonly plan: P;
      readonly duration: number;
      readonly check: Feasibility & { ok: true };
    }
  | {
      readonly ok: false;
      readonly reason: string;
      readonly violation?: Violation;
      /**
       * Whether the longest duration allowed (`maxDuration`) was planned and failed: then no
       * duration up to it fits. False when the search stopped earlier (a plan that cannot be made
       * at a longer duration, a problem no duration fixes, or `maxTries` used up).
       */
      readonly atLongest: boolean;
    };

/**
 * Stretch to fit: the shortest duration, a whole number of periods dt, at which the plan made by
 * `generate(T)` passes {@link checkTrajectory} against `bounds`, and that plan.
 *
 * Uniform time scaling by k divides speeds by k and accelerations by k^2, so a plan that needs
 * k_max (the check's shortest / T) fits at k_max T exactly; that is the first guess. A plan whose
 * shape changes with T (a Cartesian line leaving a singular pose, where the first step's change of
 * speed shrinks only as 1 / T at a fixed period) needs less than predicted: the excess is modelled
 * as e(T) ~ T^-p, p fitted from the last two tries (1 for uniform scaling, at least 1/4), and T
 * grows to where e = 1. A plan that fits with room to spare is shortened the same way, never below
 * a duration that failed. At most `maxTries` plans; never longer than `maxDuration`.
 *
 * `generate` returns the plan ({ traj } at least) or a string saying why it cannot be planned at T.
 */
export function stretchToFit<P extends { readonly traj: Pick<TrajectoryN, 't' | 'q' | 'qd' | 'qdd'> }>(
  generate: (T: number) => P | string,
  bounds: JointBounds,
  T0: number,
  options: StretchOptions = {},
): Stretched<P> {
  const dt = options.dt === undefined ? 0.02 : checkPeriod(options.dt, 'dt');
  const tries = options.maxTries ?? 16;
  const sampled = longestSampled(dt);
  const cap =
    options.maxDuration === undefined
      ? sampled
      : Math.min(sampled, positive(options.maxDuration, 'maxDuration', 's'));
  // The longest whole number of periods within the cap (at least one period).
  const longest = Math.max(1, Math.floor(cap / dt + 1e-9)) * dt;
  const round = (T: number) => Math.min(fixedRateDuration(Math.max(T, dt), dt), longest);
  let T = round(T0);
  let best: { plan: P; T: number; check: Feasibility & { ok: true } } | null = null;
  let failT = 0; // the longest duration known to fail
  let last: Violation | null = null;
  let prev: { T: number; e: number } | null = null;
  for (let i = 0; i < tries; i++) {
    const plan = generate(T);
    if (typeof plan === 'string') return { ok: false, reason: plan, atLongest: false };
    const c = checkTrajectory(bounds, plan.traj, options);
    if (!c.ok && c.shortest === null) return { ok: false, reason: c.message, violation: c, atLongest: false };
    const e = c.ok ? c.usage : c.shortest! / T;
    if (c.ok) {
      if (!best || T < best.T) best = { plan, T, check: c };
    } else {
      failT = Math.max(failT, T);
      last = c;
    }
    // e(T) ~ T^-p: p from the last two tries (uniform scaling: p = 1).
    let p = 1;
    if (prev && prev.T !== T && prev.e > 0 && e > 0) {
      p = Math.log(prev.e / e) / Math.log(T / prev.T);
      if (!Number.isFinite(p)) p = 1;
      p = Math.min(1, Math.max(0.25, p));
    }
    prev = { T, e };
    let next = round(T * Math.pow(Math.max(e, 1e-6), 1 / p) * (c.ok ? 1 : 1 + 1e-6));
    if (!c.ok && next <= T) next = round(T + dt);
    if (c.ok && (next >= T || next <= failT)) break; // no shorter duration left to try
    if (best && next >= best.T) break;
    if (!c.ok && T >= longest) break;
    T = next;
  }
  if (best) return { ok: true, plan: best.plan, duration: best.T, check: best.check };
  return {
    ok: false,
    reason: last ? last.message : 'no duration up to the maximum fits',
    ...(last ? { violation: last } : {}),
    atLongest: failT >= longest,
  };
}

export interface ScaledCtrajOptions extends CtrajOptions {
  /** Sample period in seconds (default 0.02). */
  readonly dt?: number;
  /** Joint speed limits, rad/s (default arm.maxSpeed). */
  readonly maxSpeed?: readonly number[];
  /** Joint acceleration limits, rad/s^2 (default arm.maxAccel). */
  readonly maxAccel?: readonly number[];
  /** The longest duration to plan, s (default: MAX_SAMPLES - 1 periods, 1200 s at 20 ms). */
  readonly maxDuration?: number;
}

/** |sin θ2| below which a line's first or last pose counts as near a singular pose (θ2 within 5.7° of 0 or 180°). */
export const NEAR_SINGULAR_SIN = 0.1;

/**
 * A Cartesian straight line ({@link ctraj}) at the joints' limits, sampled at a fixed rate.
 *
 * Along the line q(t) = Q(s(t / tf)) for a fixed profile shape s, so the joint velocities scale
 * exactly as 1 / tf and the accelerations as 1 / tf^2 (qd = Q' s' / tf, qdd = (Q'' s'^2 + Q' s'') / tf^2).
 * The line is therefore generated once at tf = 1 s on 1001 samples, its peaks measured, and
 *
 *     tf = max_j max(peak|qd_j| / maxSpeed_j, sqrt(peak|qdd_j| / maxAccel_j))      (seconds)
 *
 * is the first guess; {@link stretchToFit} then finds the shortest whole number of periods at which
 * every sample passes {@link checkTrajectory}: ranges, speeds, accelerations, and the steps and
 * changes of speed between samples.
 *
 * Near a singular pose. At full stretch (home) or fully folded the joint rates of a line grow
 * without bound (theta2 ~ sqrt(s) as the wrist leaves the boundary circle), so with any of the
 * three profiles the joint speed steps from rest within the first sample, and only a long duration
 * makes that step one the servo can make (the LSPB line from home: 4.8 s). When the line starts or
 * ends near a singular pose (|sin theta2| < NEAR_SINGULAR_SIN), it is also timed along the path
 * ({@link timeAlongLine}: slow where the joints need it, as fast as the limits allow elsewhere),
 * and that timing is used when it is shorter; the result then has `alongPath: true` and its path
 * parameter follows no named profile.
 *
 * Returns ctraj's result plus `tf`; a line that cannot be followed is returned as ctraj returns it;
 * one that no duration up to `maxDuration` fits is refused (kind 'limit') with the reason.
 */
export function scaledCtraj(
  arm: ArmModel,
  pose0: Pose,
  pose1: Pose,
  options: ScaledCtrajOptions = {},
): CartesianResult & { readonly tf?: number; readonly alongPath?: boolean } {
  ensureArm(arm);
  const dt = options.dt === undefined ? 0.02 : checkPeriod(options.dt, 'dt');
  const vmax = vector(options.maxSpeed ?? arm.maxSpeed, 'maxSpeed', 3);
  const amax = vector(options.maxAccel ?? arm.maxAccel, 'maxAccel', 3);
  vmax.forEach((x, j) => positive(x, `maxSpeed[${j}]`, 'rad/s'));
  amax.forEach((x, j) => positive(x, `maxAccel[${j}]`, 'rad/s^2'));
  checkProfile(options.profile, 'profile', 'lspb');
  const probe = ctraj(arm, pose0, pose1, timeVector(1, 1001), options);
  if (!probe.ok) return probe;
  const bounds: JointBounds = { limits: arm.limits, maxSpeed: vmax, maxAccel: amax };
  const first = checkTrajectory(bounds, probe.traj, { rest: true });
  const guess = first.ok ? first.shortest : (first.shortest ?? 1);
  let failure: CartesianResult | null = null;
  const r = stretchToFit(
    (T) => {
      const c = ctraj(arm, pose0, pose1, time(T, dt), options);
      if (!c.ok) {
        failure = c;
        return c.reason;
      }
      return c;
    },
    bounds,
    guess,
    { dt, ...(options.maxDuration !== undefined ? { maxDuration: options.maxDuration } : {}) },
  );
  const q = probe.q;
  const nearSingular = [q[0]!, q[q.length - 1]!].some(
    (row) => Math.abs(Math.sin(row[1]!)) < NEAR_SINGULAR_SIN,
  );
  const maxDuration = Math.min(longestSampled(dt), options.maxDuration ?? Infinity);
  const path = nearSingular ? alongPath(arm, pose0, pose1, bounds, dt, maxDuration, options) : null;
  if (path && (!r.ok || path.duration < r.duration))
    return { ...path.plan, tf: path.duration, alongPath: true };
  if (r.ok) return { ...r.plan, tf: r.duration };
  if (failure) return failure;
  return {
    ok: false,
    sample: r.violation?.sample ?? 0,
    t: r.violation?.t ?? 0,
    kind: 'limit',
    reason: r.reason,
    poses: probe.poses,
    q: [],
  };
}

/** The line timed along its path and stretched to fit at the period dt, or null if that fails. */
function alongPath(
  arm: ArmModel,
  pose0: Pose,
  pose1: Pose,
  bounds: JointBounds,
  dt: number,
  maxDuration: number,
  options: FollowOptions,
): { plan: CartesianResult & { ok: true }; duration: number } | null {
  const timing = timeAlongLine(arm, pose0, pose1, bounds.maxSpeed, bounds.maxAccel, options);
  if ('ok' in timing || !(timing.duration > 0 && timing.duration <= maxDuration)) return null;
  const r = stretchToFit(
    (T) => {
      const p = sampleTiming(timing, T, dt);
      const c = followPath(arm, linePath(pose0, pose1, p.t, p), options);
      return c.ok ? c : c.reason;
    },
    bounds,
    timing.duration,
    { dt, maxDuration },
  );
  return r.ok ? { plan: r.plan, duration: r.duration } : null;
}
