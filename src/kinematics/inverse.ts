/**
 * Closed-form inverse kinematics of the 3R planar arm (paper section 3.iii, eqs 13-23), with both
 * elbow branches, joint-limit checks, singularity flags and reasons for failure. The maths is in
 * branches.ts; the choice of branch is the one rule of elbow.ts.
 */
import type { Chain, JointRanges, JointVector, Pose } from '../arm/model';
import { toDeg } from '../arm/units';
import { checkJoints, checkPose } from './check';
import { chainParams } from './params';
import { IkBranches, branchesOf, checkSingularTol, type Reach } from './branches';
import { checkPreference, pickElbow, type Elbow, type ElbowPreference } from './elbow';
import { currentIn, fitJoint, jointTravel } from './ranges';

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
  /**
   * Joint angles in radians, each shifted by whole turns into its range when that is possible
   * (for a range a turn wide or more, the value nearest the current joints when they are given).
   */
  readonly q: JointVector;
  /** 'down': theta2 in [0, pi] (s2 = +sqrt in eq 16); 'up': theta2 in (-pi, 0) (s2 = -sqrt). */
  readonly elbow: Elbow;
  /** Every joint within its range (to 1e-6 rad). */
  readonly withinLimits: boolean;
  /** Empty when withinLimits. */
  readonly violations: readonly LimitViolation[];
  /**
   * |sin theta2| <= singularTol (default 1e-6): at or next to full stretch or fold, where the
   * elbows meet; such a solution counts as either elbow when one is preferred. Always true for the
   * single solution of a pose on the reach circles.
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
  /** The chain's joint limits the solutions were checked against (none: free joints). */
  readonly limits?: JointRanges;
}

export interface IkOptions {
  /** Threshold on |sin theta2| for flagging a solution singular (default 1e-6). */
  readonly singularTol?: number;
  /**
   * The joints now (rad). Only matters for a joint whose range is a turn wide or more (or that has
   * no limits): it then takes the value, among those a whole number of turns apart, nearest this.
   */
  readonly current?: JointVector;
}

export interface ChooseOptions {
  /** Current joint angles: pick the within-limits solution the joints reach with the least travel. */
  readonly current?: JointVector;
  /** 'up' / 'down': prefer this elbow; 'nearest' (default): nearest to current. */
  readonly prefer?: ElbowPreference;
  /** With prefer 'up' / 'down': fail rather than fall back to the other elbow (default false). */
  readonly strictElbow?: boolean;
}

export type SolveOptions = IkOptions & ChooseOptions;

export type SolveResult =
  | { readonly ok: true; readonly q: JointVector; readonly solution: IkSolution; readonly result: IkResult }
  | { readonly ok: false; readonly message: string; readonly result: IkResult };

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

const fmtDeg = (rad: number) => `${+toDeg(rad).toFixed(1)}°`;

/** "θ1 = 190° is 10° above its max 180°" */
export function describeViolation(v: LimitViolation): string {
  const side = v.value > v.max ? `above its max ${fmtDeg(v.max)}` : `below its min ${fmtDeg(v.min)}`;
  const by = toDeg(v.by);
  const byText = by >= 0.05 ? `${+by.toFixed(1)}°` : `${+by.toPrecision(2)}°`;
  return `θ${v.joint + 1} = ${fmtDeg(v.value)} is ${byText} ${side}`;
}

/** "θ2 = -131.4° (min -120°)": the short form, for a list of several. */
function describeViolationShort(v: LimitViolation): string {
  const bound = v.value > v.max ? `max ${fmtDeg(v.max)}` : `min ${fmtDeg(v.min)}`;
  return `θ${v.joint + 1} = ${fmtDeg(v.value)} (${bound})`;
}

/**
 * "outside the joint limits: elbow up needs θ2 = -131.4° (min -120°); elbow down needs ...":
 * every joint out of its range on every branch, each once, short.
 */
function describeLimits(solutions: readonly IkSolution[]): string {
  const one = solutions.length === 1;
  const parts = solutions.map((s) => {
    const list = s.violations.map(one ? describeViolation : describeViolationShort).join(', ');
    if (one) return s.singular ? `${list} (at full stretch or fold)` : list;
    return `elbow ${s.elbow}${s.singular ? ' (singular)' : ''} needs ${list}`;
  });
  return `outside the joint limits: ${parts.join('; ')}`;
}

function describeReach(reach: Reach, steps: IkSteps): string {
  return reach === 'beyond'
    ? `beyond reach: r = ${fmtApart(steps.r, steps.rMax)} cm > ${fmtApart(steps.rMax, steps.r)} cm ` +
        `(the wrist, at (${steps.wx.toFixed(1)}, ${steps.wy.toFixed(1)}) cm, is farther from the base than a1 + a2)`
    : `inside the inner hole: r = ${fmtApart(steps.r, steps.rMin)} cm < ${fmtApart(steps.rMin, steps.r)} cm ` +
        `(the wrist, at (${steps.wx.toFixed(1)}, ${steps.wy.toFixed(1)}) cm, is nearer the base than |a1 - a2|)`;
}

// ---------------------------------------------------------------------------------------------
// Public API

const NO_VIOLATIONS: readonly LimitViolation[] = Object.freeze([]);
const NO_SOLUTIONS: readonly IkSolution[] = Object.freeze([]);

function violationsOf(
  q: Float64Array,
  excess: Float64Array,
  limits: JointRanges | undefined,
): readonly LimitViolation[] {
  if (limits === undefined || (excess[0] === 0 && excess[1] === 0 && excess[2] === 0)) return NO_VIOLATIONS;
  const out: LimitViolation[] = [];
  for (let j = 0; j < 3; j++) {
    const e = excess[j]!;
    if (e !== 0) {
      const r = limits[j]!;
      out.push({ joint: j as 0 | 1 | 2, value: q[j]!, min: r[0], max: r[1], by: Math.abs(e) });
    }
  }
  return out;
}

function solutionOf(
  q: Float64Array,
  excess: Float64Array,
  elbow: Elbow,
  singular: boolean,
  limits: JointRanges | undefined,
): IkSolution {
  const violations = violationsOf(q, excess, limits);
  return {
    q: [q[0]!, q[1]!, q[2]!],
    elbow,
    withinLimits: violations.length === 0,
    violations,
    singular,
  };
}

/**
 * Every closed-form solution for the pen pose (x, y in cm, phi in rad): see branches.ts for the
 * maths (eqs 13-23). Never NaN: cos(theta2) is clamped when within rounding of +-1 (full stretch
 * gives theta2 = 0 exactly); a singular pose gives one solution flagged `singular`; each joint is
 * shifted by whole turns into its range when possible, and solutions outside the limits are listed
 * with their violations. `reason` says why there is no solution within limits.
 *
 * `chain` is `{ links, limits? }`: `inverse({ links: [10.5, 9.8, 1] }, { x: 12, y: 10, phi: 0 })`.
 * @throws InputError on a non-finite pose or an invalid chain.
 */
export function inverse(chain: Chain, pose: Pose, options?: IkOptions): IkResult {
  const p = chainParams(chain);
  checkPose(pose);
  const tol = checkSingularTol(options?.singularTol);
  const current = options?.current;
  if (current !== undefined) checkJoints(current, 'current');
  // A record of its own: the report is built from it, and nothing is kept between calls.
  const b = branchesOf(p, pose.x, pose.y, pose.phi, current, tol, new IkBranches());
  const a1 = p[0]!,
    a2 = p[1]!;
  const steps: IkSteps = {
    wx: b.wx,
    wy: b.wy,
    r: b.r,
    rMin: Math.abs(a1 - a2),
    rMax: a1 + a2,
    cosTheta2Raw: b.cosTheta2Raw,
    cosTheta2: b.cosTheta2,
    sinTheta2: b.sinTheta2,
  };
  const limits = chain.limits;
  const base = limits === undefined ? {} : { limits };
  if (b.count === 0) {
    return {
      solutions: NO_SOLUTIONS,
      reachable: false,
      reason: describeReach(b.reach, steps),
      steps,
      ...base,
    };
  }
  const solutions =
    b.count === 1
      ? [solutionOf(b.down, b.downExcess, 'down', true, limits)]
      : [
          solutionOf(b.up, b.upExcess, 'up', b.merged, limits),
          solutionOf(b.down, b.downExcess, 'down', b.merged, limits),
        ];
  const any = solutions.some((s) => s.withinLimits);
  return { solutions, reachable: true, reason: any ? null : describeLimits(solutions), steps, ...base };
}

/**
 * `s` as the arm is driven to it from `current`: each joint whose range holds several values a turn
 * apart takes the one nearest the current value; squared travel in `travel`. The same solution
 * object when nothing moves by a turn.
 */
function asDrivenFrom(
  s: IkSolution,
  current: JointVector,
  limits: JointRanges | undefined,
): { solution: IkSolution; travel: number } {
  let q: [number, number, number] | null = null;
  let travel = 0;
  for (let j = 0; j < 3; j++) {
    const lo = limits ? limits[j]![0] : -Infinity,
      hi = limits ? limits[j]![1] : Infinity;
    const c = currentIn(current[j]!, lo, hi);
    const v = fitJoint(s.q[j]!, lo, hi, c);
    if (v !== s.q[j]) (q ??= [s.q[0], s.q[1], s.q[2]])[j] = v;
    const d = jointTravel(v, current[j]!, c);
    travel += d * d;
  }
  return { solution: q ? { ...s, q } : s, travel };
}

/**
 * Picks the solution to drive to, by the one rule of {@link pickElbow}. Only solutions within limits
 * qualify; null when there is none.
 * - `prefer: 'up' | 'down'`: that elbow if it qualifies (a singular solution counts as either),
 *   otherwise (unless `strictElbow`) as below;
 * - `current` given: the solution with the least joint travel from it (Euclidean; a current value
 *   outside its range is shifted by whole turns into it first), so a move along a path stays on its
 *   branch; a joint whose range is a turn wide or more takes the value nearest its current one;
 * - otherwise the first qualifying solution (elbow up before down).
 */
export function chooseSolution(result: IkResult, options: ChooseOptions = {}): IkSolution | null {
  const current = options.current;
  if (current !== undefined) checkJoints(current, 'current');
  checkPreference(options.prefer);
  let up: IkSolution | null = null,
    down: IkSolution | null = null,
    travelUp = NaN,
    travelDown = NaN,
    merged = false;
  for (const s of result.solutions) {
    if (!s.withinLimits) continue;
    merged ||= s.singular;
    let sol = s,
      travel = NaN;
    if (current !== undefined) ({ solution: sol, travel } = asDrivenFrom(s, current, result.limits));
    if (s.elbow === 'up') {
      up = sol;
      travelUp = travel;
    } else {
      down = sol;
      travelDown = travel;
    }
  }
  const pick = pickElbow(
    { upOk: up !== null, downOk: down !== null, merged, travelUp, travelDown },
    options.prefer,
    options.strictElbow,
  );
  return pick === 'up' ? up : pick === 'down' ? down : null;
}

/**
 * {@link inverse} then {@link chooseSolution}: the joint angles to drive to, or a plain-words
 * message (beyond reach ..., which joint is out of limits and by how many degrees, ...).
 */
export function solve(chain: Chain, pose: Pose, options: SolveOptions = {}): SolveResult {
  const result = inverse(chain, pose, options);
  const solution = chooseSolution(result, options);
  if (solution) return { ok: true, q: solution.q, solution, result };
  let message = result.reason;
  if (message === null) {
    // Reachable within limits, but not on the elbow asked for (strictElbow).
    const other = result.solutions.find((s) => s.elbow === options.prefer);
    message = other
      ? `elbow ${options.prefer} would need ${other.violations.map(describeViolationShort).join(', ')}`
      : `no elbow-${options.prefer} solution for this pose`;
  }
  return { ok: false, message, result };
}
