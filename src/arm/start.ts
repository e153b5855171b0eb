/**
 * Joints a user gives as where the arm starts (the command line's `--start-joints`, the scripting
 * API's `plan(..., { from })`), in degrees: they must lie within the arm's ranges, as the planner
 * never starts a plan from a pose the servos cannot hold. One check and one message for both, so
 * the same bad start is refused in the same words everywhere.
 */
import type { ArmModel } from './model';
import { deg, toDeg } from './units';

/** A start on a limit, given in degrees, is on it: this much (rad) past it is the conversion's rounding. */
const LIMIT_SLACK_RAD = 1e-9;

const shown = (rad: number) => String(+toDeg(rad).toFixed(2));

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
  for (let j = 0; j < 3; j++) {
    const [min, max] = arm.limits[j]!;
    const q = deg(jointsDeg[j]!);
    if (!(q >= min - LIMIT_SLACK_RAD && q <= max + LIMIT_SLACK_RAD))
      return (
        `${field}: θ${j + 1} = ${jointsDeg[j]}° is outside its range on the arm “${arm.name}”: ` +
        `allowed ${shown(min)}° to ${shown(max)}°`
      );
  }
  return null;
}
