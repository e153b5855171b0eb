/**
 * Teach: a step from where the arm is, as the Program panel records it after a drag, a slider
 * move or jogging a relaxed arm by hand. The joints (rad) become page units, rounded to what a
 * student reads (0.01 cm, 0.01°): a joint step keeps the angles; a move or a line keeps the pen
 * pose and the elbow the arm had, so replaying it goes back to the same configuration.
 */
import type { Chain, JointVector } from '../arm/model';
import { toDeg } from '../arm/units';
import { forward } from '../kinematics/forward';
import type { ElbowPreference } from '../kinematics/elbow';
import type { JointsStep, LineStep, MoveStep, PagePose } from './types';

export type TeachKind = 'move' | 'line' | 'joints';
export const TEACH_KINDS: readonly TeachKind[] = Object.freeze(['move', 'line', 'joints']);

/** Below this |sin θ2| the two elbow branches are one (stretched or folded): either will do. */
const MERGED_SIN = 1e-3;

const round2 = (v: number) => {
  const r = Math.round(v * 100) / 100;
  return r === 0 ? 0 : r;
};

/** The pen pose of joints q in page units (cm, degrees), rounded to 0.01. */
export function pagePoseOf(chain: Chain, q: JointVector): PagePose {
  const p = forward(chain, q);
  return { x: round2(p.x), y: round2(p.y), phi: round2(toDeg(p.phi)) };
}

/** The elbow branch joints q are on ('up': θ2 < 0), or 'nearest' where the branches meet. */
export function elbowOf(q: JointVector): ElbowPreference {
  if (Math.abs(Math.sin(q[1])) < MERGED_SIN) return 'nearest';
  return q[1] < 0 ? 'up' : 'down';
}

/** The step Teach adds for joints q. Throws nothing: q is the arm's own (finite) state. */
export function teachStep(chain: Chain, q: JointVector, kind: TeachKind): MoveStep | LineStep | JointsStep {
  if (kind === 'joints') return { kind, q: [round2(toDeg(q[0])), round2(toDeg(q[1])), round2(toDeg(q[2]))] };
  const elbow = elbowOf(q);
  return { kind, pose: pagePoseOf(chain, q), ...(elbow === 'nearest' ? {} : { elbow }) };
}
