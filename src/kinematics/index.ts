/**
 * Kinematics of the 3R planar arm: DH transforms, forward kinematics, closed-form inverse
 * kinematics with both elbows, limits and singularities, the Jacobian and the workspace.
 * Units: cm and radians. Matrices are column-major (three.js `Matrix4.elements` order).
 */
export type { Mat4 } from './mat4';
export { dhTransform, identity, multiply, at } from './mat4';
export { forward, forwardInto, forwardFrames } from './forward';
export {
  inverse,
  chooseSolution,
  solve,
  solveInto,
  describeViolation,
  ikCore,
  IK_BEYOND,
  IK_HOLE,
  IK_SCRATCH_LENGTH,
  REACH_TOL_REL,
  LIMIT_CLAMP_RAD,
  SINGULAR_TOL,
  LIMIT_TOL_RAD,
} from './inverse';
export type {
  Elbow,
  LimitViolation,
  IkSolution,
  IkSteps,
  IkResult,
  IkOptions,
  ChooseOptions,
  SolveOptions,
  SolveResult,
} from './inverse';
export { jacobian, manipulability, isSingular } from './jacobian';
export { sampleWorkspace } from './workspace';
export type { WorkspaceOptions, WorkspaceGrid } from './workspace';
export { deg, toDeg, wrapAngle, angleDiff, TWO_PI } from '../arm/units';
export { InputError } from '../errors';
