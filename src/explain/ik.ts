/**
 * "How it was computed": the inverse kinematics of the paper's eqs (13)-(23) with the numbers of
 * the current pose filled in, as plain data a panel renders line by line.
 *
 * The numbers come from the paper's formulas evaluated here step by step; which solutions exist,
 * whether they are within the limits and which one is driven to come from the library
 * (`inverse`, `chooseSolution`), so the explanation always agrees with what the arm does.
 */
import type { ArmModel, JointVector, Pose } from '../arm';
import { TWO_PI, toDeg, wrapAngle } from '../arm';
import { chooseSolution, describeViolation, inverse } from '../kinematics';
import type { Elbow, ElbowPreference, IkResult, IkSolution } from '../kinematics';
import { degTerm, degText, num, term } from './format';

/** One line of working: the paper's equation, the formula, the numbers put in, the result. */
export interface Step {
  /** The paper's equation number(s) ("13", "20"), or "" for a line the paper does not number. */
  readonly eq: string;
  /** What this line computes ("wrist point x"). */
  readonly label: string;
  /** The formula in symbols ("wx = px − a3·cos φ"). */
  readonly formula: string;
  /** The formula with the numbers put in ("12 − 1·cos(90°)"). */
  readonly substituted: string;
  /** The result as shown ("12 cm", "84.81°"). */
  readonly result: string;
  /** The result as a number (cm, radians, or unitless), for tests and plots. */
  readonly value: number;
  /** A remark (a clamp, a shift by a whole turn, a limit check), or "". */
  readonly note: string;
  /** 'value': formula = substituted = result; 'check': a condition, substituted, its verdict. */
  readonly kind: 'value' | 'check';
}

export interface BranchExplanation {
  readonly elbow: Elbow;
  /** The steps of eqs 16-23 for this branch, then one limit check per joint. */
  readonly steps: readonly Step[];
  /** The joint angles the library gives (rad), after fitting each into its range. */
  readonly q: JointVector;
  readonly withinLimits: boolean;
  /** One sentence per joint outside its range ("theta2 = 84.8 deg is 84.8 deg above its max 0 deg"). */
  readonly violations: readonly string[];
  readonly singular: boolean;
  readonly chosen: boolean;
}

export interface IkExplanation {
  readonly pose: Pose;
  /** Eqs 13-15, common to both branches. */
  readonly common: readonly Step[];
  readonly reachable: boolean;
  /** Both branches (elbow up first), one at a singular pose, none when unreachable. */
  readonly branches: readonly BranchExplanation[];
  /** The elbow driven to, or null when no solution is within the limits. */
  readonly chosen: Elbow | null;
  /** Why that one (or why none), in plain words. */
  readonly why: string;
}

export interface ExplainOptions {
  /** The joints now: 'nearest' picks the solution needing the least travel from them. */
  readonly current?: JointVector;
  readonly prefer?: ElbowPreference;
}

const step = (
  eq: string,
  label: string,
  formula: string,
  substituted: string,
  result: string,
  value: number,
  note = '',
  kind: Step['kind'] = 'value',
): Step => ({ eq, label, formula, substituted, result, value, note, kind });

/**
 * Works through eqs 13-23 for `pose` on `arm`. Throws the library's InputError for a non-finite
 * pose or an invalid arm (as `inverse` does); otherwise never throws and never gives NaN.
 */
export function explainInverse(arm: ArmModel, pose: Pose, options: ExplainOptions = {}): IkExplanation {
  const result = inverse(arm, pose, options.current ? { current: options.current } : undefined);
  const [a1, a2, a3] = arm.links;
  // The paper's eqs 13-15, evaluated here; the library decides reachability and the solutions.
  const phi = wrapAngle(pose.phi);
  const wx = pose.x - a3 * Math.cos(phi);
  const wy = pose.y - a3 * Math.sin(phi);
  const r2 = wx * wx + wy * wy;
  const r = Math.sqrt(r2);
  const rMin = Math.abs(a1 - a2);
  const rMax = a1 + a2;
  const cosTheta2Raw = (r2 - a1 * a1 - a2 * a2) / (2 * a1 * a2);
  const singular = result.solutions.length === 1;
  const cosTheta2 = singular
    ? result.solutions[0]!.q[1] === 0 || Math.cos(result.solutions[0]!.q[1]) > 0
      ? 1
      : -1
    : Math.min(1, Math.max(-1, cosTheta2Raw));
  const sinTheta2 = singular ? 0 : Math.sqrt(Math.max(0, (1 - cosTheta2) * (1 + cosTheta2)));
  const phiNote =
    phi === pose.phi ? '' : `φ = ${degText(pose.phi)} is taken as ${degText(phi)} (the same direction)`;

  const common: Step[] = [
    step(
      '13',
      'wrist point x',
      'wx = px − a3·cos φ',
      `${term(pose.x)} − ${term(a3)}·cos(${degText(phi)})`,
      `${num(wx)} cm`,
      wx,
      phiNote,
    ),
    step(
      '14',
      'wrist point y',
      'wy = py − a3·sin φ',
      `${term(pose.y)} − ${term(a3)}·sin(${degText(phi)})`,
      `${num(wy)} cm`,
      wy,
    ),
    step(
      '',
      'wrist distance from the base',
      'r = √(wx² + wy²), reachable when |a1 − a2| ≤ r ≤ a1 + a2',
      `√(${term(wx)}² + ${term(wy)}²)`,
      `${num(r)} cm`,
      r,
      result.reachable
        ? `${num(rMin)} ≤ ${num(r)} ≤ ${num(rMax)} cm: the wrist can be reached`
        : r > rMax
          ? `${num(r)} cm > a1 + a2 = ${num(rMax)} cm: beyond reach`
          : `${num(r)} cm < |a1 − a2| = ${num(rMin)} cm: inside the inner hole`,
    ),
    step(
      '15',
      'cos θ2',
      'c2 = (wx² + wy² − a1² − a2²) / (2·a1·a2)',
      `(${term(wx)}² + ${term(wy)}² − ${term(a1)}² − ${term(a2)}²) / (2·${term(a1)}·${term(a2)})`,
      num(cosTheta2Raw, 6),
      cosTheta2Raw,
      !result.reachable
        ? `|c2| > 1: no real θ2, the pose cannot be reached`
        : cosTheta2 !== cosTheta2Raw
          ? `${singular ? 'at full stretch or fold' : 'rounding put c2 a hair past ±1'}: taken as ${num(cosTheta2)}`
          : '',
    ),
  ];

  const solution = chooseSolution(result, { current: options.current, prefer: options.prefer ?? 'nearest' });
  const branches = result.solutions.map((s) =>
    explainBranch(arm, s, s === solution, {
      phi,
      wx,
      wy,
      r2,
      c2: cosTheta2,
      s2abs: sinTheta2,
      merged: singular,
    }),
  );
  return {
    pose,
    common,
    reachable: result.reachable,
    branches,
    chosen: solution ? solution.elbow : null,
    why: whyChosen(result, solution, options),
  };
}

interface Shared {
  phi: number;
  wx: number;
  wy: number;
  r2: number;
  c2: number;
  s2abs: number;
  /** One solution: the pose is on a reach circle, the elbows coincide. */
  merged: boolean;
}

function explainBranch(arm: ArmModel, sol: IkSolution, chosen: boolean, c: Shared): BranchExplanation {
  const [a1, a2] = arm.links;
  const sign = sol.elbow === 'up' ? -1 : 1;
  const s2 = c.merged ? 0 : sign * c.s2abs;
  const th2 = Math.atan2(s2, c.c2);
  const k = a1 + a2 * c.c2;
  // eqs 20-21; at r = 0 (only when a1 = a2) theta1 is arbitrary and atan2(0, 0) = 0 is used.
  const s1 = c.r2 > 0 ? (k * c.wy - a2 * s2 * c.wx) / c.r2 : 0;
  const c1 = c.r2 > 0 ? (k * c.wx + a2 * s2 * c.wy) / c.r2 : 1;
  const th1 = Math.atan2(s1, c1);
  const th3 = c.phi - th1 - th2;
  const sqrtSign = c.merged ? '' : sign < 0 ? '−' : '+';
  const steps: Step[] = [
    step(
      '16',
      'sin θ2',
      sol.elbow === 'up' ? 's2 = −√(1 − c2²)  (elbow up)' : 's2 = +√(1 − c2²)  (elbow down)',
      `${sqrtSign}√(1 − ${term(c.c2, 6)}²)`,
      num(s2, 6),
      s2,
      c.merged
        ? 'singular: the arm is fully stretched or folded, both elbows coincide'
        : sol.singular
          ? 'next to a singularity: the two elbows almost coincide'
          : '',
    ),
    step('17', 'θ2', 'θ2 = atan2(s2, c2)', `atan2(${num(s2, 6)}, ${num(c.c2, 6)})`, degText(th2), th2),
    step(
      '20',
      'sin θ1',
      's1 = ((a1 + a2·c2)·wy − a2·s2·wx) / (wx² + wy²)',
      `((${term(a1)} + ${term(a2)}·${term(c.c2)})·${term(c.wy)} − ${term(a2)}·${term(s2)}·${term(c.wx)}) / ${num(c.r2)}`,
      num(s1, 6),
      s1,
      c.r2 > 0 ? '' : 'wx² + wy² = 0: the wrist is on the base axis, θ1 is arbitrary and taken as 0',
    ),
    step(
      '21',
      'cos θ1',
      'c1 = ((a1 + a2·c2)·wx + a2·s2·wy) / (wx² + wy²)',
      `((${term(a1)} + ${term(a2)}·${term(c.c2)})·${term(c.wx)} + ${term(a2)}·${term(s2)}·${term(c.wy)}) / ${num(c.r2)}`,
      num(c1, 6),
      c1,
    ),
    step('22', 'θ1', 'θ1 = atan2(s1, c1)', `atan2(${num(s1, 6)}, ${num(c1, 6)})`, degText(th1), th1),
    step(
      '23',
      'θ3',
      'θ3 = φ − θ1 − θ2',
      `${degText(c.phi)} − ${degTerm(th1)} − ${degTerm(th2)}`,
      degText(th3),
      th3,
    ),
  ];
  const raw = [th1, th2, th3];
  sol.q.forEach((q, j) => {
    const [lo, hi] = arm.limits[j]!;
    const turns = Math.round((q - raw[j]!) / TWO_PI);
    const shift =
      turns === 0 ? '' : `${degText(raw[j]!)} ${turns > 0 ? '+' : '−'} ${Math.abs(turns) * 360}° = `;
    const v = sol.violations.find((x) => x.joint === j);
    const note = v
      ? `outside the limits: ${describeViolation(v)}`
      : turns === 0
        ? ''
        : `atan2 gives ${degText(raw[j]!)}; shifted by a whole turn into the range`;
    steps.push(
      step(
        '',
        `θ${j + 1} against its limits`,
        `${degText(lo)} ≤ θ${j + 1} ≤ ${degText(hi)}`,
        `θ${j + 1} = ${shift}${degText(q)}`,
        v ? 'outside' : 'within',
        q,
        note,
        'check',
      ),
    );
  });
  return {
    elbow: sol.elbow,
    steps,
    q: sol.q,
    withinLimits: sol.withinLimits,
    violations: sol.violations.map(describeViolation),
    singular: sol.singular,
    chosen,
  };
}

const jointsText = (q: JointVector) => `(${q.map((v) => degText(v, 1)).join(', ')})`;

/** Joint travel from current to q in degrees (root of the sum of squares), wrap-aware. */
function travelDeg(q: JointVector, current: JointVector): number {
  let sum = 0;
  for (let j = 0; j < 3; j++) {
    const d = toDeg(wrapAngle(q[j]! - current[j]!));
    sum += d * d;
  }
  return Math.sqrt(sum);
}

function whyChosen(result: IkResult, chosen: IkSolution | null, options: ExplainOptions): string {
  if (!result.reachable) return `No solution: ${result.reason}.`;
  if (!chosen) return `No solution within the joint limits: ${result.reason}.`;
  const sols = result.solutions;
  if (sols.length === 1)
    return 'The pose is singular (the arm fully stretched or folded): the two elbows coincide, so there is one solution.';
  const other = sols.find((s) => s !== chosen)!;
  const prefer = options.prefer ?? 'nearest';
  const otherOut = `elbow ${other.elbow} is outside the limits (${other.violations.map(describeViolation).join(', ')})`;
  if (prefer !== 'nearest') {
    if (chosen.elbow === prefer) return `Elbow ${prefer} was asked for and is within the joint limits.`;
    return `Elbow ${prefer} was asked for, but ${otherOut}; elbow ${chosen.elbow} is within them.`;
  }
  if (!other.withinLimits) return `Only elbow ${chosen.elbow} is within the joint limits: ${otherOut}.`;
  if (options.current) {
    const dc = travelDeg(chosen.q, options.current);
    const dn = travelDeg(other.q, options.current);
    return (
      `Both elbows are within the limits; elbow ${chosen.elbow} is nearer the current joints ${jointsText(options.current)}: ` +
      `${num(dc, 1)}° of joint travel against ${num(dn, 1)}° for elbow ${other.elbow}, so the arm does not swing over.`
    );
  }
  return `Both elbows are within the limits; with no current pose to compare, the first (elbow ${chosen.elbow}) is taken.`;
}
