/**
 * Following the IK solution continuously from one sample of a Cartesian path to the next. A joint
 * step between samples says little by itself: near a singular pose, or on coarse samples, the
 * joints can turn a long way between two samples and still follow the path smoothly, while a switch
 * of elbow or a joint wrapping through its stops is a jump however finely the path is sampled. So
 * when a step exceeds {@link JUMP_STEP_RAD} the interval is halved: the joints are carried to the
 * pose halfway (the solution within limits nearest them, the rule of every sample), then from
 * there to the end, halving again wherever a step is still larger. The joints so reached at the
 * end are the continuation of the path; a step that is still larger after {@link MAX_HALVINGS}
 * halvings (a billionth of the interval) is a jump: the joints do not converge as the pose does.
 * A pose with no solution within limits is located the same way (the first one along the chord).
 *
 * Between two sample poses the path is taken as the straight chord (x, y and phi linear), which
 * for a Cartesian line is the line itself.
 */
import { IkBranches, pickElbow, type ArmSolver } from '../kinematics';

/** Largest joint step (rad, 1 deg) taken as continuous without looking between the samples. */
export const JUMP_STEP_RAD = Math.PI / 180;
/** Halvings of a sample interval before a step that does not shrink is called a jump. */
export const MAX_HALVINGS = 30;

/** Where the solution breaks between two samples. */
export interface Break {
  /** 'jump': the joints step although the pose does not; 'unreachable' / 'limit': a pose between the samples has no solution within limits. */
  readonly kind: 'jump' | 'unreachable' | 'limit';
  /** Fraction of the sample interval where it breaks, 0..1. */
  readonly at: number;
  /** The joint that steps most there, and its values either side (rad). */
  readonly joint: 0 | 1 | 2;
  readonly from: readonly number[];
  readonly to: readonly number[];
  /** The pose (x, y, phi) where it breaks. */
  readonly pose: readonly [number, number, number];
}

const maxStep = (a: ArrayLike<number>, b: ArrayLike<number>): number =>
  Math.max(Math.abs(b[0]! - a[0]!), Math.abs(b[1]! - a[1]!), Math.abs(b[2]! - a[2]!));

function jointOfMaxStep(a: ArrayLike<number>, b: ArrayLike<number>): 0 | 1 | 2 {
  const d = [0, 1, 2].map((j) => Math.abs(b[j]! - a[j]!));
  return d[0]! >= d[1]! && d[0]! >= d[2]! ? 0 : d[1]! >= d[2]! ? 1 : 2;
}

/** Where the joints reached at the end of the interval, or where the solution breaks. */
export type Track = { readonly ok: true; readonly q: readonly number[] } | ({ readonly ok: false } & Break);

/**
 * Carries the joints qa at pose xa continuously along the chord to pose xb. Poses are [x, y, phi]
 * (cm, rad), joints rad.
 */
export function trackBetween(
  ik: ArmSolver,
  xa: readonly number[],
  qa: readonly number[],
  xb: readonly number[],
): Track {
  // One IK record for the halvings of this interval (each reads it before the next writes it).
  return track(ik, new IkBranches(), xa, qa, 0, xb, 1, 0);
}

function track(
  ik: ArmSolver,
  b: IkBranches,
  xa: readonly number[],
  qa: readonly number[],
  ua: number,
  xb: readonly number[],
  ub: number,
  depth: number,
): Track {
  ik.branchesInto(xb[0]!, xb[1]!, xb[2]!, b, qa);
  const pick = pickElbow(b);
  const src = pick === 'up' ? b.up : b.down;
  const qb = [src[0]!, src[1]!, src[2]!];
  if (pick !== null && maxStep(qa, qb) <= JUMP_STEP_RAD) return { ok: true, q: qb };
  if (depth === MAX_HALVINGS) {
    const pose: [number, number, number] = [xb[0]!, xb[1]!, xb[2]!];
    if (pick === null) {
      return {
        ok: false,
        kind: b.count === 0 ? 'unreachable' : 'limit',
        at: ub,
        joint: 0,
        from: qa,
        to: qa,
        pose,
      };
    }
    return { ok: false, kind: 'jump', at: ub, joint: jointOfMaxStep(qa, qb), from: qa, to: qb, pose };
  }
  // A large step, or no solution at xb: the first half first, so the break reported is the first
  // along the path.
  const xm = [(xa[0]! + xb[0]!) / 2, (xa[1]! + xb[1]!) / 2, (xa[2]! + xb[2]!) / 2];
  const um = (ua + ub) / 2;
  const left = track(ik, b, xa, qa, ua, xm, um, depth + 1);
  return left.ok ? track(ik, b, xm, left.q, um, xb, ub, depth + 1) : left;
}
