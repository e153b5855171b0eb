/**
 * Planning a move for the page: from the current joint angles to a target pose (or through via
 * points), with the profile, space and timing the trajectory panel chose. Wraps the trajectory
 * library (jtraj, ctraj, viaPath, time scaling) and returns plain data the views and plots draw
 * and the connection runs, or a message in plain words saying what stops the move.
 *
 * Units: radians, cm, seconds (the panels convert to degrees).
 */
import type { ArmModel, JointVector, Pose } from '../arm';
import { InputError } from '../errors';
import { forward, forwardInto, solve, type ElbowPreference } from '../kinematics';
import {
  ctraj,
  jtraj,
  lspb,
  lspbSpeedRange,
  scaledCtraj,
  scaledJtraj,
  time,
  type CartesianResult,
  type Phase,
  type Profile,
  type TrajectoryN,
} from '../trajectory';
import type { MotionPlan, PenState } from '../connection/types';

export type Space = 'joint' | 'cartesian';

export interface MoveSettings {
  readonly profile: Profile;
  readonly space: Space;
  /** Duration in seconds, or 'auto': as fast as the servos allow (speed and acceleration limits). */
  readonly duration: number | 'auto';
  /**
   * LSPB cruise speed, or null for the default 1.5 D / T. Joint space: rad/s of the joint that
   * travels farthest (the others scale with their travel, so all blend together); Cartesian space:
   * cm/s along the line.
   */
  readonly lspbV: number | null;
  /** Quintic (and cubic, velocities only) boundary conditions per joint, joint space only. */
  readonly qd0: JointVector;
  readonly qdf: JointVector;
  readonly qdd0: JointVector;
  readonly qddf: JointVector;
  /** Sample period in seconds (the rate the arm is streamed at). */
  readonly periodS: number;
}

export const DEFAULT_SETTINGS: MoveSettings = Object.freeze({
  profile: 'quintic',
  space: 'joint',
  duration: 2,
  lspbV: null,
  qd0: [0, 0, 0],
  qdf: [0, 0, 0],
  qdd0: [0, 0, 0],
  qddf: [0, 0, 0],
  periodS: 0.02,
} as MoveSettings);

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
}

export type PlanResult =
  | { readonly ok: true; readonly move: PlannedMove }
  | { readonly ok: false; readonly message: string; readonly field?: string };

const fail = (message: string, field?: string): PlanResult => ({
  ok: false,
  message,
  ...(field ? { field } : {}),
});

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

function farthestJoint(from: JointVector, to: JointVector): number {
  let best = 0;
  for (let j = 1; j < 3; j++) if (Math.abs(to[j]! - from[j]!) > Math.abs(to[best]! - from[best]!)) best = j;
  return best;
}

/**
 * Plan a joint-space move from `from` to the joint angles `to`. With duration 'auto' the time
 * scaling picks the shortest duration within every joint's speed and acceleration limit (rest to
 * rest: the LSPB speed and the boundary conditions are then chosen by the scaling, not the panel).
 */
export function planJointMove(
  arm: ArmModel,
  from: JointVector,
  to: JointVector,
  s: MoveSettings,
): PlanResult {
  try {
    let traj: TrajectoryN;
    let T: number;
    const k = farthestJoint(from, to);
    const D = to[k]! - from[k]!;
    let speedRange: SpeedRange | null = null;
    if (s.duration === 'auto') {
      traj = scaledJtraj(from, to, {
        maxSpeed: arm.maxSpeed,
        maxAccel: arm.maxAccel,
        profile: s.profile,
        dt: s.periodS,
      });
      T = traj.t[traj.t.length - 1]!;
      if (s.profile === 'lspb') {
        const used = traj.qd.reduce((m, row) => Math.max(m, Math.abs(row[k]!)), 0);
        speedRange = { ...lspbSpeedRange(D, T), unit: 'rad/s', used };
      }
    } else {
      T = s.duration;
      const t = time(T, s.periodS);
      let V: number[] | undefined;
      if (s.profile === 'lspb') {
        const range = lspbSpeedRange(D, T);
        const used = s.lspbV ?? (1.5 * Math.abs(D)) / T;
        speedRange = { ...range, unit: 'rad/s', used };
        if (Math.abs(D) > 0) {
          if (used < range.min * (1 - 1e-9) || used > range.max * (1 + 1e-9))
            return fail(
              `cruise speed V = ${fmtDeg(used)} deg/s is out of range for this move: allowed ` +
                `${fmtDeg(range.min)} to ${fmtDeg(range.max)} deg/s (joint ${k + 1} moves ` +
                `${fmtDeg(Math.abs(D))} deg in ${+T.toFixed(2)} s)`,
              'V',
            );
          V = [0, 1, 2].map((j) => (used * Math.abs(to[j]! - from[j]!)) / Math.abs(D));
        }
      }
      traj = jtraj(from, to, t, {
        profile: s.profile,
        ...(s.profile !== 'lspb' ? { qd0: s.qd0, qdf: s.qdf } : {}),
        ...(s.profile === 'quintic' ? { qdd0: s.qdd0, qddf: s.qddf } : {}),
        ...(V ? { V } : {}),
      });
    }
    const pen = penPath(arm, traj.q);
    const outOfLimits = firstLimitBreak(arm, traj.q);
    if (outOfLimits) return fail(outOfLimits, 'boundary');
    return {
      ok: true,
      move: {
        space: 'joint',
        profile: s.profile,
        from,
        to,
        target: forward(arm, to),
        traj,
        pen,
        duration: T,
        phases: traj.phases ?? [],
        speedRange,
        periodS: s.periodS,
      },
    };
  } catch (e) {
    const m = messageOf(e);
    return fail(m.message, m.field);
  }
}

/**
 * Plan a Cartesian straight line of the pen from where it is to `target` (IK at every sample, the
 * branch nearest the previous sample). The path parameter follows the profile; with LSPB and a fixed
 * duration the cruise speed along the line is `lspbV` in cm/s (null: the toolbox's default
 * 1.5 L / T), checked against its range [L / T, 2 L / T].
 */
export function planCartesianMove(
  arm: ArmModel,
  from: JointVector,
  target: Pose,
  elbow: ElbowPreference,
  s: MoveSettings,
): PlanResult {
  try {
    const p0 = forward(arm, from);
    const follow = { current: from, ...(elbow !== 'nearest' ? { elbow } : {}) };
    let r: CartesianResult;
    let T: number;
    if (s.duration === 'auto') {
      const sr = scaledCtraj(arm, p0, target, { ...follow, profile: s.profile, dt: s.periodS });
      r = sr;
      T = sr.tf ?? 0;
    } else {
      T = s.duration;
      // The cruise speed along the line, cm/s: the path parameter's rate V / L.
      let V: number | undefined;
      if (s.profile === 'lspb' && s.lspbV !== null) {
        const L = Math.hypot(target.x - p0.x, target.y - p0.y);
        const range = lspbSpeedRange(L, T);
        if (L < 1e-6)
          return fail(
            'the pen stays in place (only φ turns), so there is no cruise speed along the line: ' +
              'leave V empty',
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
      r = ctraj(arm, p0, target, time(T, s.periodS), {
        ...follow,
        profile: s.profile,
        ...(V !== undefined ? { V } : {}),
      });
    }
    if (!r.ok) return fail(`the straight line cannot be followed: ${r.reason}`, 'target');
    const traj = r.traj;
    T = traj.t[traj.t.length - 1]!;
    const L = Math.hypot(target.x - p0.x, target.y - p0.y);
    const usedV = s.duration !== 'auto' && s.lspbV !== null ? s.lspbV : (1.5 * L) / T;
    const speedRange: SpeedRange | null =
      s.profile === 'lspb' ? { ...lspbSpeedRange(L, T), unit: 'cm/s', used: usedV } : null;
    const to = traj.q[traj.q.length - 1]! as unknown as JointVector;
    // The line's blends are those of its path parameter s(t).
    const phases = traj.phases?.length
      ? traj.phases
      : s.profile === 'lspb'
        ? (lspb(0, 1, traj.t).phases ?? [])
        : [];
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
  s: MoveSettings,
): PlanResult {
  try {
    const ik = solve(arm, target, { current: from, prefer: elbow });
    if (!ik.ok) return fail(ik.message, 'target');
    if (s.space === 'joint') return planJointMove(arm, from, ik.q, s);
    return planCartesianMove(arm, from, target, elbow, s);
  } catch (e) {
    const m = messageOf(e);
    return fail(m.message, m.field);
  }
}

/** A message for the first sample whose joints leave the limits (quintic boundary overshoot), or null. */
function firstLimitBreak(arm: ArmModel, q: readonly (readonly number[])[]): string | null {
  for (let i = 0; i < q.length; i++) {
    for (let j = 0; j < 3; j++) {
      const v = q[i]![j]!;
      const [min, max] = arm.limits[j]!;
      if (v < min - 1e-9 || v > max + 1e-9) {
        return (
          `the move would take joint ${j + 1} to ${fmtDeg(v)} deg, outside its limits ` +
          `[${fmtDeg(min)}, ${fmtDeg(max)}] deg (check the boundary velocities and accelerations)`
        );
      }
    }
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
  const speed = options.speed ?? 1;
  if (!(speed > 0) || !Number.isFinite(speed))
    throw new InputError(`speed must be a positive factor, got ${speed}`, 'speed');
  const fromT = Math.max(0, Math.min(move.duration, options.fromT ?? 0));
  const pen = options.pen ?? 'up';
  const dt = move.periodS;
  const n = Math.max(1, Math.ceil((move.duration - fromT) / (dt * speed) - 1e-9));
  const setpoints = [];
  for (let k = 0; k <= n; k++) {
    const t = Math.min(move.duration, fromT + k * dt * speed);
    setpoints.push({ q: [...sampleAt(move.traj, t)] as unknown as JointVector, pen });
  }
  return { periodS: dt, setpoints };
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
