/**
 * Kinematics of the 3R planar arm: DH transforms, forward kinematics, closed-form inverse
 * kinematics with both elbows, limits and singularities, the Jacobian and the workspace.
 * Every function takes a plain chain `{ links, limits? }` (an ArmModel is one).
 * Units: cm and radians. Matrices are column-major (three.js `Matrix4.elements` order).
 */
export type { Mat4 } from './mat4';
export { dhTransform, identity, multiply, at } from './mat4';
export { forward, forwardInto, forwardFrames } from './forward';
export { inverse, chooseSolution, solve, describeViolation } from './inverse';
export { ArmSolver } from './solver';
export type {
  LimitViolation,
  IkSolution,
  IkSteps,
  IkResult,
  IkOptions,
  ChooseOptions,
  SolveOptions,
  SolveResult,
} from './inverse';
export { IkBranches, solveBranches } from './branches';
export type { Reach, BranchOptions } from './branches';
export { ELBOWS, ELBOW_PREFERENCES, elbowOf, pickElbow, elbowsInRange } from './elbow';
export type { Elbow, ElbowPreference, BranchFacts } from './elbow';
export { checkJoints, checkPose } from './check';
export { checkPreference } from './elbow';
export { jacobian, manipulability, isSingular } from './jacobian';
export { sampleWorkspace } from './workspace';
export type { WorkspaceOptions, WorkspaceGrid } from './workspace';
export type { Chain, JointRanges } from '../arm/model';
export { deg, toDeg, wrapAngle, angleDiff, TWO_PI } from '../arm/units';
export { InputError } from '../errors';
