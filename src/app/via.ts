/**
 * Via-point moves for the page: from the current joint angles through a list of pen poses, the
 * last one being the goal. Every via point is solved with IK (the branch nearest the previous
 * point, or the elbow asked for), then the joint path is planned through them.
 */
import type { ArmModel, JointVector, Pose } from '../arm';
import { forwardInto, solve } from '../kinematics';
import {
  planJointMove,
  type ElbowChoice,
  type MoveSettings,
  type PlanResult,
  type PlannedMove,
} from './plan';
import type { Phase } from '../trajectory';

const fmt = (v: number) => String(+v.toFixed(1));

/** IK for every via point in order; the first failure names the point. */
export function solveVias(
  arm: ArmModel,
  from: JointVector,
  vias: readonly Pose[],
  elbow: ElbowChoice,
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

/**
 * Plan through the via points: one joint-space segment per via point with the panel's profile
 * (each segment rest to rest, so every via point is reached exactly), joined into one trajectory.
 */
export function planViaMove(
  arm: ArmModel,
  from: JointVector,
  vias: readonly Pose[],
  elbow: ElbowChoice,
  s: MoveSettings,
): PlanResult {
  if (vias.length === 0) return { ok: false, message: 'the via-point list is empty: add at least one point' };
  const solved = solveVias(arm, from, vias, elbow);
  if (!solved.ok) return solved;
  const t: number[] = [];
  const q: number[][] = [];
  const qd: number[][] = [];
  const qdd: number[][] = [];
  const pen: { x: number; y: number }[] = [];
  const phases: Phase[] = [];
  let t0 = 0;
  let prev = from;
  const segSettings: MoveSettings = {
    ...s,
    space: 'joint',
    qd0: [0, 0, 0],
    qdf: [0, 0, 0],
    qdd0: [0, 0, 0],
    qddf: [0, 0, 0],
  };
  let last: PlannedMove | null = null;
  for (const [i, qv] of solved.qs.entries()) {
    const r = planJointMove(arm, prev, qv, segSettings);
    if (!r.ok) return { ok: false, message: `segment to via point ${i + 1}: ${r.message}` };
    const m = r.move;
    const skip = i === 0 ? 0 : 1;
    for (let k = skip; k < m.traj.t.length; k++) {
      t.push(t0 + m.traj.t[k]!);
      q.push(m.traj.q[k]!);
      qd.push(m.traj.qd[k]!);
      qdd.push(m.traj.qdd[k]!);
      pen.push(m.pen[k]!);
    }
    for (const p of m.phases) phases.push({ ...p, t0: p.t0 + t0, t1: p.t1 + t0 });
    phases.push({ name: 'segment', t0, t1: t0 + m.duration });
    t0 += m.duration;
    prev = qv;
    last = m;
  }
  const f = new Float64Array(3);
  forwardInto(arm, prev, f);
  return {
    ok: true,
    move: {
      space: 'via',
      profile: s.profile,
      from,
      to: prev,
      target: { x: f[0]!, y: f[1]!, phi: f[2]! },
      traj: { t, q, qd, qdd, source: 'via', phases },
      pen,
      duration: t0,
      phases,
      speedRange: last?.speedRange ?? null,
      periodS: s.periodS,
    },
  };
}
