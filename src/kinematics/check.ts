/**
 * Input checks shared by the kinematics functions. Each is a few compares on good input; the
 * message, which names the field, the value and what is allowed, is built only on bad input.
 */
import { InputError, describeValue } from '../errors';
import type { JointVector, Pose } from '../arm/model';

/** Throws unless `q` is 3 finite joint angles (radians). */
export function checkJoints(q: JointVector, name = 'q'): void {
  if (
    q != null &&
    (q as ArrayLike<number>).length === 3 &&
    Number.isFinite(q[0]) &&
    Number.isFinite(q[1]) &&
    Number.isFinite(q[2])
  ) {
    return;
  }
  badJoints(q, name);
}

function badJoints(q: JointVector, name: string): never {
  if (q == null || (q as ArrayLike<number>).length !== 3) {
    const len =
      q != null && typeof (q as ArrayLike<number>).length === 'number' ? ` of length ${q.length}` : '';
    throw new InputError(
      `${name} must be 3 finite joint angles [theta1, theta2, theta3] in radians, got ${describeValue(q)}${len}`,
      name,
    );
  }
  // The first entry that is not finite (one is: the fast check refused q).
  const i = !Number.isFinite(q[0]) ? 0 : !Number.isFinite(q[1]) ? 1 : 2;
  throw new InputError(
    `${name}[${i}] (theta${i + 1}) must be a finite angle in radians, got ${describeValue(q[i])}`,
    `${name}[${i}]`,
  );
}

/** Throws unless `pose` is {x, y (cm), phi (rad)} of finite numbers. */
export function checkPose(pose: Pose, name = 'pose'): void {
  if (
    pose != null &&
    typeof pose === 'object' &&
    Number.isFinite(pose.x) &&
    Number.isFinite(pose.y) &&
    Number.isFinite(pose.phi)
  ) {
    return;
  }
  badPose(pose, name);
}

function badPose(pose: Pose, name: string): never {
  if (pose == null || typeof pose !== 'object') {
    throw new InputError(`${name} must be {x, y (cm), phi (rad)}, got ${describeValue(pose)}`, name);
  }
  // The first field that is not finite (one is: the fast check refused the pose).
  const k = !Number.isFinite(pose.x) ? 'x' : !Number.isFinite(pose.y) ? 'y' : 'phi';
  const unit = k === 'phi' ? 'angle in radians' : 'position in cm';
  throw new InputError(
    `${name}.${k} must be a finite ${unit}, got ${describeValue(pose[k])}`,
    `${name}.${k}`,
  );
}
