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
 */
import type { ArmModel, JointVector, Pose } from '../arm';
import { forward, solve, type ElbowPreference } from '../kinematics';
import { scaledCtraj, viaPath, viaPathCartesian, type TrajectoryN } from '../trajectory';
import { InputError } from '../errors';
import type { MoveSettings, PathPoint, PlanResult } from './plan';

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
    const r = solve(arm, p, { current: prev, prefer: elbow });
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

/** Plan from `from` through the via points (the last is the goal), in the panel's space. */
export function planViaMove(
  arm: ArmModel,
  from: JointVector,
  vias: readonly Pose[],
  elbow: ElbowPreference,
  s: MoveSettings,
): PlanResult {
  if (vias.length === 0) return { ok: false, message: 'the via-point list is empty: add at least one point' };
  const solved = solveVias(arm, from, vias, elbow);
  if (!solved.ok) return solved;
  try {
    let traj: TrajectoryN;
    let pen: PathPoint[];
    if (s.space === 'joint') {
      const pts = [from, ...solved.qs];
      const travel = pts.slice(1).map((q, i) => Math.max(...q.map((v, j) => Math.abs(v - pts[i]![j]!))));
      traj = viaPath(pts, {
        dt: s.periodS,
        qddmax: arm.maxAccel,
        ...(s.duration === 'auto'
          ? { qdmax: arm.maxSpeed }
          : { tsegment: shareDuration(s.duration, travel, s.periodS) }),
      });
      pen = penOf(arm, traj.q);
    } else {
      const poses = [forward(arm, from), ...vias];
      const follow = { current: from, ...(elbow !== 'nearest' ? { elbow } : {}) };
      let tsegment: number[];
      if (s.duration === 'auto') {
        tsegment = [];
        let q = from;
        for (let i = 1; i < poses.length; i++) {
          const seg = scaledCtraj(arm, poses[i - 1]!, poses[i]!, {
            current: q,
            profile: 'quintic',
            dt: s.periodS,
          });
          if (!seg.ok) return { ok: false, message: `segment to via point ${i}: ${seg.reason}` };
          tsegment.push(seg.tf ?? s.periodS);
          q = seg.q[seg.q.length - 1]! as unknown as JointVector;
        }
      } else {
        const lengths = poses.slice(1).map((p, i) => Math.hypot(p.x - poses[i]!.x, p.y - poses[i]!.y));
        tsegment = shareDuration(s.duration, lengths, s.periodS);
      }
      const r = viaPathCartesian(arm, poses, { ...follow, dt: s.periodS, tsegment, tacc: CARTESIAN_BLEND_S });
      if (!r.ok)
        return { ok: false, message: `the path through the via points cannot be followed: ${r.reason}` };
      traj = r.traj;
      pen = r.poses.map((p) => ({ x: p.x, y: p.y }));
    }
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
        pen,
        duration: traj.t[traj.t.length - 1]!,
        phases: traj.phases ?? [],
        speedRange: null,
        periodS: s.periodS,
      },
    };
  } catch (e) {
    return { ok: false, message: e instanceof InputError || e instanceof Error ? e.message : String(e) };
  }
}
