/** The arm model: types, presets, validation, units. */
export type { Vec3, JointVector, JointRange, JointRanges, Pose, Chain, ArmModel } from './model';
export {
  PAPER,
  PAPER_PEN_HOLDER,
  PRESETS,
  PRESET_IDS,
  armById,
  MG995_SPEED_RAD_S,
  MG995_ACCEL_RAD_S2,
  MG995_JERK_RAD_S3,
  armJerk,
} from './presets';
export type { PresetId } from './presets';
export {
  validateArm,
  assertArm,
  ensureArm,
  validateChain,
  ensureChain,
  MAX_JOINT_LIMIT_RAD,
} from './validate';
export type { ChainValidation } from './validate';
export type { ArmValidation } from './validate';
export { deg, toDeg, wrapAngle, angleDiff, TWO_PI } from './units';
export { LIMIT_TOL_RAD, withinRange, firstOutside, limitMessage, outsideLimits } from './limits';
export type { LimitedArm } from './limits';
export { InputError } from '../errors';
