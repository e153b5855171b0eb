/**
 * Planning a move for the page: from the current joint angles to a target pose (or through via
 * points), with the profile, space and timing the trajectory panel chose. Wraps the trajectory
 * library (jtraj, ctraj, viaPath, time scaling) and returns plain data the views and plots draw
 * and the connection runs, or a message in plain words saying what stops the move.
 *
 * Every plan returned as ok has passed the trajectory library's feasibility check
 * (checkTrajectory: joint ranges, servo speeds and accelerations at every sample, steps and changes
 * of speed between samples, from and to rest) and holds only finite numbers; a plan that breaks a
 * limit is refused with the check's message and, when a longer duration fits, that duration
 * (`shortest`, found by planning again: stretch to fit). Durations run from one sample period to
 * MAX_DURATION_S (300 s): the page's bound on one move (the trajectory library bounds only samples).
 * A duration outside is refused with the range, a move that would need longer (as fast as the
 * servos allow, or stretched to fit) is refused saying so, and no refusal offers a longer one.
 *
 * Units: radians, cm, seconds (the panels convert to degrees).
 */
import { armJerk, outsideLimits, type ArmModel, type JointVector, type Pose } from '../arm';
import { InputError } from '../errors';
import { forward, forwardInto, solve, type Elbow, type ElbowPreference } from '../kinematics';
import {
  MAX_DURATION_S,
  checkPeriod,
  checkTrajectory,
  ctraj,
  durationProblem,
  jtraj,
  lspbSpeedRange,
  minDuration,
  scaledCtraj,
  scaledJtraj,
  stretchToFit,
  time,
  violationMessage,
  type CartesianResult,
  type Feasible,
  type Phase,
  type Profile,
  type TrajectoryN,
  type Violation,
  PROFILE_TABLE,
  type BoundaryName,
} from '../trajectory';
import type { MotionPlan, PenState } from '../connection/types';
import { motionPlan } from './move-columns';
import type { MoveRequest, Space } from './move';

export { DEFAULT_MOVE, SPACES, type MoveRequest, type Space } from './move';

export interface PathPoint {
  readonly x: number;
  readonly y: number;
}

/** The cruise speed range of an LSPB move for its duration (rad/s or cm/s). */
export interface SpeedRange {
  readonly min: number;
  readonly max: number;
  readonly unit: 'rad/s' | 'cm/s';
  /** The speed used. */
  readonly used: number;
}

export interface PlannedMove {
  readonly space: Space | 'via';
  readonly profile: Profile;
  readonly from: JointVector;
  readonly to: JointVector;
  /** The final pen pose. */
  readonly target: Pose;
  /** Joint trajectory: t (s), q (rad), qd, qdd; rows samples. */
  readonly traj: TrajectoryN;
  /** The pen at every sample (cm). */
  readonly pen: readonly PathPoint[];
  readonly duration: number;
  readonly phases: readonly Phase[];
  readonly speedRange: SpeedRange | null;
  readonly periodS: number;
  /** The feasibility check it passed: the share of the limits used and the shortest duration. */
  readonly check: Feasible;
  /**
   * A Cartesian line timed along its path ('auto' from or to a singular pose such as home): slow
   * where the joints need it; its path parameter follows no named profile (no blends, no V).
   */
  readonly alongPath?: true;
}

/** Why a plan was refused. */
export interface PlanFailure {
  readonly ok: false;
  /** Plain words, with θ and ° when a servo limit is broken. */
  readonly message: string;
  /** The field the user can change: 'duration' when the servos cannot keep up, 'target', 'V', ... */
  readonly field?: string;
  /** The check that failed, when a servo limit is what stops the plan. */
  readonly violation?: Violation;
  /** The shortest duration (s, whole periods) at which the same move fits: stretch to fit. */
  readonly shortest?: number;
}

export type PlanResult = { readonly ok: true; readonly move: PlannedMove } | PlanFailure;

const fail = (message: string, field?: string): PlanFailure => ({
  ok: false,
  message,
  ...(field ? { field } : {}),
});

/** The longest duration a refusal may offer, and what sets it (for violationMessage). */
export interface Longest {
  readonly duration: number;
  readonly why: string;
}

/** The page's bound on one move: 300 s. @internal (plan.ts and via.ts) */
export const PAGE_LONGEST: Longest = { duration: MAX_DURATION_S, why: 'the longest a move may last' };

/**
 * The longest duration an LSPB move of `distance` at the fixed cruise speed `V` can last: V lies in
 * [distance / T, 2 distance / T], and V <= 2 distance / T (the triangle; any faster and the blends
 * overlap) is T <= 2 distance / V. Null without a fixed V, or when that is past the page's bound.
 */
function lspbLongest(distance: number, V: number | null, dt: number, words: string): Longest | null {
  if (V === null || !(V > 0) || !(Math.abs(distance) > 0)) return null;
  // Whole periods, as every duration tried is (stretchToFit rounds its bound down the same way).
  const T = Math.max(1, Math.floor((2 * Math.abs(distance)) / V / dt + 1e-9)) * dt;
  if (!(T < MAX_DURATION_S)) return null;
  return { duration: T, why: `the longest V = ${words} allows: lower V or leave it empty` };
}

/**
 * A planned trajectory checked against the arm: the check when it fits, else the refusal. With a
 * fixed duration, `replan(T)` plans the same move at another duration, and the refusal carries the
 * shortest one that fits (stretchToFit), never longer than `longest` (the page's 300 s, or less
 * where a fixed LSPB cruise speed allows no longer); when even that fails the message says so.
 * With 'auto' the time scaling already chose the shortest, so a failure there is reported as it is.
 */
function refuse(
  arm: ArmModel,
  traj: TrajectoryN,
  s: MoveRequest,
  replan: ((T: number) => TrajectoryN | string) | null,
  longest: Longest = PAGE_LONGEST,
): PlanFailure | Feasible {
  const c = checkTrajectory(arm, traj);
  if (c.ok) return c;
  if (!replan || c.shortest === null) return { ...fail(c.message, 'duration'), violation: c };
  const stretched = stretchToFit(
    (T) => {
      const tr = replan(T);
      return typeof tr === 'string' ? tr : { traj: tr };
    },
    arm,
    c.shortest,
    { dt: s.periodS, maxDuration: longest.duration },
  );
  const shortest = stretched.ok ? +stretched.duration.toFixed(6) : null;
  return {
    ...fail(
      violationMessage(c, shortest, stretched.ok || stretched.atLongest ? longest : undefined),
      'duration',
    ),
    violation: c,
    ...(shortest !== null ? { shortest } : {}),
  };
}

/** The refusal of a move that, as fast as the servos allow, lasts longer than the page allows. */
export function tooLong(T: number, what: string, advice: string): PlanFailure {
  return fail(
    `as fast as the servos allow, ${what} takes ${+T.toFixed(2)} s, and a move may last at most ` +
      `${MAX_DURATION_S} s (5 minutes): ${advice}`,
    'duration',
  );
}

/** Why the panel's duration cannot be planned at its period, or null. @internal (plan.ts and via.ts) */
export function timingProblem(s: MoveRequest): PlanFailure | null {
  checkPeriod(s.periodS, 'periodS');
  if (s.duration === 'auto') return null;
  const p = durationProblem(s.duration, s.periodS, 'duration');
  return p ? fail(p, 'duration') : null;
}

function messageOf(e: unknown): { message: string; field?: string } {
  if (e instanceof InputError) return { message: e.message, ...(e.field ? { field: e.field } : {}) };
  if (e instanceof Error) return { message: e.message };
  return { message: String(e) };
}

function penPath(arm: ArmModel, q: readonly (readonly number[])[]): PathPoint[] {
  const out = new Float64Array(3);
  return q.map((row) => {
    forwardInto(arm, row as unknown as JointVector, out);
    return { x: out[0]!, y: out[1]! };
  });
}

/** Whether the profile's table entry has a cruise speed V field (LSPB). */
function takesV(p: Profile): boolean {
  return (PROFILE_TABLE[p].fields as readonly BoundaryName[]).includes('V');
}

function farthestJoint(from: JointVector, to: JointVector): number {
  let best = 0;
  for (let j = 1; j < 3; j++) if (Math.abs(to[j]! - from[j]!) > Math.abs(to[best]! - from[best]!)) best = j;
  return best;
}

/** The joint trajectory of a fixed-duration move (the panel's profile, V and boundary conditions). */
function jointTraj(
  from: JointVector,
  to: JointVector,
  s: MoveRequest,
  T: number,
): { traj: TrajectoryN; speedRange: SpeedRange | null } | PlanFailure {
  const k = farthestJoint(from, to);
  const D = to[k]! - from[k]!;
  const t = time(T, s.periodS);
  let V: number[] | undefined;
  let speedRange: SpeedRange | null = null;
  if (takesV(s.profile)) {
    const range = lspbSpeedRange(D, T);
    const used = s.lspbV ?? (1.5 * Math.abs(D)) / T;
    speedRange = { ...range, unit: 'rad/s', used };
    if (Math.abs(D) > 0) {
      if (used < range.min * (1 - 1e-9) || used > range.max * (1 + 1e-9))
        return fail(
          `cruise speed V = ${fmtDeg(used)} °/s is out of range for this move: allowed ` +
            `${fmtDeg(range.min)} to ${fmtDeg(range.max)} °/s (θ${k + 1} moves ` +
            `${fmtDeg(Math.abs(D))}° in ${+T.toFixed(2)} s)`,
          'V',
        );
      V = [0, 1, 2].map((j) => (used * Math.abs(to[j]! - from[j]!)) / Math.abs(D));
    }
  }
  // The boundary conditions the profile's table entry takes, no others.
  const takes: readonly BoundaryName[] = PROFILE_TABLE[s.profile].accepts;
  const bc: Record<string, readonly number[]> = {};
  for (const n of ['qd0', 'qdf', 'qdd0', 'qddf'] as const) if (takes.includes(n)) bc[n] = s[n];
  const traj = jtraj(from, to, t, { profile: s.profile, ...bc, ...(V ? { V } : {}) });
  return { traj, speedRange };
}

/**
 * Plan a joint-space move from `from` to the joint angles `to`. With duration 'auto' the time
 * scaling picks the shortest duration within every joint's speed and acceleration limit (rest to
 * rest: the LSPB speed and the boundary conditions are then chosen by the scaling, not the panel).
 * A fixed duration is planned as asked and checked; if the servos cannot follow it, the refusal
 * says why and which duration would do (`shortest`).
 */
export function planJointMove(arm: ArmModel, from: JointVector, to: JointVector, s: MoveRequest): PlanResult {
  try {
    const bad = timingProblem(s);
    if (bad) return bad;
    // A goal outside a joint's range is the goal's fault, not the profile's: say so before planning.
    const outside = outsideLimits(arm, to, 'target');
    if (outside) return fail(outside, 'target');
    let traj: TrajectoryN;
    let T: number;
    let speedRange: SpeedRange | null = null;
    if (s.duration === 'auto') {
      // The page's bound, before anything is sampled: minDuration is closed-form.
      // The limits and the boundary conditions the profile's table entry times with.
      const timedTakes: readonly string[] = PROFILE_TABLE[s.profile].timedAccepts;
      const limits = {
        maxSpeed: arm.maxSpeed,
        maxAccel: arm.maxAccel,
        maxJerk: armJerk(arm),
        profile: s.profile,
        ...(timedTakes.includes('qd0') ? { qd0: s.qd0 } : {}),
        ...(timedTakes.includes('qdf') ? { qdf: s.qdf } : {}),
      };
      const tmin = minDuration(from, to, limits);
      if (tmin > MAX_DURATION_S) return tooLong(tmin, 'this move', 'choose a nearer target');
      traj = scaledJtraj(from, to, { ...limits, dt: s.periodS });
      T = traj.t[traj.t.length - 1]!;
      if (takesV(s.profile)) {
        const k = farthestJoint(from, to);
        const used = traj.qd.reduce((m, row) => Math.max(m, Math.abs(row[k]!)), 0);
        speedRange = { ...lspbSpeedRange(to[k]! - from[k]!, T), unit: 'rad/s', used };
      }
    } else {
      T = s.duration;
      const r = jointTraj(from, to, s, T);
      if ('ok' in r) return r;
      ({ traj, speedRange } = r);
    }
    const outOfLimits = firstLimitBreak(arm, traj.q);
    if (outOfLimits) return fail(outOfLimits, 'boundary');
    const k = farthestJoint(from, to);
    const check = refuse(
      arm,
      traj,
      s,
      s.duration === 'auto'
        ? null
        : (T2) => {
            const r = jointTraj(from, to, s, T2);
            return 'ok' in r ? r.message : r.traj;
          },
      (takesV(s.profile) &&
        s.duration !== 'auto' &&
        lspbLongest(to[k]! - from[k]!, s.lspbV, s.periodS, `${fmtDeg(s.lspbV ?? 0)} °/s`)) ||
        PAGE_LONGEST,
    );
    if (!check.ok) return check;
    return {
      ok: true,
      move: {
        space: 'joint',
        profile: s.profile,
        from,
        to,
        target: forward(arm, to),
        traj,
        pen: penPath(arm, traj.q),
        duration: T,
        phases: traj.phases ?? [],
        speedRange,
        periodS: s.periodS,
        check,
      },
    };
  } catch (e) {
    const m = messageOf(e);
    return fail(m.message, m.field);
  }
}

/**
 * The Cartesian line of a fixed-duration move: ctraj with the panel's profile and, for LSPB, the
 * cruise speed along the line (cm/s), checked against its range [L / T, 2 L / T].
 */
function cartesianLine(
  arm: ArmModel,
  p0: Pose,
  target: Pose,
  follow: { current: JointVector; elbow?: Elbow },
  s: MoveRequest,
  T: number,
): CartesianResult | PlanFailure {
  // The cruise speed along the line, cm/s: the path parameter's rate V / L.
  let V: number | undefined;
  if (takesV(s.profile) && s.lspbV !== null) {
    const L = Math.hypot(target.x - p0.x, target.y - p0.y);
    const range = lspbSpeedRange(L, T);
    if (L < 1e-6)
      return fail(
        'the pen stays in place (only φ turns), so there is no cruise speed along the line: leave V empty',
        'V',
      );
    if (s.lspbV < range.min * (1 - 1e-9) || s.lspbV > range.max * (1 + 1e-9))
      return fail(
        `cruise speed V = ${+s.lspbV.toFixed(2)} cm/s is out of range for this line: allowed ` +
          `${+range.min.toFixed(2)} to ${+range.max.toFixed(2)} cm/s (the pen moves ` +
          `${+L.toFixed(2)} cm in ${+T.toFixed(2)} s)`,
        'V',
      );
    V = Math.min(2 / T, Math.max(1 / T, s.lspbV / L));
  }
  return ctraj(arm, p0, target, time(T, s.periodS), {
    ...follow,
    profile: s.profile,
    ...(V !== undefined ? { V } : {}),
  });
}

/**
 * Plan a Cartesian straight line of the pen from where it is to `target` (IK at every sample, the
 * branch nearest the previous sample). The path parameter follows the profile; with LSPB and a fixed
 * duration the cruise speed along the line is `lspbV` in cm/s (null: the toolbox's default
 * 1.5 L / T), checked against its range [L / T, 2 L / T]. The joints are checked against the
 * servos as a joint move is (a line from a singular pose such as home starts with a step of speed
 * that only a longer duration, or 'auto', makes one the servos can follow).
 */
export function planCartesianMove(
  arm: ArmModel,
  from: JointVector,
  target: Pose,
  elbow: ElbowPreference,
  s: MoveRequest,
): PlanResult {
  try {
    const bad = timingProblem(s);
    if (bad) return bad;
    const p0 = forward(arm, from);
    const follow = { current: from, ...(elbow !== 'nearest' ? { elbow } : {}) };
    let r: CartesianResult | PlanFailure;
    let alongPath = false;
    if (s.duration === 'auto') {
      const sr = scaledCtraj(arm, p0, target, {
        ...follow,
        profile: s.profile,
        dt: s.periodS,
        maxDuration: MAX_DURATION_S,
      });
      alongPath = sr.ok && sr.alongPath === true;
      r = sr;
    } else {
      r = cartesianLine(arm, p0, target, follow, s, s.duration);
      if ('message' in r) return r;
    }
    if (!r.ok) return fail(`the straight line cannot be followed: ${r.reason}`, 'target');
    const traj = r.traj;
    const T = traj.t[traj.t.length - 1]!;
    const L = Math.hypot(target.x - p0.x, target.y - p0.y);
    const check = refuse(
      arm,
      traj,
      s,
      s.duration === 'auto'
        ? null
        : (T2) => {
            const c = cartesianLine(arm, p0, target, follow, s, T2);
            return 'message' in c ? c.message : c.ok ? c.traj : c.reason;
          },
      (takesV(s.profile) &&
        s.duration !== 'auto' &&
        lspbLongest(L, s.lspbV, s.periodS, `${+(s.lspbV ?? 0).toFixed(2)} cm/s`)) ||
        PAGE_LONGEST,
    );
    if (!check.ok) return check;
    const usedV = s.duration !== 'auto' && s.lspbV !== null ? s.lspbV : (1.5 * L) / T;
    const speedRange: SpeedRange | null =
      takesV(s.profile) && !alongPath ? { ...lspbSpeedRange(L, T), unit: 'cm/s', used: usedV } : null;
    const to = traj.q[traj.q.length - 1]! as unknown as JointVector;
    // The line's blends are those of its path parameter s(t) (none when timed along the path).
    const phases = alongPath
      ? []
      : traj.phases?.length
        ? traj.phases
        : (PROFILE_TABLE[s.profile].path(traj.t, undefined).phases ?? []);
    return {
      ok: true,
      move: {
        space: 'cartesian',
        profile: s.profile,
        from,
        to,
        target,
        traj,
        pen: r.poses.map((p) => ({ x: p.x, y: p.y })),
        duration: T,
        phases,
        speedRange,
        periodS: s.periodS,
        check,
        ...(alongPath ? { alongPath: true as const } : {}),
      },
    };
  } catch (e) {
    const m = messageOf(e);
    return fail(m.message, m.field);
  }
}

/** Plan from `from` to the pen pose `target`: IK (elbow choice), then a joint or Cartesian move. */
export function planMove(
  arm: ArmModel,
  from: JointVector,
  target: Pose,
  elbow: ElbowPreference,
  s: MoveRequest,
): PlanResult {
  try {
    const ik = solve(arm, target, { current: from, prefer: elbow, strictElbow: elbow !== 'nearest' });
    if (!ik.ok) return fail(ik.message, 'target');
    if (s.space === 'joint') return planJointMove(arm, from, ik.q, s);
    return planCartesianMove(arm, from, target, elbow, s);
  } catch (e) {
    const m = messageOf(e);
    return fail(m.message, m.field);
  }
}

/**
 * A message for the first sample whose joints leave the limits (a quintic's boundary velocities
 * overshooting), or null: no duration fixes that, the boundary conditions do.
 */
function firstLimitBreak(arm: ArmModel, q: readonly (readonly number[])[]): string | null {
  for (let i = 0; i < q.length; i++) {
    const out = outsideLimits(arm, q[i]!, 'the move');
    if (out) return `${out}: check the boundary velocities and accelerations`;
  }
  return null;
}

const fmtDeg = (rad: number) => String(+((rad * 180) / Math.PI).toFixed(1));

/** Joint angles of a trajectory at time t (s), linearly interpolated, clamped to [0, duration]. */
export function sampleAt(traj: TrajectoryN, t: number, out: number[] = [0, 0, 0]): JointVector {
  const ts = traj.t;
  const n = ts.length;
  if (t <= ts[0]! || n === 1) {
    for (let j = 0; j < 3; j++) out[j] = traj.q[0]![j]!;
    return out as unknown as JointVector;
  }
  if (t >= ts[n - 1]!) {
    for (let j = 0; j < 3; j++) out[j] = traj.q[n - 1]![j]!;
    return out as unknown as JointVector;
  }
  // Uniform sampling is the common case: guess, then step.
  let i = Math.min(n - 2, Math.max(0, Math.floor((t / ts[n - 1]!) * (n - 1))));
  while (i > 0 && ts[i]! > t) i--;
  while (i < n - 2 && ts[i + 1]! <= t) i++;
  const u = (t - ts[i]!) / (ts[i + 1]! - ts[i]!);
  const a = traj.q[i]!,
    b = traj.q[i + 1]!;
  for (let j = 0; j < 3; j++) out[j] = a[j]! + (b[j]! - a[j]!) * u;
  return out as unknown as JointVector;
}

/** The sample index nearest to time t. */
export function sampleIndex(traj: TrajectoryN, t: number): number {
  const n = traj.t.length;
  const tf = traj.t[n - 1]!;
  if (tf <= 0) return 0;
  return Math.max(0, Math.min(n - 1, Math.round((t / tf) * (n - 1))));
}

/**
 * The setpoints to stream for a planned move played from trajectory time `fromT` at `speed` times
 * real time: setpoint k (at k periodS of real time) is the trajectory at fromT + k periodS speed.
 */
export function toMotionPlan(
  move: PlannedMove,
  options: { fromT?: number; speed?: number; pen?: PenState } = {},
): MotionPlan {
  return motionPlan(move, (t) => [...sampleAt(move.traj, t)] as unknown as JointVector, options);
}

/** Largest distance (cm) of a path's points from the straight line between its ends. */
export function maxDeviationFromLine(path: readonly PathPoint[]): number {
  if (path.length < 3) return 0;
  const a = path[0]!,
    b = path[path.length - 1]!;
  const dx = b.x - a.x,
    dy = b.y - a.y;
  const len = Math.hypot(dx, dy);
  let worst = 0;
  for (const p of path) {
    const d =
      len < 1e-12 ? Math.hypot(p.x - a.x, p.y - a.y) : Math.abs((p.x - a.x) * dy - (p.y - a.y) * dx) / len;
    worst = Math.max(worst, d);
  }
  return worst;
}
