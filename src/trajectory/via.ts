import type { ArmModel, Pose } from '../arm/model';
import { angleDiff } from '../arm/units';
import { InputError, describeValue } from '../errors';
import { checkPose } from '../kinematics/check';
import { followCartesian, type CartesianResult, type FollowOptions } from './follow';
import type { Phase, TrajectoryN } from './types';
import { MAX_DURATION_S, checkPeriod } from './bounds';
import { finite, positive, vector } from './validate';

export interface ViaOptions {
  /** Sample period in seconds (default 0.02); segment and blend times are rounded up to whole periods. */
  readonly dt?: number;
  /**
   * Blend (acceleration) time at each via point, seconds >= 0 (default 0, or the shortest that
   * keeps `qddmax` when that is given). 0 gives straight segments with velocity steps at the vias.
   */
  readonly tacc?: number;
  /** Largest speed of each axis (one number for all, or one per axis), per second. */
  readonly qdmax?: number | readonly number[];
  /** Largest acceleration of each axis; makes tacc at least the blend time that respects it. */
  readonly qddmax?: number | readonly number[];
  /** Duration of each segment in seconds (one fewer than the via points), instead of qdmax. */
  readonly tsegment?: readonly number[];
  /**
   * Blend shape: 'quintic' (default, as the toolbox's mstraj: velocity changes smoothly, zero
   * acceleration at both ends of the blend, peak acceleration 1.5 |dv| / tacc) or 'parabolic'
   * (constant acceleration |dv| / tacc, the classic LSPB through via points).
   */
  readonly blend?: 'quintic' | 'parabolic';
}

/** What {@link viaPath} returns: the trajectory plus its timing. */
export interface ViaTrajectory extends TrajectoryN {
  /** The time at which the straight-segment path passes each via point (seconds). */
  readonly arrive: number[];
  /**
   * How far the blended path passes from each via point (largest axis deviation, same unit as the
   * axes): 0 at the first and last point, 0 everywhere when tacc = 0; else 3/32 |dv| tacc (quintic)
   * or 1/8 |dv| tacc (parabolic), dv the change of velocity at that via.
   */
  readonly miss: number[];
  /** The blend time used (s), a whole number of periods. */
  readonly tacc: number;
  /** The duration of each straight segment between via points (s), whole periods. */
  readonly segmentTimes: number[];
}

function perAxis(value: number | readonly number[], field: string, n: number, unit: string): number[] {
  const v = typeof value === 'number' ? new Array<number>(n).fill(value) : vector(value, field, n);
  v.forEach((x, j) => positive(x, typeof value === 'number' ? field : `${field}[${j}]`, unit));
  return v;
}

const ceilTo = (x: number, dt: number) => Math.ceil(x / dt - 1e-9) * dt;

/**
 * A multi-segment path through via points (rows of `vias`, the first row the start, the last the
 * goal), like the Robotics Toolbox's `mstraj`: straight segments between via points, all axes of a
 * segment arriving together, joined by blends; rest to rest; sampled at a fixed period dt.
 *
 * Timing: segment i lasts T_i = max_j |P_i+1,j - P_i,j| / qdmax_j (the slowest axis), or
 * `tsegment[i]`, rounded up to whole periods and at least tacc so that blends do not overlap.
 * The straight path L(t) passes via k at `arrive[k]`, with arrive[0] = tacc / 2, so
 * tf = tacc + sum T_i. Around each via point (and at the start and the goal, where the velocity
 * changes from or to 0) a blend of duration tacc centred on arrive[k] changes the velocity from
 * v_k-1 to v_k (v_i = (P_i+1 - P_i) / T_i, u = time since the blend began, sigma = u / tacc):
 *
 *     quintic:   qd = v_k-1 + dv (3 sigma^2 - 2 sigma^3),   qdd = 6 dv sigma (1 - sigma) / tacc
 *     parabolic: qd = v_k-1 + dv sigma,                     qdd = dv / tacc
 *
 * with q the integral of qd from L(arrive[k] - tacc/2). Each blend rejoins L exactly at its end.
 *
 * Via points are NOT reached exactly when tacc > 0 (as in the toolbox): the path cuts each corner
 * and passes within `miss[k]` of via k; the start and the goal are reached exactly, at rest. With
 * tacc = 0 every via point is reached exactly but the velocity steps there (qd is the incoming
 * segment's velocity at a via sample, 0 at both ends; the acceleration, an impulse, is reported 0);
 * then the samples are the toolbox's `mstraj(vias, dt, 0, qdmax)` to 1e-12 (fixture test; the
 * toolbox drops the start sample and so stamps every sample one dt early).
 *
 * With tacc > 0 it differs from the toolbox on purpose: the toolbox starts and ends with half
 * blends that must cover a full blend's distance, so its velocity overshoots qdmax there (by 20 %
 * in the fixture case, up to 37 %); here every |qd_j| <= qdmax_j, since a blend's velocity lies
 * between those of the segments it joins, and the interior blends are the same quintic as the
 * toolbox's. With `qddmax` the blend time is made long enough that |qdd_j| <= qddmax_j too.
 *
 * @throws InputError for fewer than 2 via points, ragged or non-finite rows, both or neither of
 *   qdmax / tsegment, or non-positive limits and times.
 */
export function viaPath(vias: readonly (readonly number[])[], options: ViaOptions = {}): ViaTrajectory {
  if (!Array.isArray(vias) || vias.length < 2) {
    throw new InputError(
      `vias must be an array of at least 2 points (start and goal), got ${describeValue(vias)}`,
      'vias',
    );
  }
  const P = vias.map((row, i) => vector(row, `vias[${i}]`, i === 0 ? undefined : vias[0]!.length));
  const m = P.length;
  const nj = P[0]!.length;
  const dt = options.dt === undefined ? 0.02 : checkPeriod(options.dt, 'dt');
  const blend = options.blend ?? 'quintic';
  if (blend !== 'quintic' && blend !== 'parabolic') {
    throw new InputError(`blend must be 'quintic' or 'parabolic', got ${describeValue(blend)}`, 'blend');
  }
  if ((options.qdmax === undefined) === (options.tsegment === undefined)) {
    throw new InputError(
      'give exactly one of qdmax (the largest speed per axis) or tsegment (the duration of each segment)',
      options.qdmax === undefined ? 'qdmax' : 'tsegment',
    );
  }
  let tacc = options.tacc === undefined ? 0 : finite(options.tacc, 'tacc', 'a blend time in seconds >= 0');
  if (tacc < 0) throw new InputError(`tacc must be a blend time in seconds >= 0, got ${tacc}`, 'tacc');
  const qdmax = options.qdmax === undefined ? null : perAxis(options.qdmax, 'qdmax', nj, 'units per second');
  const qddmax =
    options.qddmax === undefined ? null : perAxis(options.qddmax, 'qddmax', nj, 'units per second^2');
  let tseg0: number[];
  if (qdmax) {
    tseg0 = [];
    for (let i = 0; i < m - 1; i++) {
      let T = 0;
      for (let j = 0; j < nj; j++) T = Math.max(T, Math.abs(P[i + 1]![j]! - P[i]![j]!) / qdmax[j]!);
      tseg0.push(T);
    }
  } else {
    tseg0 = vector(options.tsegment, 'tsegment', m - 1);
    tseg0.forEach((x, i) => positive(x, `tsegment[${i}]`, 's'));
  }
  const peak = blend === 'quintic' ? 1.5 : 1;
  // Segment times, velocities, and (with qddmax) the blend time: raising tacc can lengthen short
  // segments, which changes the velocities; repeat until the blend time needed stops growing.
  let T: number[] = [];
  let v: number[][] = [];
  for (let iter = 0; iter < 50; iter++) {
    tacc = ceilTo(tacc, dt);
    T = tseg0.map((x) => Math.max(ceilTo(x, dt), tacc, dt));
    v = T.map((Ti, i) => P[i]!.map((x, j) => (P[i + 1]![j]! - x) / Ti));
    if (!qddmax) break;
    let need = 0;
    for (let k = 0; k < m; k++) {
      for (let j = 0; j < nj; j++) {
        const dv = Math.abs((v[k]?.[j] ?? 0) - (v[k - 1]?.[j] ?? 0));
        need = Math.max(need, (peak * dv) / qddmax[j]!);
      }
    }
    if (need <= tacc * (1 + 1e-12)) break;
    tacc = need;
  }
  const half = tacc / 2;
  const arrive: number[] = [half];
  for (let i = 0; i < m - 1; i++) arrive.push(arrive[i]! + T[i]!);
  const N = Math.round((arrive[m - 1]! + half) / dt);
  const tf = N * dt;
  if (!(tf <= MAX_DURATION_S)) {
    throw new InputError(
      `the via path would last ${+tf.toFixed(2)} s; at most ${MAX_DURATION_S} s (5 minutes) is allowed: raise qdmax or shorten tsegment`,
      options.qdmax === undefined ? 'tsegment' : 'qdmax',
    );
  }
  const vel = (k: number) => (k < 0 || k >= m - 1 ? null : v[k]!);

  const t = new Array<number>(N + 1);
  const q: number[][] = new Array(N + 1);
  const qd: number[][] = new Array(N + 1);
  const qdd: number[][] = new Array(N + 1);
  let seg = 0; // the via whose blend or following segment contains the sample
  for (let s = 0; s <= N; s++) {
    const ts = s === N ? tf : s * dt;
    t[s] = ts;
    while (seg < m - 1 && ts > arrive[seg + 1]! - half) seg++;
    const rq = new Array<number>(nj);
    const rqd = new Array<number>(nj);
    const rqdd = new Array<number>(nj);
    const va = vel(seg - 1),
      vb = vel(seg);
    const u = ts - (arrive[seg]! - half);
    if (tacc > 0 && u <= tacc) {
      // In the blend around via `seg`.
      const sg = u / tacc;
      for (let j = 0; j < nj; j++) {
        const v0 = va ? va[j]! : 0;
        const dv = (vb ? vb[j]! : 0) - v0;
        const start = P[seg]![j]! - v0 * half;
        if (blend === 'quintic') {
          rq[j] = start + v0 * u + dv * tacc * sg * sg * sg * (1 - sg / 2);
          rqd[j] = v0 + dv * sg * sg * (3 - 2 * sg);
          rqdd[j] = (6 * dv * sg * (1 - sg)) / tacc;
        } else {
          rq[j] = start + v0 * u + (dv * u * u) / (2 * tacc);
          rqd[j] = v0 + dv * sg;
          rqdd[j] = dv / tacc;
        }
      }
    } else {
      // On the straight segment after via `seg`.
      for (let j = 0; j < nj; j++) {
        const vj = vb ? vb[j]! : 0;
        rq[j] = P[seg]![j]! + vj * (ts - arrive[seg]!);
        rqd[j] = vj;
        rqdd[j] = 0;
      }
    }
    q[s] = rq;
    qd[s] = rqd;
    qdd[s] = rqdd;
  }
  q[0] = [...P[0]!];
  qd[0] = new Array<number>(nj).fill(0);
  q[N] = [...P[m - 1]!];
  qd[N] = new Array<number>(nj).fill(0);
  if (tacc === 0) {
    qdd[0] = new Array<number>(nj).fill(0);
    qdd[N] = new Array<number>(nj).fill(0);
  }

  const phases: Phase[] = [];
  for (let k = 0; k < m; k++) {
    if (tacc > 0) phases.push({ name: 'blend', t0: arrive[k]! - half, t1: arrive[k]! + half });
    if (k < m - 1 && T[k]! - tacc > 0)
      phases.push({ name: 'segment', t0: arrive[k]! + half, t1: arrive[k + 1]! - half });
  }
  const missK = blend === 'quintic' ? 3 / 32 : 1 / 8;
  const miss = P.map((_, k) => {
    if (k === 0 || k === m - 1 || tacc === 0) return 0;
    let worst = 0;
    for (let j = 0; j < nj; j++) worst = Math.max(worst, Math.abs(v[k]![j]! - v[k - 1]![j]!) * missK * tacc);
    return worst;
  });
  return { t, q, qd, qdd, source: 'viaPath', phases, arrive, miss, tacc, segmentTimes: T };
}

export interface CartesianViaOptions extends Omit<ViaOptions, 'qdmax' | 'qddmax'>, FollowOptions {
  /** Largest speed of x, y (cm/s) and phi (rad/s): [vx, vy, wphi]. Instead of tsegment. */
  readonly qdmax?: readonly [number, number, number];
  /** Largest acceleration of x, y (cm/s^2) and phi (rad/s^2), for the blend time. */
  readonly qddmax?: readonly [number, number, number];
}

/**
 * A via-point path of the pen in Cartesian space: {@link viaPath} over the axes (x, y, phi) of the
 * poses (phi taking the shorter way between consecutive poses), then the joints from IK at every
 * sample exactly as {@link ctraj} does (branch nearest the previous sample; stops with the sample
 * and the reason when the path leaves the workspace, breaks a limit or would make the joints jump).
 * qd, qdd are analytic through the Jacobian. Straight segments of the pen between via points; the
 * corners are cut by the blends (the pen passes within `path.miss[k]` cm / rad of via k).
 */
export function viaPathCartesian(
  arm: ArmModel,
  poses: readonly Pose[],
  options: CartesianViaOptions = {},
): CartesianResult & { readonly path?: ViaTrajectory } {
  if (!Array.isArray(poses) || poses.length < 2) {
    throw new InputError(
      `poses must be an array of at least 2 poses (start and goal), got ${describeValue(poses)}`,
      'poses',
    );
  }
  poses.forEach((p, i) => checkPose(p, `poses[${i}]`));
  const rows: number[][] = [];
  let phi = poses[0]!.phi;
  poses.forEach((p, i) => {
    if (i > 0) phi += angleDiff(poses[i - 1]!.phi, p.phi);
    rows.push([p.x, p.y, phi]);
  });
  const path = viaPath(rows, options);
  const r = followCartesian(
    arm,
    path.t,
    path.q.flat(),
    path.qd.flat(),
    path.qdd.flat(),
    'viaPathCartesian',
    options,
  );
  return r.ok ? { ...r, path } : r;
}
