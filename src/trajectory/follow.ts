/**
 * Following a Cartesian path with the closed-form IK, sample by sample: {@link followPath}, the
 * engine of {@link ctraj} and {@link viaPathCartesian}, for any sampled path of the pen.
 */
import type { Chain, JointVector, Pose } from '../arm/model';
import { toDeg } from '../arm/units';
import {
  ArmSolver,
  IkBranches,
  checkJoints,
  checkPreference,
  describeViolation,
  elbowOf,
  inverse,
  pickElbow,
  type Elbow,
  type ElbowPreference,
  type IkSolution,
} from '../kinematics';
import type { TrajectoryN } from './types';
import { trackBetween, JUMP_STEP_RAD, type Break } from './continuity';
import { timeVector } from './validate';
import { InputError } from '../errors';

/** A chain to follow a path with; its `home`, when it has one, is where the arm starts by default. */
export type FollowChain = Chain & { readonly home?: JointVector };

export interface FollowOptions {
  /**
   * The joint configuration the arm is in before the move (radians): the first sample takes the
   * solution within limits nearest to it. Default: the arm's home (a chain without one: the first
   * sample takes elbow up when both are within limits).
   */
  readonly current?: JointVector;
  /** Elbow to start on ('up' / 'down'); default 'nearest': whichever is nearest to `current`. */
  readonly elbow?: ElbowPreference;
}

/** Why a Cartesian path cannot be followed. */
export type FollowFailure = 'unreachable' | 'limit' | 'jump';

/** What {@link ctraj} and {@link viaPathCartesian} return. */
export type CartesianResult =
  | {
      readonly ok: true;
      /** The pen pose {x, y (cm), phi (rad)} at every sample. */
      readonly poses: Pose[];
      /** Joint values (radians) at every sample, rows = samples; the same array as traj.q. */
      readonly q: number[][];
      /** q, qd, qdd in joint space over the sample times (see the generator for how qd, qdd are made). */
      readonly traj: TrajectoryN;
      /** Samples where the arm is singular (|sin theta2| < 1e-9) and qd, qdd are finite differences. */
      readonly singularSamples: number[];
    }
  | {
      readonly ok: false;
      /** The first sample that cannot be followed (index into `poses` and the time vector). */
      readonly sample: number;
      /** Its time in seconds. */
      readonly t: number;
      readonly kind: FollowFailure;
      /** Plain words: which sample, where, and why ("leaves the workspace: beyond reach ..."). */
      readonly reason: string;
      /** Every pose of the planned path (all samples, also those after the failure). */
      readonly poses: Pose[];
      /** Joint values of the samples before the failure (rows 0 .. sample - 1). */
      readonly q: number[][];
    };

/** |sin theta2| below which the Jacobian is not inverted (qd, qdd fall back to finite differences). */
const SINGULAR_SIN = 1e-9;

const fmt1 = (x: number) => (+x.toFixed(2)).toString();
const fmtDeg = (rad: number) => `${+toDeg(rad).toFixed(1)} deg`;
const where = (p: Pose) => `(${fmt1(p.x)}, ${fmt1(p.y)}) cm, phi ${fmtDeg(p.phi)}`;

/**
 * A sampled path of the pen in the plane, as {@link linePath} and {@link viaPath} make them:
 * sample k is at time t[k] (seconds from 0, increasing), with the pose (x, y in cm, phi in rad)
 * `pose[3k]`, `pose[3k + 1]`, `pose[3k + 2]`, and its velocity (per second) and acceleration (per
 * second squared) at the same offsets of `velocity` and `acceleration`. phi is continuous (not
 * wrapped), so a turn through +-180 deg reads as one.
 */
export interface CartesianPath {
  readonly t: readonly number[];
  readonly pose: ArrayLike<number>;
  readonly velocity: ArrayLike<number>;
  readonly acceleration: ArrayLike<number>;
}

function checkPath(path: CartesianPath): void {
  timeVector(path?.t, 't');
  const n = path.t.length;
  for (const k of ['pose', 'velocity', 'acceleration'] as const) {
    const a = path[k];
    if (a == null || a.length !== 3 * n) {
      throw new InputError(
        `path.${k} must hold 3 numbers (x, y, phi) per sample, ${3 * n} for ${n} samples, got ${a == null ? a : a.length}`,
        `path.${k}`,
      );
    }
    for (let i = 0; i < a.length; i++) {
      if (!Number.isFinite(a[i])) {
        throw new InputError(`path.${k}[${i}] must be a finite number, got ${a[i]}`, `path.${k}`);
      }
    }
  }
}

/**
 * Follows a Cartesian path with the closed-form IK: the joints at every sample, with their
 * velocities and accelerations, or the first sample that cannot be followed and why.
 *
 * - The first sample takes the solution within limits chosen by the one elbow rule
 *   (kinematics/elbow.ts) from `options.current` (default the arm's home), on `options.elbow`
 *   when given; every later sample takes the solution within limits nearest the previous sample's
 *   joints, so the arm never swaps elbow mid-path, and a joint whose range is a turn wide or more
 *   keeps going across +-180 deg.
 * - Between samples whose joints differ by more than 1 deg, the path is checked for continuity
 *   (see continuity.ts): a jump is a switch of branch or a joint wrapping through its stops, found
 *   by bisecting the interval, however coarse or fine the sampling.
 * - qd and qdd are analytic: the pen's velocity and acceleration mapped through the Jacobian of the
 *   wrist (see `jointRates`); at a singular sample (|sin theta2| < 1e-9), where it cannot be
 *   inverted, finite differences of the neighbouring samples (listed in `singularSamples`).
 *
 * Fails with `{ ok: false, sample, t, kind, reason }`: `unreachable` (beyond reach or inside the
 * inner hole), `limit` (outside the joint limits on every branch), `jump`.
 * @throws InputError for an invalid chain, path or options.
 */
export function followPath(
  arm: FollowChain,
  path: CartesianPath,
  options: FollowOptions = {},
): CartesianResult {
  checkPath(path);
  return followCartesian(arm, path.t, path.pose, path.velocity, path.acceleration, 'followPath', options);
}

/**
 * {@link followPath} on arrays already checked, with the name of the generator (`traj.source`).
 * @internal
 */
export function followCartesian(
  arm: FollowChain,
  t: readonly number[],
  X: ArrayLike<number>,
  Xd: ArrayLike<number>,
  Xdd: ArrayLike<number>,
  source: string,
  options: FollowOptions,
): CartesianResult {
  const ik = new ArmSolver(arm);
  checkPreference(options.elbow, 'elbow');
  const n = t.length;
  const poses: Pose[] = new Array(n);
  for (let k = 0; k < n; k++) poses[k] = { x: X[3 * k]!, y: X[3 * k + 1]!, phi: X[3 * k + 2]! };

  const q: number[][] = [];
  const qd: number[][] = [];
  const qdd: number[][] = [];
  const singular: number[] = [];
  const failBetween = (k: number, br: Break): CartesianResult => {
    // The pen position is exact; the time is only known to lie between the two samples.
    const pose = { x: br.pose[0], y: br.pose[1], phi: br.pose[2] };
    const when = `between samples ${k - 1} and ${k} (t = ${+t[k - 1]!.toFixed(4)} to ${+t[k]!.toFixed(4)} s), with the pen at ${where(pose)}`;
    if (br.kind === 'unreachable')
      return fail(k, br.kind, `leaves the workspace ${when}: ${inverse(arm, pose).reason}`);
    const fromElbow = elbowOf(br.from[1]!);
    if (br.kind === 'limit')
      return fail(k, br.kind, `breaks a joint limit ${when}: ${limitText(arm, pose, fromElbow)}`);
    const toElbow = elbowOf(br.to[1]!);
    const j = br.joint;
    const branch =
      toElbow !== fromElbow
        ? ` and the elbow would switch from ${fromElbow} to ${toElbow} (${limitText(arm, pose, fromElbow)})`
        : '';
    const range = arm.limits?.[j];
    const allowed = range ? ` (its range is ${fmtDeg(range[0])} to ${fmtDeg(range[1])})` : '';
    return fail(
      k,
      'jump',
      `would make the joints jump ${when}: theta${j + 1} from ${fmtDeg(br.from[j]!)} to ${fmtDeg(br.to[j]!)}` +
        `${allowed}${branch}; the path passes a singularity or the edge of the limits`,
    );
  };
  const fail = (k: number, kind: FollowFailure, why: string): CartesianResult => ({
    ok: false,
    sample: k,
    t: t[k]!,
    kind,
    reason: `sample ${k} of ${n} (t = ${+t[k]!.toFixed(4)} s, pen at ${where(poses[k]!)}) ${why}`,
    poses,
    q,
  });

  // First sample: the one rule (kinematics/elbow.ts), from the joints before the move, on the
  // preferred elbow when one is given.
  // This path's own IK record (the solver's branchesInto writes into it, no allocation).
  const b = new IkBranches();
  if (options.current !== undefined) checkJoints(options.current, 'current');
  const start = options.current ?? arm.home;
  ik.branchesInto(X[0]!, X[1]!, X[2]!, b, start);
  const first = pickElbow(b, options.elbow ?? 'nearest');
  if (first === null) {
    const r = inverse(arm, poses[0]!);
    return fail(
      0,
      r.reachable ? 'limit' : 'unreachable',
      `is the start and ${r.reason ?? 'has no solution'}`,
    );
  }
  const q0 = first === 'up' ? b.up : b.down;
  let p0 = q0[0]!,
    p1 = q0[1]!,
    p2 = q0[2]!;
  let prevElbow: Elbow = first;
  const prev: [number, number, number] = [p0, p1, p2];

  for (let k = 0; k < n; k++) {
    let c0 = p0,
      c1 = p1,
      c2 = p2;
    let elbow = prevElbow;
    if (k > 0) {
      // The same rule, from the previous sample: the branch within limits nearest it (a joint whose
      // range is a turn wide or more keeps to the value nearest its last one, across +-180 deg).
      prev[0] = p0;
      prev[1] = p1;
      prev[2] = p2;
      ik.branchesInto(X[3 * k]!, X[3 * k + 1]!, X[3 * k + 2]!, b, prev);
      if (b.count === 0)
        return fail(k, 'unreachable', `leaves the workspace: ${inverse(arm, poses[k]!).reason}`);
      const pick = pickElbow(b);
      if (pick === null) {
        return fail(k, 'limit', `breaks a joint limit: ${limitText(arm, poses[k]!, prevElbow)}`);
      }
      const qk = pick === 'up' ? b.up : b.down;
      c0 = qk[0]!;
      c1 = qk[1]!;
      c2 = qk[2]!;
      elbow = b.merged ? prevElbow : pick;
      if (Math.max(Math.abs(c0 - p0), Math.abs(c1 - p1), Math.abs(c2 - p2)) > JUMP_STEP_RAD) {
        // A large step: carry the joints along the path between the samples (continuity.ts), so
        // that the sample takes the continuation of the path, or the break is reported.
        const xa = [X[3 * k - 3]!, X[3 * k - 2]!, X[3 * k - 1]!];
        const xb = [X[3 * k]!, X[3 * k + 1]!, X[3 * k + 2]!];
        const tr = trackBetween(ik, xa, prev, xb);
        if (!tr.ok) return failBetween(k, tr);
        c0 = tr.q[0]!;
        c1 = tr.q[1]!;
        c2 = tr.q[2]!;
        elbow = b.merged ? prevElbow : elbowOf(c1);
      }
    }
    const cur = [c0, c1, c2];
    const rd = [0, 0, 0];
    const rdd = [0, 0, 0];
    if (!jointRates(arm, cur, X, Xd, Xdd, 3 * k, rd, rdd)) {
      singular.push(k);
      rd[0] = rd[1] = rd[2] = NaN;
    }
    q.push(cur);
    qd.push(rd);
    qdd.push(rdd);
    p0 = c0;
    p1 = c1;
    p2 = c2;
    prevElbow = elbow;
  }

  // Singular samples: finite differences of the neighbouring samples (central inside, one-sided at
  // the ends; a sample at rest, Xd = 0, keeps qd = 0).
  // The nearest regular samples either side of each sample, found once (linear in n, also when
  // every sample is singular, as on a motionless line at full stretch).
  const prevOk = new Int32Array(n);
  const nextOk = new Int32Array(n);
  const isSingular = new Uint8Array(n);
  for (const k of singular) isSingular[k] = 1;
  for (let k = 0, last = -1; k < n; k++) {
    prevOk[k] = last;
    if (!isSingular[k]) last = k;
  }
  for (let k = n - 1, next = n; k >= 0; k--) {
    nextOk[k] = next;
    if (!isSingular[k]) next = k;
  }
  for (const k of singular) {
    const atRest = Xd[3 * k] === 0 && Xd[3 * k + 1] === 0 && Xd[3 * k + 2] === 0;
    qd[k] = atRest ? [0, 0, 0] : diff(t, q, k, k - 1, k + 1);
    qdd[k] = diff(t, qd, k, prevOk[k]!, nextOk[k]!);
  }
  return {
    ok: true,
    poses,
    q,
    traj: { t: [...t], q, qd, qdd, source },
    singularSamples: singular,
  };
}

function limitText(arm: Chain, p: Pose, elbow: Elbow): string {
  const res = inverse(arm, p);
  const sol: IkSolution | undefined = res.solutions.find((s) => s.elbow === elbow) ?? res.solutions[0];
  if (sol && sol.violations.length > 0) {
    return `elbow ${sol.elbow}: ${sol.violations.map(describeViolation).join(', ')}`;
  }
  return res.reason ?? 'no solution within limits';
}

/** Finite-difference derivative of rows y at sample k from samples a < k < b (k itself at an end). */
function diff(t: readonly number[], y: readonly number[][], k: number, a: number, b: number): number[] {
  const lo = a >= 0 ? a : k;
  const hi = b < t.length ? b : k;
  if (lo === hi) return [0, 0, 0];
  const h = t[hi]! - t[lo]!;
  return [0, 1, 2].map((j) => (y[hi]![j]! - y[lo]![j]!) / h);
}

/**
 * Joint velocities and accelerations from the pen's, through the wrist point w = p - a3 (cos phi,
 * sin phi) and the 2-link Jacobian M of (theta1, theta2) -> w, det M = a1 a2 sin theta2:
 *
 *     wd  = (xd + a3 sin(phi) phid,  yd - a3 cos(phi) phid)
 *     wdd = (xdd + a3 (cos(phi) phid^2 + sin(phi) phidd),  ydd + a3 (sin(phi) phid^2 - cos(phi) phidd))
 *     (qd1, qd2)   = M^-1 wd
 *     (qdd1, qdd2) = M^-1 (wdd + (a1 c1 qd1^2 + a2 c12 qd12^2,  a1 s1 qd1^2 + a2 s12 qd12^2))
 *     qd3 = phid - qd1 - qd2,  qdd3 = phidd - qdd1 - qdd2
 *
 * (the second line of qdd is wdd - Md qd, Md the time derivative of M). Reads the pen's rates at
 * offset i of the flat arrays (q must solve the IK of the pose X[i..i+2], as the wrist point is
 * used for theta1 + theta2), writes qd and qdd; returns false at a singular configuration
 * (|sin theta2| < 1e-9) where M cannot be inverted (unless the pen is at rest: then all zero).
 * @internal
 */
export function jointRates(
  arm: Chain,
  q: readonly number[],
  X: ArrayLike<number>,
  Xd: ArrayLike<number>,
  Xdd: ArrayLike<number>,
  i: number,
  qd: number[],
  qdd: number[],
): boolean {
  const l = arm.links;
  const a1 = l[0],
    a2 = l[1],
    a3 = l[2];
  const xd = Xd[i]!,
    yd = Xd[i + 1]!,
    pd = Xd[i + 2]!,
    xdd = Xdd[i]!,
    ydd = Xdd[i + 1]!,
    pdd = Xdd[i + 2]!;
  // theta1 + theta2's sine and cosine from the wrist point, w = a1 (c1, s1) + a2 (c12, s12), and
  // sin theta2 = s12 c1 - c12 s1.
  const s1 = Math.sin(q[0]!),
    c1 = Math.cos(q[0]!),
    sp = Math.sin(X[i + 2]!),
    cp = Math.cos(X[i + 2]!);
  const c12 = (X[i]! - a3 * cp - a1 * c1) / a2,
    s12 = (X[i + 1]! - a3 * sp - a1 * s1) / a2;
  const s2 = s12 * c1 - c12 * s1;
  if (Math.abs(s2) < SINGULAR_SIN) {
    if (xd === 0 && yd === 0 && pd === 0 && xdd === 0 && ydd === 0 && pdd === 0) {
      qd[0] = qd[1] = qd[2] = qdd[0] = qdd[1] = qdd[2] = 0;
      return true;
    }
    return false;
  }
  const wdx = xd + a3 * sp * pd;
  const wdy = yd - a3 * cp * pd;
  const A = -(a1 * s1 + a2 * s12),
    B = -a2 * s12,
    C = a1 * c1 + a2 * c12,
    D = a2 * c12;
  const det = a1 * a2 * s2;
  const qd1 = (D * wdx - B * wdy) / det;
  const qd2 = (-C * wdx + A * wdy) / det;
  const w12 = qd1 + qd2;
  const rx = xdd + a3 * (cp * pd * pd + sp * pdd) + a1 * c1 * qd1 * qd1 + a2 * c12 * w12 * w12;
  const ry = ydd + a3 * (sp * pd * pd - cp * pdd) + a1 * s1 * qd1 * qd1 + a2 * s12 * w12 * w12;
  const qdd1 = (D * rx - B * ry) / det;
  const qdd2 = (-C * rx + A * ry) / det;
  qd[0] = qd1;
  qd[1] = qd2;
  qd[2] = pd - qd1 - qd2;
  qdd[0] = qdd1;
  qdd[1] = qdd2;
  qdd[2] = pdd - qdd1 - qdd2;
  return true;
}
