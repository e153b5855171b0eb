/**
 * Joints a user gives as where the arm starts (the command line's `--start-joints`, the scripting
 * API's `plan(..., { from })`), in degrees: they must lie within the arm's ranges, as the planner
 * never starts a plan from a pose the servos cannot hold. One check and one message for both, so
 * the same bad start is refused in the same words everywhere.
 */
import type { ArmModel } from './model';
import { deg } from './units';
import { outsideLimits } from './limits';

/**
 * Null when every joint of `jointsDeg` (degrees, finite: checked before) is within `arm`'s range,
 * else the message for the first that is not, prefixed with `field`:
 * `--start-joints: θ2 = 10° is outside its range on the arm “Paper (Table 1)”: allowed -120° to 0°`.
 */
export function startOutsideRanges(
  arm: ArmModel,
  jointsDeg: readonly number[],
  field: string,
): string | null {
  // The one limit check (src/arm/limits.ts): a start on a limit, given in degrees, is on it.
  return outsideLimits(arm, [deg(jointsDeg[0]!), deg(jointsDeg[1]!), deg(jointsDeg[2]!)], field);
}
