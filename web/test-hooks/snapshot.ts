/** A plain, read-only snapshot of the app state in degrees and cm, for the e2e test hook. */
import type { AppState } from '../state/app';

const R2D = 180 / Math.PI;
const deg = (q: readonly number[] | null) => (q ? q.map((v) => v * R2D) : null);

export function snapshot(s: AppState) {
  return {
    arm: s.arm.name,
    link: s.link.state,
    pen: s.link.pen,
    qDeg: deg(s.q)!,
    commandedDeg: deg(s.commanded),
    target: { x: s.target.x, y: s.target.y, phiDeg: s.target.phi * R2D },
    targetOk: s.targetCheck.ok,
    targetQDeg: s.targetCheck.ok ? deg(s.targetCheck.q) : null,
    targetMessage: s.targetCheck.ok ? null : s.targetCheck.message,
    plan: s.plan
      ? {
          space: s.plan.space,
          profile: s.plan.profile,
          duration: s.plan.duration,
          samples: s.plan.traj.t.length,
          toDeg: deg(s.plan.to),
          phases: s.plan.phases.map((p) => ({ name: p.name, t0: p.t0, t1: p.t1 })),
          pen: Array.from(s.plan.pen.x, (x, i) => ({ x, y: s.plan!.pen.y[i]! })),
          /** How the samples came: in columns (typed arrays), as the worker hands them over. */
          columns: [
            s.plan.traj.t,
            ...s.plan.traj.q,
            ...s.plan.traj.qd,
            ...s.plan.traj.qdd,
            s.plan.pen.x,
            s.plan.pen.y,
          ].every((c) => c instanceof Float64Array && c.length === s.plan!.traj.t.length),
        }
      : null,
    planMessage: s.planMessage,
    playback: { ...s.playback },
    trace: s.trace.map((p) => ({ x: p.x, y: p.y })),
    job: s.job ? { ...s.job } : null,
    errors: [...s.errors],
  };
}
