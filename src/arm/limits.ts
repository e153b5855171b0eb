/**
 * The joint-limit check: one tolerance and one message, used by every caller that asks "is this
 * joint within its range?" (the planner's goal and samples, the trajectory check, IK, the
 * command-line and scripting start joints, writing's start, the connections before a byte is sent,
 * the arm model's home).
 *
 * The tolerance, {@link LIMIT_TOL_RAD} = 1e-6 rad (0.00006°, a thousandth of a servo's 0.1°
 * resolution), absorbs rounding only: degrees written with 12 digits and read back, a joint that
 * IK brings by whole turns into its range, a trajectory sample on the limit. IK counts a solution
 * within this of a limit as within it, so every later check must accept it too, or a target the
 * page shows as reachable would be refused when planned.
 */
import type { JointRanges, JointVector } from './model';
import { toDeg } from './units';

/** A joint at most this far (rad) past a limit is on it. */
export const LIMIT_TOL_RAD = 1e-6;

/** True when v (rad) lies in [lo, hi] within {@link LIMIT_TOL_RAD}; false for NaN. */
export function withinRange(v: number, lo: number, hi: number): boolean {
  return v >= lo - LIMIT_TOL_RAD && v <= hi + LIMIT_TOL_RAD;
}

/** What the check needs of an arm: its ranges, and its name for the message. */
export interface LimitedArm {
  readonly name: string;
  readonly limits: JointRanges;
}

const shown = (rad: number) => String(+toDeg(rad).toFixed(2));

/**
 * The message for joint j of q outside its range, prefixed with the field that holds q:
 * `target: θ2 = 10° is outside its range on the arm “Paper (Table 1)”: allowed -120° to 0°`.
 */
export function limitMessage(arm: LimitedArm, field: string, j: number, v: number): string {
  const [min, max] = arm.limits[j]!;
  return (
    `${field}: θ${j + 1} = ${shown(v)}° is outside its range on the arm “${arm.name}”: ` +
    `allowed ${shown(min)}° to ${shown(max)}°`
  );
}

/** The first joint of q (rad) outside its range, or -1. */
export function firstOutside(arm: LimitedArm, q: JointVector | readonly number[]): number {
  for (let j = 0; j < 3; j++) {
    const [min, max] = arm.limits[j]!;
    if (!withinRange(q[j]!, min, max)) return j;
  }
  return -1;
}

/** Null when every joint of q (rad) is within its range, else {@link limitMessage} for the first. */
export function outsideLimits(
  arm: LimitedArm,
  q: JointVector | readonly number[],
  field: string,
): string | null {
  const j = firstOutside(arm, q);
  return j < 0 ? null : limitMessage(arm, field, j, q[j]!);
}
