/**
 * Where `arm3r plan` and `arm3r write` start the arm: at its home, as the page does when it opens,
 * or at the joints given with `--start-joints` (degrees), as the page does once the arm has been
 * moved there. The joints must lie within the arm's ranges (src/arm/start.ts, the check the
 * scripting API's `plan(..., { from })` makes too); one outside is bad usage, named with its value
 * and range.
 */
import { deg, type ArmModel, type JointVector } from '../src/arm';
import { startOutsideRanges } from '../src/arm/start';
import { usage } from './exit-codes';

/**
 * The start joints (rad): `jointsDeg` when given and within `arm`'s ranges, else the arm's home.
 * @throws CliError (bad usage, exit 2) naming the joint, its value and the allowed range
 */
export function startJoints(arm: ArmModel, jointsDeg: readonly number[] | undefined): JointVector {
  if (!jointsDeg) return arm.home;
  const bad = startOutsideRanges(arm, jointsDeg, '--start-joints');
  if (bad) throw usage(bad);
  return [deg(jointsDeg[0]!), deg(jointsDeg[1]!), deg(jointsDeg[2]!)];
}
