/**
 * Can the servos follow this plan? A joint trajectory (t in s; q in rad, qd in rad/s, qdd in
 * rad/s^2) is checked against an arm's joint ranges, speeds and accelerations at every sample, and
 * between consecutive samples, so that nothing the arm cannot do is ever reported as ok.
 *
 * At every sample k and joint j:
 * - every value is finite (`nonfinite`);
 * - q within [min_j, max_j] (`range`);
 * - |qd| <= maxSpeed_j (`speed`) and |qdd| <= maxAccel_j (`accel`).
 * Between samples k - 1 and k, dt = t[k] - t[k-1] (a trajectory that keeps its speed and
 * acceleration limits between the samples passes both, by the mean value theorem):
 * - the step |q[k] - q[k-1]| <= maxSpeed_j dt (`step`: otherwise the joint would have to move
 *   faster than its servo between the samples, whatever qd says at them);
 * - the change of speed |qd[k] - qd[k-1]| <= maxAccel_j dt (`jump`: a velocity that steps, as at
 *   the start of a Cartesian line at full stretch, needs more acceleration than the servo has).
 * By default the arm is at rest before the first and after the last sample (the page always plays
 * rest to rest), so qd[0] and qd[n-1] must also be reachable from rest within one interval.
 *
 * The shortest duration. Scaling time uniformly by k (q(t) -> q(t / k)) divides speeds by k and
 * accelerations by k^2; the step and jump ratios scale as a speed and an acceleration. So the plan
 * fits when k >= every speed ratio |qd| / maxSpeed and every square root of an acceleration ratio,
 * and `shortest` = k_max tf. A joint outside its range or a non-finite value is fixed by no
 * duration (`shortest` is null). For a plan whose shape changes with its duration (a Cartesian line
 * from a singular pose, boundary velocities) k_max tf is an estimate: {@link stretchToFit} confirms
 * it by planning again.
 */
import { InputError } from '../errors';
import { LIMIT_TOL_RAD } from '../arm/limits';
import { MAX_SAMPLES } from './bounds';
import type { TrajectoryN } from './types';

/** The limits a plan is checked against: an ArmModel has them all. Radians, rad/s, rad/s^2. */
export interface JointBounds {
  readonly limits: readonly (readonly [number, number])[];
  readonly maxSpeed: readonly number[];
  readonly maxAccel: readonly number[];
}

export interface FeasibilityOptions {
  /** The joints' names in messages (default θ1, θ2, ...: the page's names). */
  readonly names?: readonly string[];
  /** The arm is at rest before the first sample and after the last (default true). */
  readonly rest?: boolean;
}

/** What is wrong with a plan. */
export type ViolationKind = 'time' | 'nonfinite' | 'range' | 'speed' | 'accel' | 'step' | 'jump';

/** A plan that breaks a limit: which joint, where, by how much, and the shortest duration that fits. */
export interface Violation {
  readonly ok: false;
  readonly kind: ViolationKind;
  /** Joint index (0-based), or null for a problem of the time vector. */
  readonly joint: number | null;
  /** The joint's name in messages (θ1 ...), or '' for the time vector. */
  readonly name: string;
  /** The sample (index into t) where the worst excess is, and its time, s. */
  readonly sample: number;
  readonly t: number;
  /**
   * The offending value, SI (rad; rad/s for speed and step; rad/s^2 for accel; rad/s for jump, the
   * change of speed between the samples) and the limit it is held to in the same unit (for a jump,
   * maxAccel dt: the change the servo can make in that interval; for range, the bound passed).
   */
  readonly peak: number;
  readonly limit: number;
  /** The interval (s) a step or jump happens in. */
  readonly interval?: number;
  /** The plan's duration, s. */
  readonly duration: number;
  /** The shortest duration that fits by uniform time scaling, s; null when no duration fixes it. */
  readonly shortest: number | null;
  /** In the page's words, with θ and °, under 140 characters. */
  readonly message: string;
}

/** A plan every joint can follow. */
export interface Feasible {
  readonly ok: true;
  readonly duration: number;
  /** The largest share of any limit used (speed ratio, square root of acceleration ratio): <= 1. */
  readonly usage: number;
  /** usage x duration: the shortest duration the same plan would fit in by uniform time scaling, s. */
  readonly shortest: number;
  /** Which limit comes nearest (null when nothing moves). */
  readonly limitedBy: { readonly kind: ViolationKind; readonly joint: number; readonly name: string } | null;
}

export type Feasibility = Feasible | Violation;

/**
 * Ratios within this of 1 count as within the limit (rounding of limits stated in degrees). A
 * joint's range is checked with the one joint-limit tolerance, LIMIT_TOL_RAD (src/arm/limits.ts).
 */
const TOL = 1e-9;

/** Tracks the worst excess found: the largest time-scaling factor k, or the first unfixable problem. */
class Worst {
  k = 0;
  kind: ViolationKind = 'speed';
  joint = 0;
  sample = 0;
  peak = 0;
  limit = 0;
  interval = 0;
  broken: Omit<Violation, 'ok' | 'name' | 'duration' | 'shortest' | 'message'> | null = null;

  /** Records a value that needs the duration multiplied by k to fit (k <= 1: it fits already). */
  see(k: number, kind: ViolationKind, joint: number, sample: number, peak: number, limit: number, dt = 0) {
    if (k > this.k) {
      this.k = k;
      this.kind = kind;
      this.joint = joint;
      this.sample = sample;
      this.peak = peak;
      this.limit = limit;
      this.interval = dt;
    }
  }

  /** Records the first problem that no duration fixes (a joint out of range, a value not finite). */
  fail(kind: ViolationKind, joint: number, sample: number, t: number, peak: number, limit: number) {
    this.broken ??= { kind, joint, sample, t, peak, limit };
  }
}

function checkBounds(b: JointBounds, nj: number): void {
  const ok = (v: unknown) => Array.isArray(v) && v.length === nj;
  if (!b || !ok(b.limits) || !ok(b.maxSpeed) || !ok(b.maxAccel)) {
    throw new InputError(
      `the limits must give a range, a speed and an acceleration for each of the ${nj} joints`,
      'arm',
    );
  }
  for (let j = 0; j < nj; j++) {
    const [lo, hi] = b.limits[j]!;
    if (
      !(Number.isFinite(lo) && Number.isFinite(hi) && lo < hi) ||
      !(b.maxSpeed[j]! > 0) ||
      !(b.maxAccel[j]! > 0)
    ) {
      throw new InputError(
        `joint ${j + 1}'s limits must be a finite range and a positive speed and acceleration`,
        'arm',
      );
    }
  }
}

/** Each joint's range and the reciprocals of its limits, read once. */
function perJoint(b: JointBounds, nj: number) {
  const lo = new Float64Array(nj),
    hi = new Float64Array(nj),
    invV = new Float64Array(nj),
    invA = new Float64Array(nj);
  for (let j = 0; j < nj; j++) {
    lo[j] = b.limits[j]![0];
    hi[j] = b.limits[j]![1];
    invV[j] = 1 / b.maxSpeed[j]!;
    invA[j] = 1 / b.maxAccel[j]!;
  }
  return { lo, hi, invV, invA };
}

function defaultNames(nj: number, names?: readonly string[]): string[] {
  return Array.from({ length: nj }, (_, j) => names?.[j] ?? `θ${j + 1}`);
}

function timeProblem(t: readonly number[]): string | null {
  if (!Array.isArray(t) || t.length < 2) return 'the plan must have at least 2 samples';
  if (t.length > MAX_SAMPLES) return `the plan has ${t.length} samples; at most ${MAX_SAMPLES} are allowed`;
  if (t[0] !== 0) return 'the plan must start at 0 s';
  for (let k = 1; k < t.length; k++) {
    if (!(t[k]! > t[k - 1]!) || !Number.isFinite(t[k])) return `the plan's times must increase (sample ${k})`;
  }
  return null;
}

/**
 * Checks a joint trajectory against the limits (see the file comment for every rule).
 * @throws InputError only for limits that are not a range, speed and acceleration per joint.
 */
export function checkTrajectory(
  bounds: JointBounds,
  traj: Pick<TrajectoryN, 't' | 'q' | 'qd' | 'qdd'>,
  options: FeasibilityOptions = {},
): Feasibility {
  const { t, q, qd, qdd } = traj;
  const nj = bounds?.maxSpeed?.length ?? 0;
  checkBounds(bounds, nj);
  const names = defaultNames(nj, options.names);
  const tp = timeProblem(t);
  const n = Array.isArray(t) ? t.length : 0;
  if (tp === null && !(q?.length === n && qd?.length === n && qdd?.length === n)) {
    return timeViolation('the plan must have q, qd and qdd at every sample', t);
  }
  if (tp !== null) return timeViolation(tp, t);
  const w = new Worst();
  const rest = options.rest ?? true;
  const vmax = bounds.maxSpeed,
    amax = bounds.maxAccel;
  const { lo, hi, invV, invA } = perJoint(bounds, nj);
  for (let k = 0; k < n; k++) {
    const rq = q[k]!,
      rqd = qd[k]!,
      rqdd = qdd[k]!;
    if (rq?.length !== nj || rqd?.length !== nj || rqdd?.length !== nj) {
      return timeViolation(`sample ${k} must have a value for each of the ${nj} joints`, t);
    }
    const dt = k > 0 ? t[k]! - t[k - 1]! : 0;
    const idt = k > 0 ? 1 / dt : 0;
    const pq = k > 0 ? q[k - 1]! : rq,
      pqd = k > 0 ? qd[k - 1]! : rqd;
    for (let j = 0; j < nj; j++) {
      const x = rq[j]!,
        v = rqd[j]!,
        a = rqdd[j]!;
      if (!Number.isFinite(x) || !Number.isFinite(v) || !Number.isFinite(a)) {
        w.fail('nonfinite', j, k, t[k]!, Number.isFinite(x) ? (Number.isFinite(v) ? a : v) : x, 0);
        continue;
      }
      if (x < lo[j]! - LIMIT_TOL_RAD) w.fail('range', j, k, t[k]!, x, lo[j]!);
      else if (x > hi[j]! + LIMIT_TOL_RAD) w.fail('range', j, k, t[k]!, x, hi[j]!);
      // Speed-like ratios are the factor k itself, acceleration-like ones k^2: each is compared
      // with the worst so far before anything else is computed.
      const rv = Math.abs(v) * invV[j]!;
      if (rv > w.k) w.see(rv, 'speed', j, k, Math.abs(v), vmax[j]!);
      const ra = Math.abs(a) * invA[j]!;
      if (ra > w.k * w.k) w.see(Math.sqrt(ra), 'accel', j, k, Math.abs(a), amax[j]!);
      if (k > 0) {
        const step = Math.abs(x - pq[j]!);
        const rs = step * idt * invV[j]!;
        if (rs > w.k) w.see(rs, 'step', j, k, step * idt, vmax[j]!, dt);
        const dv = Math.abs(v - pqd[j]!);
        const rj = dv * idt * invA[j]!;
        if (rj > w.k * w.k) w.see(Math.sqrt(rj), 'jump', j, k, dv, amax[j]! * dt, dt);
      }
    }
  }
  if (rest) {
    // From rest to qd[0] within the first interval, and from qd[n-1] to rest within the last.
    for (const [k, dt] of [
      [0, t[1]!],
      [n - 1, t[n - 1]! - t[n - 2]!],
    ] as const) {
      for (let j = 0; j < nj; j++) {
        const dv = Math.abs(qd[k]![j]!);
        if (Number.isFinite(dv)) w.see(Math.sqrt(dv / (amax[j]! * dt)), 'jump', j, k, dv, amax[j]! * dt, dt);
      }
    }
  }
  return verdict(w, t[n - 1]!, (k) => t[k]!, names);
}

/**
 * Checks setpoints that carry positions only (rows q[k] at t = k dt, the firmware's stream: it
 * moves linearly from one setpoint to the next). The speed of interval k is (q[k+1] - q[k]) / dt
 * (`step`, against maxSpeed) and the change of speed at setpoint k, over dt, its acceleration
 * (`jump`, against maxAccel); with `rest` (default) the arm is at rest before and after.
 */
export function checkSetpoints(
  bounds: JointBounds,
  q: readonly (readonly number[])[],
  dt: number,
  options: FeasibilityOptions = {},
): Feasibility {
  const nj = bounds?.maxSpeed?.length ?? 0;
  checkBounds(bounds, nj);
  if (!(dt > 0) || !Number.isFinite(dt))
    throw new InputError(`dt must be a positive period in s, got ${dt}`, 'dt');
  const names = defaultNames(nj, options.names);
  const n = Array.isArray(q) ? q.length : 0;
  const at = (k: number) => k * dt;
  if (n === 0) return timeViolation('the plan has no setpoints', [0]);
  const rest = options.rest ?? true;
  const w = new Worst();
  const prevV = new Float64Array(nj);
  const { lo, hi, invV, invA } = perJoint(bounds, nj);
  const idt = 1 / dt;
  for (let k = 0; k < n; k++) {
    const row = q[k];
    if (row?.length !== nj)
      return timeViolation(`setpoint ${k} must have a value for each of the ${nj} joints`, [0]);
    const nextRow = k + 1 < n ? q[k + 1]! : row;
    const atEdge = k === 0 || k === n - 1;
    for (let j = 0; j < nj; j++) {
      const x = row[j]!;
      if (!Number.isFinite(x)) {
        w.fail('nonfinite', j, k, at(k), x, 0);
        continue;
      }
      if (x < lo[j]! - LIMIT_TOL_RAD) w.fail('range', j, k, at(k), x, lo[j]!);
      else if (x > hi[j]! + LIMIT_TOL_RAD) w.fail('range', j, k, at(k), x, hi[j]!);
      // The speed toward the next setpoint (0 after the last one when the plan ends at rest).
      const v = (nextRow[j]! - x) * idt;
      if (!Number.isFinite(v)) {
        prevV[j] = 0;
        continue;
      }
      const rs = Math.abs(v) * invV[j]!;
      if (rs > w.k) w.see(rs, 'step', j, k + 1, Math.abs(v), bounds.maxSpeed[j]!, dt);
      const dv = Math.abs(v - prevV[j]!);
      const rj = dv * idt * invA[j]!;
      if ((rest || !atEdge) && rj > w.k * w.k)
        w.see(Math.sqrt(rj), 'jump', j, k, dv, bounds.maxAccel[j]! * dt, dt);
      prevV[j] = v;
    }
  }
  return verdict(w, at(n - 1), at, names);
}

function timeViolation(message: string, t: readonly number[] | unknown): Violation {
  const tf =
    Array.isArray(t) && t.length > 0 && Number.isFinite(t[t.length - 1]) ? (t[t.length - 1] as number) : 0;
  return {
    ok: false,
    kind: 'time',
    joint: null,
    name: '',
    sample: 0,
    t: 0,
    peak: tf,
    limit: 0,
    duration: tf,
    shortest: null,
    message,
  };
}

function verdict(
  w: Worst,
  duration: number,
  at: (k: number) => number,
  names: readonly string[],
): Feasibility {
  if (w.broken) {
    const b = w.broken;
    const v = { ok: false as const, ...b, name: names[b.joint!]!, duration, shortest: null };
    return { ...v, message: violationMessage(v) };
  }
  if (w.k <= 1 + TOL) {
    const limitedBy = w.k > 0 ? { kind: w.kind, joint: w.joint, name: names[w.joint]! } : null;
    return { ok: true, duration, usage: w.k, shortest: w.k * duration, limitedBy };
  }
  const v: Omit<Violation, 'message'> = {
    ok: false,
    kind: w.kind,
    joint: w.joint,
    name: names[w.joint]!,
    sample: w.sample,
    t: at(w.sample),
    peak: w.peak,
    limit: w.limit,
    ...(w.interval > 0 ? { interval: w.interval } : {}),
    duration,
    shortest: w.k * duration,
  };
  return { ...v, message: violationMessage(v) };
}

const R2D = 180 / Math.PI;
/** Degrees for a message: whole degrees from 10 up, one decimal below. */
const deg = (rad: number) => {
  const d = rad * R2D;
  return String(Math.abs(d) >= 10 ? Math.round(d) : +d.toFixed(1));
};
const sec = (s: number) => String(+s.toFixed(2));
/** A duration rounded up to 0.01 s, so the one shown is one that fits. */
export const ceilCentis = (s: number) => Math.ceil(s * 100 - 1e-6) / 100;

/**
 * The message of a violation in the page's words, with θ and ° (under 140 characters), e.g.
 * "0.2 s is too fast for θ3: it needs 14015 °/s², the servo does 1719 °/s²; 0.58 s is the shortest".
 * `shortest` overrides the violation's (a planner that confirmed it by planning again); null says
 * that no duration was found that fits. `longest`, when given, is the longest duration the caller
 * allows and searched up to (the page: 300 s per move), and `why` what sets it: the message then
 * says the truth about that bound ("not even 300 s fits (the longest a move may last)") instead of
 * naming a shortest duration past it. Without `longest` a null shortest says no duration was found.
 */
export function violationMessage(
  v: Omit<Violation, 'message'>,
  shortest: number | null = v.shortest,
  longest?: { readonly duration: number; readonly why: string },
): string {
  const tail =
    v.kind === 'range' || v.kind === 'nonfinite' || v.kind === 'time'
      ? ''
      : shortest === null || (longest && shortest > longest.duration * (1 + 1e-9))
        ? longest
          ? `; not even ${sec(longest.duration)} s fits (${longest.why})`
          : '; no longer duration was found that fits'
        : `; ${sec(ceilCentis(shortest))} s is the shortest`;
  const fast = `${sec(v.duration)} s is too fast for ${v.name}`;
  const ms = `${+((v.interval ?? 0) * 1000).toFixed(1)} ms`;
  switch (v.kind) {
    case 'speed':
      return `${fast}: it needs ${deg(v.peak)} °/s, the servo does ${deg(v.limit)} °/s${tail}`;
    case 'accel':
      return `${fast}: it needs ${deg(v.peak)} °/s², the servo does ${deg(v.limit)} °/s²${tail}`;
    case 'step':
      return `${fast}: it moves at ${deg(v.peak)} °/s between samples, the servo does ${deg(v.limit)} °/s${tail}`;
    case 'jump':
      return `${fast}: its speed jumps by ${deg(v.peak)} °/s in ${ms}, the servo gains ${deg(v.limit)} °/s${tail}`;
    case 'range':
      return `${v.name} would reach ${deg(v.peak)}° at ${sec(v.t)} s, past its limit ${deg(v.limit)}°; no duration fixes that`;
    case 'nonfinite':
      return `${v.name} is not a finite number at ${sec(v.t)} s (sample ${v.sample}): the plan is broken`;
    case 'time':
      return `the plan's time is broken`;
  }
}
