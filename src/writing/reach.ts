/**
 * Where the pen can write: joint-limit margins, the pen orientation phi that keeps the joints
 * farthest from their limits (a search over phi), and the check that marks every stroke point
 * outside reach or limits before anything moves.
 */
import type { ArmModel } from '../arm/model';
import { ensureArm } from '../arm/validate';
import { InputError, describeValue } from '../errors';
import { IkBranches, inverse, solveBranches } from '../kinematics';
import { densify, type Stroke } from './geometry';
import { reachSentence } from './messages';

/** Margin given to a point that is out of reach, minus its distance past the reach (so search still ranks it). */
const UNREACHABLE = -100;

/**
 * The joint margin of the pen at (x, y) cm with orientation phi: over the IK solutions, the best
 * of min_j (distance of theta_j to its nearer limit), radians. >= 0 when a solution is within
 * limits; < 0 when only solutions outside the limits exist (minus the largest excess, rad); below
 * -100 when out of reach. No allocation (pass one {@link IkBranches} for the whole loop).
 */
export function jointMargin(arm: ArmModel, x: number, y: number, phi: number, scratch: IkBranches): number {
  const b = solveBranches(arm, x, y, phi, scratch);
  if (b.count === 0) {
    const a1 = arm.links[0],
      a2 = arm.links[1];
    return UNREACHABLE - (b.reach === 'beyond' ? b.r - (a1 + a2) : Math.abs(a1 - a2) - b.r);
  }
  const down = branchMargin(arm, b.down, b.downExcess);
  return b.count === 2 ? Math.max(down, branchMargin(arm, b.up, b.upExcess)) : down;
}

/** min_j distance of q_j to its nearer limit (rad), or minus the largest excess when one is outside. */
function branchMargin(arm: ArmModel, q: Float64Array, excess: Float64Array): number {
  let m = Infinity;
  let over = 0;
  for (let j = 0; j < 3; j++) {
    const e = Math.abs(excess[j]!);
    if (e > over) over = e;
    const [lo, hi] = arm.limits[j]!;
    m = Math.min(m, q[j]! - lo, hi - q[j]!);
  }
  return over > 0 ? -over : m;
}

export interface PhiChoice {
  /** The pen orientation, rad. */
  readonly phi: number;
  /** The smallest joint margin over the points at that phi, rad (< 0: some point is outside). */
  readonly marginRad: number;
}

/** The smallest margin over the points at phi. */
export function minMargin(
  arm: ArmModel,
  xs: ArrayLike<number>,
  ys: ArrayLike<number>,
  phi: number,
  scratch: IkBranches,
): number {
  let m = Infinity;
  for (let i = 0; i < xs.length; i++) {
    const v = jointMargin(arm, xs[i]!, ys[i]!, phi, scratch);
    if (v < m) m = v;
  }
  return m;
}

/**
 * The phi that keeps the joints farthest from their limits over all the points: maximises the
 * smallest joint margin (see {@link jointMargin}) by a search over phi: every 10 deg round the
 * circle and then every 1 deg within 10 deg of the best on at most 48 of the points (evenly
 * spread), then every 0.25 deg within 1 deg of the best on the 48 points with the smallest margins
 * there; the margin returned is over all the points. Ties keep the phi nearest 0.
 */
export function bestPhi(arm: ArmModel, points: readonly { x: number; y: number }[]): PhiChoice {
  ensureArm(arm);
  if (points.length === 0)
    throw new InputError('there are no points to choose a pen orientation for', 'points');
  const xs = Float64Array.from(points, (p) => p.x);
  const ys = Float64Array.from(points, (p) => p.y);
  const stride = Math.max(1, Math.ceil(points.length / 48));
  const sx = xs.filter((_, i) => i % stride === 0),
    sy = ys.filter((_, i) => i % stride === 0);
  const s = new IkBranches();
  const search = (X: Float64Array, Y: Float64Array, from: number, to: number, step: number, seed: number) => {
    let bestP = seed,
      bestM = -Infinity;
    for (let d = from; d <= to + 1e-9; d += step) {
      const pDeg = Math.round(d * 1e4) / 1e4;
      const m = minMargin(arm, X, Y, (pDeg * Math.PI) / 180, s);
      if (m > bestM + 1e-12 || (Math.abs(m - bestM) <= 1e-12 && Math.abs(pDeg) < Math.abs(bestP))) {
        bestM = m;
        bestP = pDeg;
      }
    }
    return { p: bestP, m: bestM };
  };
  let r = search(sx, sy, -180, 170, 10, 0);
  r = search(sx, sy, r.p - 10, r.p + 10, 1, r.p);
  // The fine stage on the 48 points with the smallest margins there (they decide the minimum),
  // then the margin of the chosen phi over every point.
  const at = (r.p * Math.PI) / 180;
  const order = Array.from(xs, (_, i) => i)
    .map((i) => ({ i, m: jointMargin(arm, xs[i]!, ys[i]!, at, s) }))
    .sort((a, b) => a.m - b.m)
    .slice(0, 48);
  const wx = Float64Array.from(order, (o) => xs[o.i]!),
    wy = Float64Array.from(order, (o) => ys[o.i]!);
  r = search(wx, wy, r.p - 1, r.p + 1, 0.25, r.p);
  r = { p: r.p, m: minMargin(arm, xs, ys, (r.p * Math.PI) / 180, s) };
  return { phi: (r.p * Math.PI) / 180, marginRad: r.m };
}

export interface ReachProblem {
  readonly stroke: number;
  /** The segment (from this vertex) or vertex where the point lies. */
  readonly vertex: number;
  readonly x: number;
  readonly y: number;
  /** Plain words: beyond reach, inside the hole, which joint is outside its limits by how much. */
  readonly reason: string;
}

export interface ReachReport {
  readonly ok: boolean;
  /** The pen orientation checked (the fixed one, or the best found), rad. */
  readonly phi: number;
  /** The smallest joint margin over all checked points, rad (< 0 when not ok). */
  readonly marginRad: number;
  /** Every checked point outside reach or limits (stroke, where, why). */
  readonly problems: ReachProblem[];
  /** Indices of the strokes with at least one problem. */
  readonly badStrokes: number[];
  /** The characters (position in the text, 0-based, and the character) with a stroke out, in order. */
  readonly chars: readonly { readonly index: number; readonly text: string }[];
  /** How many characters (with ink) and strokes were checked. */
  readonly charCount: number;
  readonly strokeCount: number;
  /**
   * Null when ok, else one sentence in plain words ({@link reachSentence}) naming a few of the
   * characters (or how many lines of a drawing) that are out; `problems` has each point's reason.
   */
  readonly message: string | null;
}

export interface ReachOptions {
  /** Pen orientation: a fixed angle (rad) or 'auto' (default): the best by {@link bestPhi}. */
  readonly phi?: number | 'auto';
  /** Points are checked at most this far apart along each segment, cm (default 0.1). */
  readonly stepCm?: number;
}

/**
 * Checks every stroke before anything moves: each vertex and points along each segment at most
 * `stepCm` apart must be reachable with the pen at phi and every joint within its limits.
 * @throws InputError on a bad phi or step, or strokes that are not finite points.
 */
export function checkReach(
  arm: ArmModel,
  strokes: readonly Stroke[],
  options: ReachOptions = {},
): ReachReport {
  ensureArm(arm);
  const step = options.stepCm ?? 0.1;
  if (!(typeof step === 'number' && step >= 0.001 && step <= 10))
    throw new InputError(
      `stepCm must be a spacing in cm from 0.001 to 10, got ${describeValue(step)}`,
      'stepCm',
    );
  checkStrokes(strokes);
  const pts = densify(strokes, step);
  if (pts.length === 0)
    return {
      ok: true,
      phi: 0,
      marginRad: Infinity,
      problems: [],
      badStrokes: [],
      chars: [],
      charCount: 0,
      strokeCount: strokes.length,
      message: null,
    };
  let phi: number;
  if (options.phi === undefined || options.phi === 'auto') phi = bestPhi(arm, densify(strokes, 0.5)).phi;
  else if (typeof options.phi === 'number' && Number.isFinite(options.phi)) phi = options.phi;
  else
    throw new InputError(
      `phi must be a finite angle in radians or 'auto', got ${describeValue(options.phi)}`,
      'phi',
    );
  const s = new IkBranches();
  const problems: ReachProblem[] = [];
  let margin = Infinity;
  for (const p of pts) {
    const m = jointMargin(arm, p.x, p.y, phi, s);
    if (m < margin) margin = m;
    if (m < 0) {
      const r = inverse(arm, { x: p.x, y: p.y, phi });
      problems.push({
        stroke: p.stroke,
        vertex: p.vertex,
        x: p.x,
        y: p.y,
        // The IK counts a joint within 1e-6 rad of a limit as within it; the margin does not.
        reason: r.reason ?? 'on a joint limit, with no margin',
      });
    }
  }
  const badStrokes = [...new Set(problems.map((p) => p.stroke))];
  const byIndex = new Map<number, { index: number; text: string }>();
  for (const i of badStrokes) {
    const c = strokes[i]!.char;
    if (c && !byIndex.has(c.index)) byIndex.set(c.index, { index: c.index, text: c.text });
  }
  const chars = [...byIndex.values()].sort((a, b) => a.index - b.index);
  const charCount = new Set(strokes.flatMap((st) => (st.char ? [st.char.index] : []))).size;
  const report = {
    ok: problems.length === 0,
    phi,
    marginRad: margin,
    problems,
    badStrokes,
    chars,
    charCount,
    strokeCount: strokes.length,
  };
  return { ...report, message: report.ok ? null : reachSentence(report) };
}

/** @throws InputError unless every stroke is a non-empty list of finite [x, y] points (cm). */
export function checkStrokes(strokes: readonly Stroke[]): void {
  if (!Array.isArray(strokes))
    throw new InputError(
      `strokes must be a list of {points: [[x, y], ...]}, got ${describeValue(strokes)}`,
      'strokes',
    );
  strokes.forEach((s, i) => {
    const pts = s?.points;
    if (!Array.isArray(pts) || pts.length === 0)
      throw new InputError(`stroke ${i} must have at least one point [x, y] in cm`, `strokes[${i}]`);
    pts.forEach((p, k) => {
      if (!Array.isArray(p) || p.length !== 2 || !Number.isFinite(p[0]) || !Number.isFinite(p[1]))
        throw new InputError(
          `stroke ${i} point ${k} must be [x, y], finite cm, got ${describeValue(p)}`,
          `strokes[${i}].points[${k}]`,
        );
    });
  });
}
