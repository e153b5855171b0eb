/**
 * The closed-form IK of one pose, both elbow branches, written into a reusable record with no
 * allocation: the engine under inverse(), solve(), solveInto(), the workspace sampler, the
 * Cartesian follower and the writing checks.
 */
import type { Chain, JointVector } from '../arm/model';
import { wrapAngle } from '../arm/units';
import { InputError, describeValue } from '../errors';
import { checkJoints } from './check';
import type { BranchFacts } from './elbow';
import { chainParams, type ChainParams } from './params';
import { LIMIT_TOL_RAD, currentIn, fitJoint, jointTravel } from './ranges';

/**
 * Relative reach tolerance. A wrist within REACH_TOL_REL * (a1 + a2) of the outer circle
 * r = a1 + a2 (or of the inner circle r = |a1 - a2|), inside or out, is taken as exactly on it:
 * fully stretched (theta2 = 0) or folded (theta2 = pi), one solution. It is about 30 times the
 * rounding of sqrt(w_x^2 + w_y^2), so cos(theta2) of eq 15 never leaves [-1, 1] and the full
 * stretch gives theta2 = 0 exactly, while the pen lands within 1e-14 (a1 + a2), i.e. 2e-13 cm on
 * the paper arm, of the pose asked for.
 */
export const REACH_TOL_REL = 1e-14;

/**
 * Default singularity threshold on |sin theta2|: a solution with |sin theta2| at or below it is
 * flagged `singular` (stretched or folded: the Jacobian loses rank, the two branches meet and
 * joints move fast for small pen motions) and counts as either elbow when one is preferred. The
 * branches are merged into one solution only on the reach circles themselves ({@link REACH_TOL_REL}).
 */
export const SINGULAR_TOL = 1e-6;

/** Where the wrist is: within reach, beyond the outer circle, or inside the inner hole. */
export type Reach = 'reachable' | 'beyond' | 'hole';

/**
 * Both IK branches of one pose, as {@link solveBranches} writes them. Reuse one record in a loop.
 * Joint values are radians, each brought by whole turns into its range when that is possible (the
 * value nearest the current joints when a range holds several), else left at its principal value
 * in (-pi, pi] with the excess recorded.
 */
export class IkBranches implements BranchFacts {
  reach: Reach = 'beyond';
  /** Geometric solutions: 2; 1 on a reach circle (only `down` holds it, theta2 = 0 or pi); 0 when out of reach. */
  count: 0 | 1 | 2 = 0;
  /** Wrist point (eqs 13-14), cm. */
  wx = 0;
  wy = 0;
  /** Wrist distance from the base, cm. */
  r = 0;
  /** cos theta2 of eq 15 before clamping (outside [-1, 1] when out of reach). */
  cosTheta2Raw = 0;
  /** cos theta2 used: +-1 on the reach circles, else eq 15 in its stable form. */
  cosTheta2 = 0;
  /** |sin theta2| (0 on the reach circles and when out of reach). */
  sinTheta2 = 0;
  /** Elbow up (theta2 < 0) and elbow down (theta2 >= 0) joint values, rad. */
  readonly up = new Float64Array(3);
  readonly down = new Float64Array(3);
  /** Per joint: 0 within the range, else rad above max (> 0) or below min (< 0). */
  readonly upExcess = new Float64Array(3);
  readonly downExcess = new Float64Array(3);
  /** The branch exists and every joint is within its range. */
  upOk = false;
  downOk = false;
  /** |sin theta2| at or below the singularity tolerance: the branches (nearly) coincide. */
  merged = false;
  /**
   * Squared joint travel (rad^2) from the current joints to each branch, when both branches qualify
   * (the rule compares travel only then); NaN otherwise and without current joints.
   */
  travelUp = NaN;
  travelDown = NaN;
  /**
   * Scratch: the current joints brought into the ranges ({@link currentIn}), NaN where not known.
   * Kept in the record, not in the module, so each caller's record is its whole working state.
   */
  readonly currentIn = new Float64Array(3);
}

/**
 * Eqs 13-16 for the pen pose (x, y, phi): the wrist point, r, and cos / sin of theta2, into `out`.
 * cos theta2 comes from the distances to the two reach circles rather than from eq 15 directly:
 * ```
 * 1 - c2 = (rMax - r)(rMax + r) / (2 a1 a2),   1 + c2 = (r - rMin)(r + rMin) / (2 a1 a2)
 * ```
 * (rMax = a1 + a2, rMin = |a1 - a2|; exact rewrites of eq 15), which keep their precision next to
 * full stretch and fold, where eq 15 loses it to cancellation; s2 = sqrt((1 - c2)(1 + c2)).
 */
function wristAndElbow(p: ChainParams, x: number, y: number, phi: number, out: IkBranches): void {
  const a1 = p[0]!,
    a2 = p[1]!,
    a3 = p[2]!;
  const wx = x - a3 * Math.cos(phi);
  const wy = y - a3 * Math.sin(phi);
  const r2 = wx * wx + wy * wy;
  const r = Math.sqrt(r2);
  const rMax = a1 + a2;
  const rMin = Math.abs(a1 - a2);
  const tol = REACH_TOL_REL * rMax;
  const c2raw = (r2 - a1 * a1 - a2 * a2) / (2 * a1 * a2);
  out.wx = wx;
  out.wy = wy;
  out.r = r;
  out.cosTheta2Raw = c2raw;
  if (r > rMax + tol || r < rMin - tol) {
    out.reach = r > rMax ? 'beyond' : 'hole';
    out.count = 0;
    out.cosTheta2 = c2raw;
    out.sinTheta2 = 0;
    return;
  }
  out.reach = 'reachable';
  if (r >= rMax - tol) {
    out.count = 1; // fully stretched
    out.cosTheta2 = 1;
    out.sinTheta2 = 0;
  } else if (r <= rMin + tol) {
    out.count = 1; // fully folded
    out.cosTheta2 = -1;
    out.sinTheta2 = 0;
  } else {
    const d = 1 / (2 * a1 * a2);
    const omc = (rMax - r) * (rMax + r) * d;
    const opc = (r - rMin) * (r + rMin) * d;
    out.count = 2;
    out.cosTheta2 = Math.min(1, Math.max(-1, omc < opc ? 1 - omc : opc - 1));
    out.sinTheta2 = Math.sqrt(omc * opc);
  }
}

/**
 * Fits one branch into the ranges p[3..8], writing q and the excess; returns whether every joint
 * fits. theta2 is fitted first, then theta1 = atan2(sy, sx) (eqs 20-22) and theta3 = phi - theta1
 * - theta2 (eq 23). With `full`, every joint is fitted, and one that no whole-turn shift brings
 * within its range keeps its principal value (theta2 keeps its atan2 sign, matching the elbow
 * label) and its distance to the nearer limit: the report inverse() builds. Without, the branch is
 * rejected at its first joint out of range, before the rest is computed (its q and excess are then
 * incomplete): all the elbow rule needs.
 */
function fitBranch(
  t2: number,
  sy: number,
  sx: number,
  phi: number,
  p: ChainParams,
  q: Float64Array,
  excess: Float64Array,
  full: boolean,
  cIn: Float64Array,
): boolean {
  let ok = fitOne(t2, 1, p, q, excess, cIn);
  if (!ok && !full) return false;
  const t1 = Math.atan2(sy, sx);
  ok = fitOne(t1, 0, p, q, excess, cIn) && ok;
  if (!ok && !full) return false;
  return fitOne(phi - t1 - t2, 2, p, q, excess, cIn) && ok;
}

/** Joint j's raw value v into its range: q[j] and excess[j]; whether it fits. */
function fitOne(
  v: number,
  j: number,
  p: ChainParams,
  q: Float64Array,
  excess: Float64Array,
  cIn: Float64Array,
): boolean {
  const lo = p[3 + 2 * j]!,
    hi = p[4 + 2 * j]!;
  const w = fitJoint(v, lo, hi, cIn[j]!);
  if (!Number.isNaN(w)) {
    q[j] = w;
    excess[j] = 0;
    return true;
  }
  const u = wrapAngle(v);
  q[j] = u;
  excess[j] = u > hi ? u - hi : u < lo ? u - lo : u >= (lo + hi) / 2 ? LIMIT_TOL_RAD : -LIMIT_TOL_RAD;
  return false;
}

function travel2(q: Float64Array, current: ArrayLike<number>, cIn: Float64Array): number {
  let d = 0;
  for (let j = 0; j < 3; j++) {
    const t = jointTravel(q[j]!, current[j]!, cIn[j]!);
    d += t * t;
  }
  return d;
}

/**
 * The closed-form IK (paper eqs 13-23) of one pose on validated chain numbers `p`, both branches,
 * into `out`. No checks, no allocation. The maths (theta in radians):
 * ```
 * wx = x - a3 cos phi,  wy = y - a3 sin phi                       (13, 14)
 * c2 = (wx^2 + wy^2 - a1^2 - a2^2) / (2 a1 a2)                    (15)  = +-1 on the reach circles
 * s2 = +-sqrt((1 - c2)(1 + c2))                                   (16)  + elbow down, - elbow up
 * theta2 = atan2(s2, c2)                                          (17)
 * theta1 = atan2((a1 + a2 c2) wy - a2 s2 wx, (a1 + a2 c2) wx + a2 s2 wy)   (20-22; the common
 *          positive factor 1 / (wx^2 + wy^2) of s1 and c1 cancels in atan2)
 * theta3 = phi - theta1 - theta2                                  (23)
 * ```
 * a1 + a2 c2 is formed from whichever of 1 -+ c2 is small, precise next to stretch and fold.
 * With `full` false only what the elbow rule reads is exact (upOk, downOk, merged, travel and the
 * branch that qualifies); a branch out of range is left at its first joint that does not fit.
 * @internal
 */
export function branchesOf(
  p: ChainParams,
  x: number,
  y: number,
  phiRad: number,
  current: ArrayLike<number> | undefined,
  singularTol: number,
  out: IkBranches,
  full = true,
): IkBranches {
  const phi = wrapAngle(phiRad);
  const cIn = out.currentIn;
  for (let j = 0; j < 3; j++) {
    cIn[j] = current === undefined ? NaN : currentIn(current[j]!, p[3 + 2 * j]!, p[4 + 2 * j]!);
  }
  wristAndElbow(p, x, y, phi, out);
  out.travelUp = out.travelDown = NaN;
  if (out.count === 0) {
    out.upOk = out.downOk = out.merged = false;
    return out;
  }
  const a1 = p[0]!,
    a2 = p[1]!;
  const { wx, wy, cosTheta2: c2, sinTheta2: s2 } = out;
  const k1 = c2 >= 0 ? a1 + a2 - a2 * (1 - c2) : a1 - a2 + a2 * (1 + c2);
  const k2 = a2 * s2;
  const t2 = Math.atan2(s2, c2);
  out.downOk = fitBranch(
    t2,
    k1 * wy - k2 * wx,
    k1 * wx + k2 * wy,
    phi,
    p,
    out.down,
    out.downExcess,
    full,
    cIn,
  );
  if (out.count === 1) {
    out.up.set(out.down);
    out.upExcess.set(out.downExcess);
    out.upOk = false;
    out.merged = true;
  } else {
    out.upOk = fitBranch(-t2, k1 * wy + k2 * wx, k1 * wx - k2 * wy, phi, p, out.up, out.upExcess, full, cIn);
    out.merged = s2 <= singularTol;
  }
  // The rule compares travel only between two branches that both qualify.
  if (current !== undefined && out.upOk && out.downOk) {
    out.travelDown = travel2(out.down, current, cIn);
    out.travelUp = travel2(out.up, current, cIn);
  }
  return out;
}

/** Checks an optional singularity threshold; returns it or the default {@link SINGULAR_TOL}. */
export function checkSingularTol(tol: number | undefined): number {
  if (tol === undefined) return SINGULAR_TOL;
  if (!(Number.isFinite(tol) && tol >= 0 && tol < 1)) {
    throw new InputError(`singularTol must be a number in [0, 1), got ${describeValue(tol)}`, 'singularTol');
  }
  return tol;
}

export interface BranchOptions {
  /** The joints now (rad): travel to each branch is measured from them, and a joint whose range is a turn wide or more takes the value nearest them. */
  readonly current?: JointVector;
  /** Threshold on |sin theta2| for `merged` (default {@link SINGULAR_TOL}). */
  readonly singularTol?: number;
}

/**
 * Both IK branches of the pen pose (x, y in cm, phi in rad) into `out`, with no allocation: for
 * loops that sample many poses (workspaces, paths, reach checks). See {@link IkBranches} for the
 * fields; {@link pickElbow} applied to `out` is the choice {@link solveInto} makes.
 * @throws InputError on a non-finite x, y or phi, bad options or an invalid chain.
 */
export function solveBranches(
  chain: Chain,
  x: number,
  y: number,
  phi: number,
  out: IkBranches,
  options?: BranchOptions,
): IkBranches {
  const p = chainParams(chain);
  if (!(Number.isFinite(x) && Number.isFinite(y) && Number.isFinite(phi))) {
    const k = !Number.isFinite(x) ? 'x' : !Number.isFinite(y) ? 'y' : 'phi';
    const v = k === 'x' ? x : k === 'y' ? y : phi;
    throw new InputError(
      `${k} must be a finite ${k === 'phi' ? 'angle in radians' : 'position in cm'}, got ${describeValue(v)}`,
      k,
    );
  }
  const current = options?.current;
  if (current !== undefined) checkJoints(current, 'current');
  return branchesOf(p, x, y, phi, current, checkSingularTol(options?.singularTol), out);
}
