/**
 * Trajectories for the 3R arm, after the Robotics Toolbox's trajectory module: cubic, quintic and
 * LSPB (trapezoidal) profiles, multi-joint jtraj, Cartesian straight lines (ctraj, or linePath then
 * followPath for any sampled pen path), via-point paths (viaPath, like mstraj) and time scaling to
 * the servos' speed and acceleration limits.
 * Every generator returns plain data {t, q, qd, qdd}: time-major, seconds from 0, radians / cm.
 */
export type { Phase, Trajectory1, TrajectoryN, Profile } from './types';
export { PROFILES, PROFILE_TABLE, checkProfile, isProfile, profileEntry } from './profiles';
export type { ProfileEntry, ProfileName, BoundaryName } from './profiles';
export { scurveOptimal, scurveFixed, evalScurve } from './scurve';
export type { ScurveProfile, JerkLimits, JerkPhase } from './scurve';
export { time, timeVector, fixedRateDuration } from './time';
export { cubic } from './cubic';
export type { CubicOptions } from './cubic';
export { quintic } from './quintic';
export type { QuinticOptions } from './quintic';
export { lspb, trapezoidal, lspbProfile, lspbSpeedRange } from './lspb';
export type { LspbOptions, LspbProfile } from './lspb';
export { jtraj } from './jtraj';
export type { JtrajOptions } from './jtraj';
export { ctraj, linePath } from './ctraj';
export type { CtrajOptions, PathParameter } from './ctraj';
export { followPath } from './follow';
export type { CartesianPath, CartesianResult, FollowChain, FollowOptions, FollowFailure } from './follow';
export { minDuration, timing, scaledJtraj, scaledCtraj, stretchToFit } from './scale';
export { checkTrajectory, checkSetpoints, violationMessage } from './feasibility';
export type {
  Feasibility,
  Feasible,
  Violation,
  ViolationKind,
  JointBounds,
  FeasibilityOptions,
} from './feasibility';
export {
  MIN_PERIOD_S,
  MAX_PERIOD_S,
  MAX_DURATION_S,
  MAX_SAMPLES,
  longestSampled,
  durationProblem,
  checkDuration,
  checkPeriod,
} from './bounds';
export type {
  JointLimits,
  MinDurationOptions,
  MoveTiming,
  ScaledOptions,
  ScaledCtrajOptions,
  StretchOptions,
  Stretched,
} from './scale';
export { viaPath, viaPathCartesian } from './via';
export type { ViaOptions, ViaTrajectory, CartesianViaOptions } from './via';
