/**
 * A faster {@link wrapAngle} for the angles the kinematics hot paths make (sums of joint angles,
 * at most a turn or so outside (-pi, pi]), with the same result bit for bit.
 */
import { TWO_PI, wrapAngle } from '../arm/units';

const PI = Math.PI;

/**
 * {@link wrapAngle}(rad) (to (-pi, pi]), bit for bit, without its division and floor when rad is
 * within [-9, 9] (about 1.4 turns either side). There wrapAngle's k = floor((rad + pi) / 2 pi) is
 * 1 for rad in (pi, 9] and -1 for rad in [-9, -pi) (0 at -pi exactly, which it then folds to pi),
 * so its rad - 2 pi k is rad - 2 pi or rad + 2 pi: both exact (Sterbenz), and already in (-pi, pi],
 * so its final fold changes nothing. Anything else goes to wrapAngle itself.
 */
export function wrapNear(rad: number): number {
  if (rad > -PI && rad <= PI) return rad;
  if (rad > PI && rad <= 9) return rad - TWO_PI;
  if (rad <= -PI && rad >= -9) return rad + TWO_PI;
  return wrapAngle(rad);
}
