/**
 * Closed-form inverse kinematics of the 3R planar arm (paper section 3.iii, eqs 13-23), with both
 * elbow branches, joint-limit checks, singularity flags and reasons for failure.
 */
import type { ArmModel, JointVector, Pose } from '../arm/model';
import { ensureArm } from '../arm/validate';
import { TWO_PI, toDeg, wrapAngle } from '../arm/units';
import { InputError, describeValue } from '../errors';
import { checkJoints, checkPose } from './check';

/**
 * cos(theta2) (eq 15) may exceed +-1 by this much and still be taken as full stretch / full fold:
 * rounding in w_x^2 + w_y^2 is a few 1e-16 relative. An excess of 1e-10 is a wrist distance about
 * a1 a2 / (a1 + a2) * 1e-10 = 5e-10 cm past the boundary (paper arm), below the 1e-9 cm accuracy.
 */
export const COS_CLAMP_TOL = 1e-10;

/**
 * Default singularity threshold on |sin theta2|: at or below it the pose is singular (arm fully
 * stretched, theta2 = 0, or folded, theta2 = +-pi), the two branches coincide and one solution is
 * returned with theta2 exactly 0 or pi. Snapping |sin theta2| <= 1e-6 moves the pen by at most
 * a1 a2 s2^2 / (2 (a1 + a2)) ~ 3e-12 cm on the paper arm.
 */
export const SINGULAR_TOL = 1e-6;

/**
 * A joint value may lie this far (radians) outside its range and still count as inside; it is then
 * clamped onto the limit. Absorbs rounding so that [0, 180] deg accepts a computed 180 deg + 1 ulp.
 */
export const LIMIT_TOL_RAD = 1e-9;

export type Elbow = 'up' | 'down';

/** A joint outside its range: which joint, the value (rad), the range and how far outside. */
export interface LimitViolation {
  readonly joint: 0 | 1 | 2;
  /** The joint value in radians, at its principal value in (-pi, pi]. */
  readonly value: number;
  readonly min: number;
  readonly max: number;
  /** Radians outside the range, > 0: value - max above the range, min - value below it. */
  readonly by: number;
}

export interface IkSolution {
  /** Joint angles in radians, each shifted by whole turns into its range when that is possible. */
  readonly q: JointVector;
  /** 'down': theta2 in [0, pi] (s2 = +sqrt in eq 16); 'up': theta2 in (-pi, 0) (s2 = -sqrt). */
  readonly elbow: Elbow;
  readonly withinLimits: boolean;
  /** Empty when withinLimits. */
  readonly violations: readonly LimitViolation[];
  /** |sin theta2| <= singularTol: stretched or folded; the only solution of its pose. */
  readonly singular: boolean;
}

/** The intermediate values of eqs 13-17, for a "how it was computed" panel. */
export interface IkSteps {
  /** Wrist point, eqs 13-14: w = p - a3 (cos phi, sin phi), cm. */
  readonly wx: number;
  readonly wy: number;
  /** Wrist distance from the base sqrt(wx^2 + wy^2), cm. */
  readonly r: number;
  /** Reach bounds of the wrist: |a1 - a2| <= r <= a1 + a2, cm. */
  readonly rMin: number;
  readonly rMax: number;
  /** cos(theta2) of eq 15 before clamping (may be outside [-1, 1] when unreachable). */
  readonly cosTheta2Raw: number;
  /** cos(theta2) after clamping rounding excess (NaN-free; = raw when unreachable). */
  readonly cosTheta2: number;
  /** |sin theta2| of eq 16 (0 when singular or unreachable). */
  readonly sinTheta2: number;
}

export interface IkResult {
  /**
   * Every geometric solution: two normally (elbow 'up' first, then 'down'), one at a singular pose,
   * none when unreachable. Solutions outside the limits are listed too, with their violations.
   */
  readonly solutions: readonly IkSolution[];
  /** Geometrically reachable (ignoring joint limits). */
  readonly reachable: boolean;
  /** Why there is no solution within limits (null when there is one). Plain words, degrees, cm. */
  readonly reason: string | null;
  readonly steps: IkSteps;
  /** The arm's joint limits the solutions were checked against (lets chooseSolution measure travel). */
  readonly limits?: ArmModel['limits'];
}

export interface IkOptions {
  /** Threshold on |sin theta2| for a singular pose (default {@link SINGULAR_TOL}). */
  readonly singularTol?: number;
}

export interface ChooseOptions {
  /** Current joint angles: pick the within-limits solution the joints reach with the least travel. */
  readonly current?: JointVector;
  /** 'up' / 'down': prefer this elbow; 'nearest' (default): nearest to current. */
  readonly prefer?: 'nearest' | Elbow;
  /** With prefer 'up' / 'down': fail rather than fall back to the other elbow (default false). */
  readonly strictElbow?: boolean;
}

export type SolveOptions = IkOptions & ChooseOptions;

export type SolveResult =
  | { readonly ok: true; readonly q: JointVector; readonly solution: IkSolution; readonly result: IkResult }
  | { readonly ok: false; readonly message: string; readonly result: IkResult };

// ---------------------------------------------------------------------------------------------
// The scalar core, shared by inverse() and the workspace sampler. No allocation.

/** Return codes of {@link ikCore}. */
export const IK_BEYOND = -1;
export const IK_HOLE = -2;

/**
 * Scratch layout written by {@link ikCore}:
 * [0..2] elbow-up q, [3..5] elbow-down q (fitted into the limits),
 * [6..8] elbow-up excess per joint, [9..11] elbow-down excess (rad; > 0 above max, < 0 below min,
 * 0 inside), [12] wx, [13] wy, [14] r^2, [15] cos theta2 raw, [16] cos theta2, [17] |sin theta2|.
 */
export const IK_SCRATCH_LENGTH = 18;

/**
 * Shifts joint value v by whole turns into [lo, hi] if possible (within {@link LIMIT_TOL_RAD},
 * clamped), else leaves it at its principal value in (-pi, pi]. Writes the value to out[iv] and the
 * excess (0 inside, > 0 above max, < 0 below min) to out[ie].
 */
function fitJoint(v: number, lo: number, hi: number, out: Float64Array, iv: number, ie: number): void {
  if (v >= lo && v <= hi) {
    out[iv] = v;
    out[ie] = 0;
    return;
  }
  // Smallest representative w >= lo - tol.
  let w = v + TWO_PI * Math.ceil((lo - LIMIT_TOL_RAD - v) / TWO_PI);
  if (w < lo - LIMIT_TOL_RAD) w += TWO_PI; // rounding guard
  if (w <= hi + LIMIT_TOL_RAD) {
    out[iv] = w < lo ? lo : w > hi ? hi : w;
    out[ie] = 0;
    return;
  }
  // Not reachable by any whole-turn shift: report the principal value (-pi, pi] (theta2 keeps its
  // atan2 sign, matching the elbow label) and its plain distance to the nearer limit.
  w = wrapAngle(v);
  out[iv] = w;
  out[ie] = w > hi ? w - hi : w < lo ? w - lo : w >= (lo + hi) / 2 ? LIMIT_TOL_RAD : -LIMIT_TOL_RAD;
}

/**
 * Closed-form IK for one pose, no allocation, no input checks. Returns the number of geometric
 * solutions (2; or 1 when singular, both slots then holding the same solution, theta2 = 0 or pi)
 * or {@link IK_BEYOND} / {@link IK_HOLE}. The maths (theta in radians):
 * ```
 * wx = x - a3 cos phi,  wy = y - a3 sin phi                       (13, 14)
 * c2 = (wx^2 + wy^2 - a1^2 - a2^2) / (2 a1 a2)                    (15)  clamped when |c2| - 1 <= 1e-10
 * s2 = +-sqrt((1 - c2)(1 + c2))                                   (16)
 * theta2 = atan2(s2, c2)                                          (17)
 * theta1 = atan2((a1 + a2 c2) wy - a2 s2 wx, (a1 + a2 c2) wx + a2 s2 wy)   (20-22; the common
 *          positive factor 1 / (wx^2 + wy^2) of s1 and c1 cancels in atan2)
 * theta3 = phi - theta1 - theta2                                  (23)
 * ```
 */
export function ikCore(
  arm: ArmModel,
  x: number,
  y: number,
  phiRad: number,
  singularTol: number,
  out: Float64Array,
): number {
  const l = arm.links;
  const a1 = l[0],
    a2 = l[1],
    a3 = l[2];
  const phi = wrapAngle(phiRad);
  const wx = x - a3 * Math.cos(phi);
  const wy = y - a3 * Math.sin(phi);
  const r2 = wx * wx + wy * wy;
  const c2raw = (r2 - a1 * a1 - a2 * a2) / (2 * a1 * a2);
  out[12] = wx;
  out[13] = wy;
  out[14] = r2;
  out[15] = c2raw;
  let c2 = c2raw;
  if (c2 > 1) {
    if (c2 > 1 + COS_CLAMP_TOL) {
      out[16] = c2raw;
      out[17] = 0;
      return IK_BEYOND;
    }
    c2 = 1;
  } else if (c2 < -1) {
    if (c2 < -1 - COS_CLAMP_TOL) {
      out[16] = c2raw;
      out[17] = 0;
      return IK_HOLE;
    }
    c2 = -1;
  }
  let s2 = Math.sqrt((1 - c2) * (1 + c2));
  let n = 2;
  if (s2 <= singularTol) {
    s2 = 0;
    c2 = c2 >= 0 ? 1 : -1;
    n = 1;
  }
  out[16] = c2;
  out[17] = s2;
  const k1 = a1 + a2 * c2;
  const k2 = a2 * s2;
  const lim = arm.limits;
  const l0 = lim[0],
    l1 = lim[1],
    l2 = lim[2];
  // Elbow down: s2 >= 0, theta2 in [0, pi].
  const t2d = Math.atan2(s2, c2);
  const t1d = Math.atan2(k1 * wy - k2 * wx, k1 * wx + k2 * wy);
  fitJoint(t1d, l0[0], l0[1], out, 3, 9);
  fitJoint(t2d, l1[0], l1[1], out, 4, 10);
  fitJoint(phi - t1d - t2d, l2[0], l2[1], out, 5, 11);
  if (n === 1) {
    out[0] = out[3]!;
    out[1] = out[4]!;
    out[2] = out[5]!;
    out[6] = out[9]!;
    out[7] = out[10]!;
    out[8] = out[11]!;
    return 1;
  }
  // Elbow up: s2 < 0, theta2 in (-pi, 0).
  const t1u = Math.atan2(k1 * wy + k2 * wx, k1 * wx - k2 * wy);
  fitJoint(t1u, l0[0], l0[1], out, 0, 6);
  fitJoint(-t2d, l1[0], l1[1], out, 1, 7);
  fitJoint(phi - t1u + t2d, l2[0], l2[1], out, 2, 8);
  return 2;
}

// ---------------------------------------------------------------------------------------------
// Wording

/** n with one decimal, more if needed to tell it from `other`. */
function fmtApart(n: number, other: number): string {
  for (let d = 1; d < 6; d++) {
    const a = n.toFixed(d);
    if (a !== other.toFixed(d)) return a;
  }
  return n.toPrecision(12);
}

const fmtDeg = (rad: number) => `${+toDeg(rad).toFixed(1)} deg`;

/** "theta1 = 190 deg is 10 deg above its max 180 deg" */
export function describeViolation(v: LimitViolation): string {
  const side = v.value > v.max ? `above its max ${fmtDeg(v.max)}` : `below its min ${fmtDeg(v.min)}`;
  const by = toDeg(v.by);
  const byText = by >= 0.05 ? `${+by.toFixed(1)} deg` : `${+by.toPrecision(2)} deg`;
  return `theta${v.joint + 1} = ${fmtDeg(v.value)} is ${byText} ${side}`;
}

function describeLimits(solutions: readonly IkSolution[]): string {
  const parts = solutions.map(
    (s) =>
      `elbow ${s.elbow}${s.singular ? ' (singular)' : ''}: ${s.violations.map(describeViolation).join(', ')}`,
  );
  const which =
    solutions.length === 1
      ? 'the only solution'
      : solutions.every(
            (s) => s.violations.length === 1 && s.violations[0]!.joint === solutions[0]!.violations[0]!.joint,
          )
        ? `theta${solutions[0]!.violations[0]!.joint + 1} out of limits on both branches`
        : 'both branches';
  return `outside the joint limits (${which}): ${parts.join('; ')}`;
}

function describeReach(code: number, steps: IkSteps): string {
  return code === IK_BEYOND
    ? `beyond reach: r = ${fmtApart(steps.r, steps.rMax)} cm > ${fmtApart(steps.rMax, steps.r)} cm ` +
        `(the wrist, at (${steps.wx.toFixed(1)}, ${steps.wy.toFixed(1)}) cm, is farther from the base than a1 + a2)`
    : `inside the inner hole: r = ${fmtApart(steps.r, steps.rMin)} cm < ${fmtApart(steps.rMin, steps.r)} cm ` +
        `(the wrist, at (${steps.wx.toFixed(1)}, ${steps.wy.toFixed(1)}) cm, is nearer the base than |a1 - a2|)`;
}

// ---------------------------------------------------------------------------------------------
// Public API

const NO_VIOLATIONS: readonly LimitViolation[] = Object.freeze([]);
const NO_SOLUTIONS: readonly IkSolution[] = Object.freeze([]);
const scratch = new Float64Array(IK_SCRATCH_LENGTH);

function checkTol(options: IkOptions | undefined): number {
  const tol = options?.singularTol;
  if (tol === undefined) return SINGULAR_TOL;
  if (!(Number.isFinite(tol) && tol >= 0 && tol < 1)) {
    throw new InputError(`singularTol must be a number in [0, 1), got ${describeValue(tol)}`, 'singularTol');
  }
  return tol;
}

function violationsOf(s: Float64Array, iq: number, ie: number, arm: ArmModel): readonly LimitViolation[] {
  const e0 = s[ie]!,
    e1 = s[ie + 1]!,
    e2 = s[ie + 2]!;
  if (e0 === 0 && e1 === 0 && e2 === 0) return NO_VIOLATIONS;
  const out: LimitViolation[] = [];
  for (let j = 0; j < 3; j++) {
    const e = s[ie + j]!;
    if (e !== 0) {
      const r = arm.limits[j]!;
      out.push({ joint: j as 0 | 1 | 2, value: s[iq + j]!, min: r[0], max: r[1], by: Math.abs(e) });
    }
  }
  return out;
}

function solutionOf(
  s: Float64Array,
  iq: number,
  ie: number,
  elbow: Elbow,
  singular: boolean,
  arm: ArmModel,
): IkSolution {
  const violations = violationsOf(s, iq, ie, arm);
  return {
    q: [s[iq]!, s[iq + 1]!, s[iq + 2]!],
    elbow,
    withinLimits: violations.length === 0,
    violations,
    singular,
  };
}

/**
 * Every closed-form solution for the pen pose (x, y in cm, phi in rad): see {@link ikCore} for the
 * maths (eqs 13-23). Never NaN: cos(theta2) is clamped when within rounding of +-1 (full stretch
 * gives theta2 = 0 exactly); a singular pose gives one solution flagged `singular`; each joint is
 * shifted by whole turns into its range when possible, and solutions outside the limits are listed
 * with their violations. `reason` says why there is no solution within limits.
 * @throws InputError on a non-finite pose or an invalid arm.
 */
export function inverse(arm: ArmModel, pose: Pose, options?: IkOptions): IkResult {
  ensureArm(arm);
  checkPose(pose);
  const tol = checkTol(options);
  const s = scratch;
  const code = ikCore(arm, pose.x, pose.y, pose.phi, tol, s);
  const a1 = arm.links[0],
    a2 = arm.links[1];
  const steps: IkSteps = {
    wx: s[12]!,
    wy: s[13]!,
    r: Math.sqrt(s[14]!),
    rMin: Math.abs(a1 - a2),
    rMax: a1 + a2,
    cosTheta2Raw: s[15]!,
    cosTheta2: s[16]!,
    sinTheta2: s[17]!,
  };
  if (code < 0) {
    return {
      solutions: NO_SOLUTIONS,
      reachable: false,
      reason: describeReach(code, steps),
      steps,
      limits: arm.limits,
    };
  }
  let solutions: IkSolution[];
  if (code === 1) {
    solutions = [solutionOf(s, 3, 9, 'down', true, arm)];
  } else {
    solutions = [solutionOf(s, 0, 6, 'up', false, arm), solutionOf(s, 3, 9, 'down', false, arm)];
  }
  let any = false;
  for (const sol of solutions) any ||= sol.withinLimits;
  return {
    solutions,
    reachable: true,
    reason: any ? null : describeLimits(solutions),
    steps,
    limits: arm.limits,
  };
}

/**
 * Squared joint travel from `current` to `q` (q within limits). A current value inside its joint's
 * range is taken as it is (the servo really travels q - current: it cannot wrap past its stops);
 * one outside is first shifted by whole turns into the range, or failing that next to q (wrap-aware:
 * -pi and pi are the same place).
 */
function travel2(q: JointVector, current: JointVector, limits: ArmModel['limits'] | undefined): number {
  let sum = 0;
  for (let j = 0; j < 3; j++) {
    const c = current[j]!;
    let d: number;
    const r = limits?.[j];
    if (r && c >= r[0] && c <= r[1]) d = q[j]! - c;
    else if (r) {
      fitJoint(c, r[0], r[1], travelScratch, 0, 1);
      d = travelScratch[1] === 0 ? q[j]! - travelScratch[0]! : wrapAngle(q[j]! - c);
    } else d = wrapAngle(q[j]! - c);
    sum += d * d;
  }
  return sum;
}
const travelScratch = new Float64Array(2);

/**
 * Picks the solution to drive to. Only solutions within limits qualify; null when there is none.
 * - `prefer: 'up' | 'down'`: that elbow if it qualifies, otherwise (unless `strictElbow`) as below;
 * - `current` given: the solution with the least joint travel from it (Euclidean; a current value
 *   outside its range is wrapped by whole turns first), so a move along a path stays on its branch;
 * - otherwise the first qualifying solution (elbow up before down).
 */
export function chooseSolution(result: IkResult, options: ChooseOptions = {}): IkSolution | null {
  const sols = result.solutions;
  const prefer = options.prefer;
  if (prefer !== undefined && prefer !== 'nearest') {
    for (const s of sols) if (s.withinLimits && (s.elbow === prefer || s.singular)) return s;
    if (options.strictElbow) return null;
  }
  const current = options.current;
  if (current !== undefined) checkJoints(current, 'current');
  let best: IkSolution | null = null;
  let bestD = Infinity;
  for (const s of sols) {
    if (!s.withinLimits) continue;
    if (current === undefined) return s;
    const d = travel2(s.q, current, result.limits);
    if (d < bestD) {
      bestD = d;
      best = s;
    }
  }
  return best;
}

/**
 * {@link inverse} then {@link chooseSolution}: the joint angles to drive to, or a plain-words
 * message (beyond reach ..., which joint is out of limits and by how many degrees, ...).
 */
export function solve(arm: ArmModel, pose: Pose, options: SolveOptions = {}): SolveResult {
  const result = inverse(arm, pose, options);
  const solution = chooseSolution(result, options);
  if (solution) return { ok: true, q: solution.q, solution, result };
  let message = result.reason;
  if (message === null) {
    // Reachable within limits, but not on the elbow asked for (strictElbow).
    const other = result.solutions.find((s) => s.elbow === options.prefer);
    message = other
      ? `elbow ${options.prefer} is ${describeLimits([other])}`
      : `no elbow-${options.prefer} solution for this pose`;
  }
  return { ok: false, message, result };
}
