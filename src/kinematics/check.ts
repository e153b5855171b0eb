/** Input checks shared by the kinematics functions (cheap enough for the hot paths). */
import { InputError, describeValue } from '../errors';
import type { JointVector, Pose } from '../arm/model';

/** Throws unless `q` is 3 finite joint angles (radians). */
export function checkJoints(q: JointVector, name = 'q'): void {
  if (q == null || (q as ArrayLike<number>).length !== 3) {
    const len =
      q != null && typeof (q as ArrayLike<number>).length === 'number' ? ` of length ${q.length}` : '';
    throw new InputError(
      `${name} must be 3 finite joint angles [theta1, theta2, theta3] in radians, got ${describeValue(q)}${len}`,
      name,
    );
  }
  const a = q[0],
    b = q[1],
    c = q[2];
  if (Number.isFinite(a) && Number.isFinite(b) && Number.isFinite(c)) return;
  for (let i = 0; i < 3; i++) {
    if (!Number.isFinite(q[i])) {
      throw new InputError(
        `${name}[${i}] (theta${i + 1}) must be a finite angle in radians, got ${describeValue(q[i])}`,
        `${name}[${i}]`,
      );
    }
  }
}

/** Throws unless `pose` is {x, y (cm), phi (rad)} of finite numbers. */
export function checkPose(pose: Pose, name = 'pose'): void {
  if (pose == null || typeof pose !== 'object') {
    throw new InputError(`${name} must be {x, y (cm), phi (rad)}, got ${describeValue(pose)}`, name);
  }
  if (Number.isFinite(pose.x) && Number.isFinite(pose.y) && Number.isFinite(pose.phi)) return;
  for (const k of ['x', 'y', 'phi'] as const) {
    if (!Number.isFinite(pose[k])) {
      const unit = k === 'phi' ? 'angle in radians' : 'position in cm';
      throw new InputError(
        `${name}.${k} must be a finite ${unit}, got ${describeValue(pose[k])}`,
        `${name}.${k}`,
      );
    }
  }
}
