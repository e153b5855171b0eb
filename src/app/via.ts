/**
 * Via-point moves for the page: from the current joint angles through a list of pen poses, the
 * last one being the goal. In joint space every via point is solved with IK (the branch nearest
 * the previous point, or the elbow asked for) and the joints follow the trajectory library's
 * viaPath (straight segments in joint space with smooth quintic blends, like the toolbox's mstraj);
 * in Cartesian space the pen follows straight segments between the points (viaPathCartesian).
 *
 * Timing: 'auto' runs each segment at the servos' speed with blends long enough for their
 * acceleration; a fixed duration is shared out between the segments by their length. The blends
 * cut the corners: the path passes near, not through, the inner via points.
 *
 * Every path returned as ok has passed checkTrajectory (ranges, speeds, accelerations, steps and
 * changes of speed between samples, from and to rest). One that does not is refused with the
 * message; with a fixed duration the refusal carries the shortest duration that fits (the same
 * path planned again, longer: stretch to fit). An 'auto' path whose blends still ask too much
 * (a Cartesian path's fixed 0.2 s blends near a singular pose) is stretched in time as a whole
 * (segments and blends longer by the same factor) until it fits.
 */
import type { ArmModel, JointVector, Pose } from '../arm';
import { forward, solve, type ElbowPreference } from '../kinematics';
import {
  MAX_DURATION_S,
  checkTrajectory,
  scaledCtraj,
  stretchToFit,
  viaPath,
  viaPathCartesian,
  violationMessage,
  type Feasible,
  type TrajectoryN,
} from '../trajectory';
import { InputError, describeValue } from '../errors';
import {
  PAGE_LONGEST,
  timingProblem,
  type MoveRequest,
  type PathPoint,
  type PlanFailure,
  type PlanResult,
} from './plan';

const fmt = (v: number) => String(+v.toFixed(1));
/** Blend time at each via point for Cartesian paths, s. */
const CARTESIAN_BLEND_S = 0.2;

/** IK for every via point in order; the first failure names the point. */
export function solveVias(
  arm: ArmModel,
  from: JointVector,
  vias: readonly Pose[],
  elbow: ElbowPreference,
): { ok: true; qs: JointVector[] } | { ok: false; message: string } {
  const qs: JointVector[] = [];
  let prev = from;
  for (const [i, p] of vias.entries()) {
    const r = solve(arm, p, { current: prev, prefer: elbow, strictElbow: elbow !== 'nearest' });
    if (!r.ok)
      return {
        ok: false,
        message: `via point ${i + 1} (${fmt(p.x)}, ${fmt(p.y)} cm, ${fmt((p.phi * 180) / Math.PI)} deg): ${r.message}`,
      };
    qs.push(r.q);
    prev = r.q;
  }
  return { ok: true, qs };
}

/** Share a total duration between segments in proportion to their lengths (at least one period each). */
function shareDuration(total: number, lengths: readonly number[], dt: number): number[] {
  const sum = lengths.reduce((a, b) => a + b, 0);
  return lengths.map((l) => Math.max(dt, sum > 0 ? (total * l) / sum : total / lengths.length));
}

function penOf(arm: ArmModel, q: readonly (readonly number[])[]): PathPoint[] {
  return q.map((row) => {
    const p = forward(arm, row as unknown as JointVector);
    return { x: p.x, y: p.y };
  });
}

/** A via path as a function of its total duration, and the duration to plan it at first. */
interface ViaShape {
  readonly generate: (T: number) => ViaPlan | string;
  readonly T0: number;
}

interface ViaPlan {
  readonly traj: TrajectoryN;
  readonly pen: PathPoint[];
}

/**
 * Joint space: a fixed duration T is shared between the segments by their largest joint travel;
 * 'auto' runs each segment at the servos' speed with blends for their acceleration (T0 = 1), and
 * generate(k) plans it with those limits divided by k and k^2: the same path, k times slower.
 */
function jointShape(arm: ArmModel, pts: readonly JointVector[], s: MoveRequest): ViaShape {
  const dt = s.periodS;
  const penOfTraj = (traj: TrajectoryN): ViaPlan => ({ traj, pen: penOf(arm, traj.q) });
  if (s.duration === 'auto') {
    return {
      T0: 1,
      generate: (k) =>
        penOfTraj(
          viaPath(pts, {
            dt,
            qdmax: arm.maxSpeed.map((v) => v / k),
            qddmax: arm.maxAccel.map((a) => a / (k * k)),
          }),
        ),
    };
  }
  const travel = pts.slice(1).map((q, i) => Math.max(...q.map((v, j) => Math.abs(v - pts[i]![j]!))));
  return {
    T0: s.duration,
    generate: (T) =>
      penOfTraj(viaPath(pts, { dt, qddmax: arm.maxAccel, tsegment: shareDuration(T, travel, dt) })),
  };
}

/**
 * Cartesian space: straight segments of the pen with CARTESIAN_BLEND_S blends. A fixed duration T
 * is shared by the pen's travel; 'auto' times each segment as the fastest rest-to-rest line
 * (scaledCtraj, quintic) and generate(T) scales those times and the blend by T / T0.
 */
function cartesianShape(
  arm: ArmModel,
  from: JointVector,
  vias: readonly Pose[],
  elbow: ElbowPreference,
  s: MoveRequest,
): ViaShape | { ok: false; message: string } {
  const dt = s.periodS;
  const poses = [forward(arm, from), ...vias];
  const follow = { current: from, ...(elbow !== 'nearest' ? { elbow } : {}) };
  const plan = (tsegment: number[], tacc: number): ViaPlan | string => {
    const r = viaPathCartesian(arm, poses, { ...follow, dt, tsegment, tacc });
    if (!r.ok) return `the path through the via points cannot be followed: ${r.reason}`;
    return { traj: r.traj, pen: r.poses.map((p) => ({ x: p.x, y: p.y })) };
  };
  if (s.duration === 'auto') {
    const tsegment: number[] = [];
    let q = from;
    for (let i = 1; i < poses.length; i++) {
      const seg = scaledCtraj(arm, poses[i - 1]!, poses[i]!, { current: q, profile: 'quintic', dt });
      if (!seg.ok) return { ok: false, message: `segment to via point ${i}: ${seg.reason}` };
      tsegment.push(seg.tf ?? dt);
      q = seg.q[seg.q.length - 1]! as unknown as JointVector;
    }
    const T0 = tsegment.reduce((a, b) => a + b, 0);
    return {
      T0,
      generate: (T) =>
        plan(
          tsegment.map((x) => (x * T) / T0),
          (CARTESIAN_BLEND_S * T) / T0,
        ),
    };
  }
  const lengths = poses.slice(1).map((p, i) => Math.hypot(p.x - poses[i]!.x, p.y - poses[i]!.y));
  return { T0: s.duration, generate: (T) => plan(shareDuration(T, lengths, dt), CARTESIAN_BLEND_S) };
}

/**
 * A plan generator that keeps to the page's bound on one move. A fixed duration is at most
 * MAX_DURATION_S already (the duration field's range, and stretchToFit's maxDuration; the path
 * lasts its end blends longer); an 'auto' path (T is then a slow-down factor, not seconds) longer
 * than MAX_DURATION_S is refused in the page's words. So is a path the library refuses for too
 * many samples: its words name viaPath's options (qdmax, tsegment), which the page does not show.
 */
function withinPage(generate: ViaShape['generate'], auto: boolean): ViaShape['generate'] {
  const advice = auto ? 'use fewer or nearer via points' : 'choose a shorter duration';
  const words = (T: number | null) =>
    `the path through the via points would last ${T === null ? `more than ${MAX_DURATION_S}` : +T.toFixed(2)} s, ` +
    `and a move may last at most ${MAX_DURATION_S} s (5 minutes): ${advice}`;
  return (T) => {
    let plan: ViaPlan | string;
    try {
      plan = generate(T);
    } catch (e) {
      // viaPath's sample bound (MAX_SAMPLES): "the via path would have N samples (...)".
      if (e instanceof InputError && /^the via path would have \S+ samples/.test(e.message))
        return words(null);
      throw e;
    }
    if (typeof plan === 'string' || !auto) return plan;
    const tf = plan.traj.t[plan.traj.t.length - 1]!;
    return tf > MAX_DURATION_S + 1e-9 ? words(tf) : plan;
  };
}

/** A refusal of bad arguments: the same shape as planMove's, never a throw. */
function refusal(e: unknown): PlanFailure {
  if (e instanceof InputError)
    return { ok: false, message: e.message, ...(e.field ? { field: e.field } : {}) };
  return { ok: false, message: e instanceof Error ? e.message : String(e) };
}

/**
 * Plan from `from` through the via points (the last is the goal), in the panel's space.
 * Never throws: bad arguments (a list that is not an array of poses, bad joints or settings) are
 * refused as planMove refuses them, `{ ok: false, message, field? }`.
 */
export function planViaMove(
  arm: ArmModel,
  from: JointVector,
  vias: readonly Pose[],
  elbow: ElbowPreference,
  s: MoveRequest,
): PlanResult {
  try {
    if (!Array.isArray(vias))
      return {
        ok: false,
        message: `the via points must be a list of poses {x, y (cm), phi (rad)}, got ${describeValue(vias)}`,
        field: 'vias',
      };
    if (vias.length === 0)
      return { ok: false, message: 'the via-point list is empty: add at least one point', field: 'vias' };
    const bad = timingProblem(s);
    if (bad) return bad;
    const solved = solveVias(arm, from, vias, elbow);
    if (!solved.ok) return { ...solved, field: 'target' };
    const raw =
      s.space === 'joint'
        ? jointShape(arm, [from, ...solved.qs], s)
        : cartesianShape(arm, from, vias, elbow, s);
    if ('ok' in raw) return raw;
    const shape: ViaShape = { T0: raw.T0, generate: withinPage(raw.generate, s.duration === 'auto') };
    let plan = shape.generate(shape.T0);
    if (typeof plan === 'string') return { ok: false, message: plan, field: 'duration' };
    const c = checkTrajectory(arm, plan.traj);
    let check: Feasible;
    if (c.ok) check = c;
    else {
      if (c.shortest === null) return { ok: false, message: c.message, field: 'duration', violation: c };
      const k = c.shortest / c.duration;
      const stretched = stretchToFit(shape.generate, arm, shape.T0 * k, {
        dt: s.periodS,
        maxDuration: MAX_DURATION_S,
      });
      if (s.duration !== 'auto' || !stretched.ok) {
        const shortest = stretched.ok && s.duration !== 'auto' ? +stretched.duration.toFixed(6) : null;
        // The duration the user typed (the path lasts a blend longer).
        const asked = s.duration === 'auto' ? c.duration : s.duration;
        return {
          ok: false,
          message: violationMessage(
            { ...c, duration: asked },
            shortest,
            stretched.ok || stretched.atLongest ? PAGE_LONGEST : undefined,
          ),
          field: 'duration',
          violation: c,
          ...(shortest !== null ? { shortest } : {}),
        };
      }
      plan = stretched.plan;
      check = stretched.check;
    }
    const traj = plan.traj;
    const last = traj.q[traj.q.length - 1]! as unknown as JointVector;
    return {
      ok: true,
      move: {
        space: 'via',
        profile: s.profile,
        from,
        to: last,
        target: forward(arm, last),
        traj,
        pen: plan.pen,
        duration: traj.t[traj.t.length - 1]!,
        phases: traj.phases ?? [],
        speedRange: null,
        periodS: s.periodS,
        check,
      },
    };
  } catch (e) {
    return refusal(e);
  }
}
