/**
 * The curves of the paper's profile figures (Figs 6-9), computed with the trajectory library, and
 * the numbers a student reads off them (peak velocity and when, overshoot, blend time).
 */
import { lspb, quintic, timeVector, type Trajectory1 } from '../trajectory';
import type { ProfileExample, ProfileSeries } from './paper';

export interface ProfileFacts {
  /** Largest |velocity| (per second) and the first time it occurs (s). */
  readonly peakVelocity: number;
  readonly peakVelocityAt: number;
  /** Largest |acceleration| (per second squared). */
  readonly peakAcceleration: number;
  /** Highest and lowest position reached (overshoot shows as max > qf). */
  readonly maxPosition: number;
  readonly minPosition: number;
  /** Velocity at the start and at the end (per second). */
  readonly startVelocity: number;
  readonly endVelocity: number;
  readonly endPosition: number;
  /** LSPB only: blend time tb (s) and the cruise velocity V used (per second). */
  readonly blendTime?: number;
  readonly cruiseVelocity?: number;
}

export interface ProfileCurve {
  readonly label: string;
  readonly traj: Trajectory1;
  readonly facts: ProfileFacts;
}

function curve(ex: ProfileExample, s: ProfileSeries): Trajectory1 {
  const t = timeVector(ex.tf, ex.samples);
  if (ex.profile === 'quintic') return quintic(ex.q0, ex.qf, t, { qd0: s.qd0 ?? 0, qdf: s.qdf ?? 0 });
  return lspb(ex.q0, ex.qf, t, s.V === undefined ? {} : { V: s.V });
}

function factsOf(tr: Trajectory1): ProfileFacts {
  let peakV = 0,
    peakVAt = 0,
    peakA = 0;
  for (let k = 0; k < tr.t.length; k++) {
    const v = Math.abs(tr.qd[k]!);
    if (v > peakV * (1 + 1e-12)) {
      peakV = v;
      peakVAt = tr.t[k]!;
    }
    peakA = Math.max(peakA, Math.abs(tr.qdd[k]!));
  }
  const n = tr.t.length - 1;
  return {
    peakVelocity: peakV,
    peakVelocityAt: peakVAt,
    peakAcceleration: peakA,
    maxPosition: Math.max(...tr.q),
    minPosition: Math.min(...tr.q),
    startVelocity: tr.qd[0]!,
    endVelocity: tr.qd[n]!,
    endPosition: tr.q[n]!,
    ...(tr.blendTime !== undefined ? { blendTime: tr.blendTime } : {}),
    ...(tr.V !== undefined ? { cruiseVelocity: tr.V } : {}),
  };
}

/** Every curve of a profile figure with its read-off numbers. */
export function profileCurves(ex: ProfileExample): ProfileCurve[] {
  return ex.series.map((s) => {
    const traj = curve(ex, s);
    return { label: s.label, traj, facts: factsOf(traj) };
  });
}
