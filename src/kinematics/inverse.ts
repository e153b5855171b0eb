/**
 * Closed-form inverse kinematics of the 3R planar arm (paper section 3.iii, eqs 13-23), with both
 * elbow branches, joint-limit checks, singularity flags and reasons for failure.
 */
import type { ArmModel, JointVector, Pose } from '../arm/model';
import { ensureArm } from '../arm/validate';
import { TWO_PI, toDeg, wrapAngle } from '../arm/units';
import { InputError, describeValue } from '../errors';
import { checkJoints, checkPose } from './check';
import { armParams } from './params';
import type { ArmParams } from './params';
import { atan2, sincos } from '../math/trig';
import { wrapNear } from '../math/angle';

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
 * joints move fast for small pen motions). The branches are merged into one only on the reach
 * circles themselves ({@link REACH_TOL_REL}).
 */
export const SINGULAR_TOL = 1e-6;

/**
 * A joint value may lie this far (radians) outside its range and still count as within it. Near
 * full stretch or fold the joint angles are ill-conditioned (the rounding of r moves theta2 by up
 * to sqrt of it, about 1e-7 rad), so a configuration on a limit next to a singularity can come back
 * a little past the limit. 1e-6 rad is 6e-5 deg, far below the wire's 0.01 deg steps. Such values
 * are left as computed, so that forward() of the solution is still the pose to rounding; only an
 * excess below {@link LIMIT_CLAMP_RAD} is clamped onto the limit.
 */
export const LIMIT_TOL_RAD = 1e-6;

/**
 * Joint values at most this far past a limit (pure rounding: 1e-12 rad moves a 30 cm arm's pen by
 * 3e-11 cm) are clamped onto it, so a pose that needs theta1 = 180 deg gets exactly pi.
 */
export const LIMIT_CLAMP_RAD = 1e-12;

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
  /** Every joint within its range (to {@link LIMIT_TOL_RAD}). */
  readonly withinLimits: boolean;
  /** Empty when withinLimits. */
  readonly violations: readonly LimitViolation[];
  /**
   * |sin theta2| <= singularTol (default {@link SINGULAR_TOL}): at or next to full stretch or fold.
   * Always true for the single solution of a pose on the reach circles.
   */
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
  /** cos(theta2) used: +-1 on the reach circles, else eq 15 in its stable form (= raw when unreachable). */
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
  /** Threshold on |sin theta2| for flagging a solution singular (default {@link SINGULAR_TOL}). */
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
 * Fits the raw joint values out[from..5] (one branch from 3, both from 0) into the limits
 * p[3..8] ({@link ArmParams}): each is shifted by whole turns into [lo, hi] if possible (within
 * {@link LIMIT_TOL_RAD}; clamped when within {@link LIMIT_CLAMP_RAD}), else left at its principal
 * value in (-pi, pi]. Writes the excess (0 inside, > 0 above max, < 0 below min) to out[k + 6].
 */
function fitBranches(out: Float64Array, p: ArmParams, from: 0 | 3): void {
  if (from === 0) {
    fitJoint(out, 0, p, 3);
    fitJoint(out, 1, p, 5);
    fitJoint(out, 2, p, 7);
  }
  fitJoint(out, 3, p, 3);
  fitJoint(out, 4, p, 5);
  fitJoint(out, 5, p, 7);
}

/** Fits out[k] into [p[i], p[i + 1]] as {@link fitBranches} says; writes the excess to out[k + 6]. */
function fitJoint(out: Float64Array, k: number, p: ArmParams, i: number): void {
  const v = out[k]!;
  const w = shiftInto(v, p[i]!, p[i + 1]!);
  if (!Number.isNaN(w)) {
    out[k] = w;
    out[k + 6] = 0;
    return;
  }
  // Not reachable by any whole-turn shift: report the principal value (-pi, pi] (theta2 keeps its
  // atan2 sign, matching the elbow label) and its plain distance to the nearer limit.
  const lo = p[i]!,
    hi = p[i + 1]!;
  const u = wrapAngle(v);
  out[k] = u;
  out[k + 6] = u > hi ? u - hi : u < lo ? u - lo : u >= (lo + hi) / 2 ? LIMIT_TOL_RAD : -LIMIT_TOL_RAD;
}

/**
 * v shifted by whole turns into [lo, hi] (within {@link LIMIT_TOL_RAD}; clamped onto the limit when
 * within {@link LIMIT_CLAMP_RAD}), or NaN when no shift brings it in. A value already inside costs
 * two compares; the rest goes to {@link shiftSlow}. (Kept this small so that V8 inlines it without
 * charging its inlining budget, which the hot callers need for atan2 and sincos.)
 */
function shiftInto(v: number, lo: number, hi: number): number {
  return v >= lo && v <= hi ? v : shiftSlow(v, lo, hi);
}

function shiftSlow(v: number, lo: number, hi: number): number {
  // Smallest representative w = v + 2 pi k >= lo - tol. IK's values are within a few turns of
  // the range, so a step or two does it; a far range takes one multiply first.
  const loT = lo - LIMIT_TOL_RAD;
  const gap = loT - v;
  let w = v;
  if (gap > 0) {
    if (gap > 4 * TWO_PI) w = v + TWO_PI * Math.floor(gap * INV_TWO_PI);
    while (w < loT) w += TWO_PI;
  } else {
    if (gap < -4 * TWO_PI) w = v - TWO_PI * Math.floor(-gap * INV_TWO_PI);
    while (w - TWO_PI >= loT) w -= TWO_PI;
  }
  if (w > hi + LIMIT_TOL_RAD) return NaN;
  return w < lo ? (lo - w <= LIMIT_CLAMP_RAD ? lo : w) : w > hi ? (w - hi <= LIMIT_CLAMP_RAD ? hi : w) : w;
}
const INV_TWO_PI = 1 / TWO_PI;

/**
 * Eqs 13-16 for the pen pose (x, y, phi with phi already in (-pi, pi]): writes wx, wy, r^2,
 * cos theta2 raw, cos theta2 and |sin theta2| to out[12..17] ({@link IK_SCRATCH_LENGTH} layout).
 * Returns 2, 1 on the reach circles (stretched or folded, sin theta2 = 0), or
 * {@link IK_BEYOND} / {@link IK_HOLE}.
 */
const scPhi = new Float64Array(2);

function elbowCore(p: ArmParams, x: number, y: number, phi: number, out: Float64Array): number {
  const a1 = p[0]!,
    a2 = p[1]!,
    a3 = p[2]!;
  sincos(phi, scPhi, 0);
  const wx = x - a3 * scPhi[1]!;
  const wy = y - a3 * scPhi[0]!;
  out[12] = wx;
  out[13] = wy;
  const r2 = wx * wx + wy * wy;
  const r = Math.sqrt(r2);
  const rMax = a1 + a2;
  const rMin = a1 > a2 ? a1 - a2 : a2 - a1;
  const tol = REACH_TOL_REL * rMax;
  const c2raw = (r2 - a1 * a1 - a2 * a2) / (2 * a1 * a2);
  out[14] = r2;
  out[15] = c2raw;
  if (r > rMax + tol) {
    out[16] = c2raw;
    out[17] = 0;
    return IK_BEYOND;
  }
  if (r < rMin - tol) {
    out[16] = c2raw;
    out[17] = 0;
    return IK_HOLE;
  }
  let c2: number, s2: number, n: number;
  if (r >= rMax - tol) {
    c2 = 1; // fully stretched
    s2 = 0;
    n = 1;
  } else if (r <= rMin + tol) {
    c2 = -1; // fully folded
    s2 = 0;
    n = 1;
  } else {
    // 1 - c2 and 1 + c2 from the distances to the two reach circles: unlike eq 15 these keep their
    // precision next to full stretch and fold (eq 15 loses it there to cancellation).
    const d = 1 / (2 * a1 * a2);
    const omc = (rMax - r) * (rMax + r) * d;
    const opc = (r - rMin) * (r + rMin) * d;
    s2 = Math.sqrt(omc * opc);
    c2 = omc < opc ? 1 - omc : opc - 1;
    if (c2 > 1) c2 = 1;
    else if (c2 < -1) c2 = -1;
    n = 2;
  }
  out[16] = c2;
  out[17] = s2;
  return n;
}

/** a1 + a2 c2, written from whichever of 1 -+ c2 is small (precise next to stretch and fold). */
function elbowK1(p: ArmParams, c2: number): number {
  const a1 = p[0]!,
    a2 = p[1]!;
  return c2 >= 0 ? a1 + a2 - a2 * (1 - c2) : a1 - a2 + a2 * (1 + c2);
}

/** theta1 of eqs 20-22 for the branch whose a2 sin(theta2) is k2 (k1 = a1 + a2 cos theta2). */
function theta1Of(k1: number, k2: number, wx: number, wy: number): number {
  return atan2(k1 * wy - k2 * wx, k1 * wx + k2 * wy);
}

/**
 * Closed-form IK for one pose, no allocation, no pose checks (the arm is validated once per arm
 * object, by {@link armParams}). Returns the number of geometric
 * solutions (2; or 1 when singular, both slots then holding the same solution, theta2 = 0 or pi)
 * or {@link IK_BEYOND} / {@link IK_HOLE}. The maths (theta in radians):
 * ```
 * wx = x - a3 cos phi,  wy = y - a3 sin phi                       (13, 14)
 * c2 = (wx^2 + wy^2 - a1^2 - a2^2) / (2 a1 a2)                    (15)  = +-1 on the reach circles
 * s2 = +-sqrt((1 - c2)(1 + c2))                                   (16)
 *      with 1 - c2 = (rMax - r)(rMax + r) / (2 a1 a2), 1 + c2 = (r - rMin)(r + rMin) / (2 a1 a2),
 *      rMax = a1 + a2, rMin = |a1 - a2|, r = |w| (exact rewrites of 15, accurate near +-1)
 * theta2 = atan2(s2, c2)                                          (17)
 * theta1 = atan2((a1 + a2 c2) wy - a2 s2 wx, (a1 + a2 c2) wx + a2 s2 wy)   (20-22; the common
 *          positive factor 1 / (wx^2 + wy^2) of s1 and c1 cancels in atan2)
 * theta3 = phi - theta1 - theta2                                  (23)
 * ```
 * cos, sin and atan2 are src/math/trig's (within an ulp or two of Math's, and cheaper).
 */
export function ikCore(arm: ArmModel, x: number, y: number, phiRad: number, out: Float64Array): number {
  const p = armParams(arm);
  const phi = wrapNear(phiRad);
  const n = elbowCore(p, x, y, phi, out);
  if (n < 0) return n;
  const wx = out[12]!,
    wy = out[13]!,
    c2 = out[16]!,
    s2 = out[17]!;
  const k1 = elbowK1(p, c2);
  const k2 = p[1]! * s2;
  // Elbow down: s2 >= 0, theta2 in [0, pi].
  const t2d = atan2(s2, c2);
  const t1d = theta1Of(k1, k2, wx, wy);
  out[3] = t1d;
  out[4] = t2d;
  out[5] = phi - t1d - t2d;
  if (n === 1) {
    fitBranches(out, p, 3);
    out[0] = out[3]!;
    out[1] = out[4]!;
    out[2] = out[5]!;
    out[6] = out[9]!;
    out[7] = out[10]!;
    out[8] = out[11]!;
    return 1;
  }
  // Elbow up: s2 < 0, theta2 in (-pi, 0).
  const t1u = theta1Of(k1, -k2, wx, wy);
  out[0] = t1u;
  out[1] = -t2d;
  out[2] = phi - t1u + t2d;
  fitBranches(out, p, 0);
  return 2;
}

// ---------------------------------------------------------------------------------------------
// Wording

/** n with one decimal, more if needed to tell it from `other`. */
function fmtApart(n: number, other: number): string {
  for (let d = 1; d < 10; d++) {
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
  const code = ikCore(arm, pose.x, pose.y, pose.phi, s);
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
    const singular = s[17]! <= tol;
    solutions = [solutionOf(s, 0, 6, 'up', singular, arm), solutionOf(s, 3, 9, 'down', singular, arm)];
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
 * Squared joint travel from `current` to (q0, q1, q2) (within limits). For a range narrower than a
 * full turn, a current value inside it is taken as it is (the servo really travels q - current: it cannot wrap past its
 * stops); one outside is first shifted by whole turns into the range, or failing that compared
 * wrap-aware (-pi and pi are the same place).
 */
function travel2(q0: number, q1: number, q2: number, current: JointVector, p: ArmParams | null): number {
  const d0 = jointTravel(q0, current[0], p, 3);
  const d1 = jointTravel(q1, current[1], p, 5);
  const d2 = jointTravel(q2, current[2], p, 7);
  return d0 * d0 + d1 * d1 + d2 * d2;
}

/** Travel of one joint from c to q; its range is [p[i], p[i + 1]] (unknown when p is null). */
function jointTravel(q: number, c: number, p: ArmParams | null, i: number): number {
  // No range known, or one a full turn wide or more (a value has several representations in it):
  // the shortest way round.
  if (p === null) return wrapAngle(q - c);
  const lo = p[i]!,
    hi = p[i + 1]!;
  if (hi - lo >= TWO_PI) return wrapAngle(q - c);
  if (c >= lo && c <= hi) return q - c;
  const w = shiftSlow(c, lo, hi);
  return Number.isNaN(w) ? wrapAngle(q - c) : q - w;
}

/** The limits of an {@link IkResult} in {@link ArmParams} layout (links unused), or null. */
function limitParams(limits: ArmModel['limits'] | undefined): ArmParams | null {
  if (limits === undefined) return null;
  const p = new Float64Array(9);
  for (let j = 0; j < 3; j++) {
    p[3 + 2 * j] = limits[j]![0];
    p[4 + 2 * j] = limits[j]![1];
  }
  return p;
}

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
  let limits: ArmParams | null | undefined;
  for (const s of sols) {
    if (!s.withinLimits) continue;
    if (current === undefined) return s;
    if (limits === undefined) limits = limitParams(result.limits);
    const d = travel2(s.q[0], s.q[1], s.q[2], current, limits);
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

/**
 * Allocation-free {@link solve} for hot loops (Cartesian paths, samplers): closed-form IK with both
 * branches, the limit check and the choice of {@link chooseSolution} (same options, same rules),
 * writing the chosen joint angles (rad) into out[0..2]. Returns the chosen elbow, or null when no
 * solution is within limits (then out is untouched; call {@link inverse} or {@link solve} for the
 * reason). A singular pose's single solution is reported as 'down' (theta2 = 0 or pi).
 * @throws InputError on a non-finite pose, bad options or an invalid arm.
 */
export function solveInto(
  arm: ArmModel,
  pose: Pose,
  out: Float64Array | number[],
  options?: SolveOptions,
): Elbow | null {
  const p = armParams(arm);
  checkPose(pose);
  // checkTol only throws on a given singularTol; testing for it here keeps the call (and its size
  // in V8's inlining budget) off the hot path.
  if (options !== undefined && options.singularTol !== undefined) checkTol(options);
  const current = options?.current;
  if (current !== undefined) checkJoints(current, 'current');
  const s = scratch;
  // wrapNear, with its (common) first test here: a call that is not made costs no inlining budget.
  const phi = pose.phi > -Math.PI && pose.phi <= Math.PI ? pose.phi : wrapNear(pose.phi);
  const n = elbowCore(p, pose.x, pose.y, phi, s);
  if (n < 0) return null;
  const wx = s[12]!,
    wy = s[13]!,
    c2 = s[16]!,
    s2 = s[17]!;
  const a1 = p[0]!,
    a2 = p[1]!;
  const k1 = c2 >= 0 ? a1 + a2 - a2 * (1 - c2) : a1 - a2 + a2 * (1 + c2); // elbowK1, written out
  const k2 = p[1]! * s2;
  const t2d = atan2(s2, c2);
  const prefer = options?.prefer;
  const lo0 = p[3]!,
    hi0 = p[4]!,
    lo1 = p[5]!,
    hi1 = p[6]!,
    lo2 = p[7]!,
    hi2 = p[8]!;
  // The same values as ikCore's, but each branch is fitted joint by joint, theta2 first (it needs
  // no more maths), and stops at the first joint that cannot be brought within limits: such a
  // branch cannot be chosen, so its remaining atan2 and fitting are skipped. NaN: not fitted.
  let u0 = NaN,
    u1 = NaN,
    u2 = NaN;
  if (n === 2) {
    u1 = shiftInto(-t2d, lo1, hi1);
    if (!Number.isNaN(u1)) {
      const t1u = atan2(k1 * wy + k2 * wx, k1 * wx - k2 * wy); // theta1Of(k1, -k2, wx, wy)
      u0 = shiftInto(t1u, lo0, hi0);
      if (!Number.isNaN(u0)) u2 = shiftInto(phi - t1u + t2d, lo2, hi2);
    }
  }
  const upOk = !Number.isNaN(u2);
  // Elbow down cannot win when elbow up is fit and wins outright (asked for, or first with no
  // current to compare against and no preference for down).
  let d0 = NaN,
    d1 = NaN,
    d2 = NaN;
  if (!(upOk && (prefer === 'up' || (current === undefined && prefer !== 'down')))) {
    d1 = shiftInto(t2d, lo1, hi1);
    if (!Number.isNaN(d1)) {
      const t1d = theta1Of(k1, k2, wx, wy);
      d0 = shiftInto(t1d, lo0, hi0);
      if (!Number.isNaN(d0)) d2 = shiftInto(phi - t1d - t2d, lo2, hi2);
    }
  }
  const downOk = !Number.isNaN(d2);
  let pick: Elbow | null = null;
  if (upOk || downOk) {
    if (prefer === 'up' && upOk) pick = 'up';
    else if (prefer === 'down' || (prefer === 'up' && n === 1)) {
      if (downOk) pick = 'down';
    }
    if (pick === null && !(options?.strictElbow && (prefer === 'up' || prefer === 'down'))) {
      if (upOk && downOk && current !== undefined) {
        const du = travel2(u0, u1, u2, current, p);
        const dd = travel2(d0, d1, d2, current, p);
        pick = dd < du ? 'down' : 'up';
      } else pick = upOk ? 'up' : 'down';
    }
  }
  if (pick === 'up') {
    out[0] = u0;
    out[1] = u1;
    out[2] = u2;
  } else if (pick === 'down') {
    out[0] = d0;
    out[1] = d1;
    out[2] = d2;
  }
  return pick;
}
