/**
 * Where `arm3r plan` and `arm3r write` start the arm: at its home, as the page does when it opens,
 * or at the joints given with `--start-joints` (degrees), as the page does once the arm has been
 * moved there. The joints must lie within the arm's ranges (the planner never starts a plan from
 * a pose the servos cannot hold); one outside is bad usage, named with its value and range.
 */
import { deg, toDeg, type ArmModel, type JointVector } from '../src/arm';
import { usage } from './exit-codes';

/** A start on a limit, given in degrees, is on it: this much (rad) past it is the conversion's rounding. */
const LIMIT_SLACK_RAD = 1e-9;

const shown = (rad: number) => String(+toDeg(rad).toFixed(2));

/**
 * The start joints (rad): `jointsDeg` when given and within `arm`'s ranges, else the arm's home.
 * @throws CliError (bad usage, exit 2) naming the joint, its value and the allowed range
 */
export function startJoints(arm: ArmModel, jointsDeg: readonly number[] | undefined): JointVector {
  if (!jointsDeg) return arm.home;
  const q = jointsDeg.map(deg);
  for (let j = 0; j < 3; j++) {
    const [min, max] = arm.limits[j]!;
    if (!(q[j]! >= min - LIMIT_SLACK_RAD && q[j]! <= max + LIMIT_SLACK_RAD))
      throw usage(
        `--start-joints: θ${j + 1} = ${jointsDeg[j]}° is outside its range on the arm “${arm.name}”: ` +
          `allowed ${shown(min)}° to ${shown(max)}°`,
      );
  }
  return [q[0]!, q[1]!, q[2]!];
}
