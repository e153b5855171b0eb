import type { Pose } from '../arm/model';
import { angleDiff } from '../arm/units';
import { InputError, describeValue } from '../errors';
import { checkPose } from '../kinematics/check';
import { followCartesian, type CartesianResult, type FollowChain, type FollowOptions } from './follow';
import type { Phase, TrajectoryN } from './types';
import { MAX_SAMPLES, checkPeriod } from './bounds';
import { finite, finiteOutput, positive, vector } from './validate';

export interface ViaOptions {
  /** Sample period in seconds (default 0.02); segment and blend times are rounded up to whole periods. */
  readonly dt?: number;
  /**
   * Blend (acceleration) time at the via points, seconds >= 0: one for all, or one per via point
   * (start and goal included, as the rows of `vias`; the toolbox's per-segment `tacc`). Default 0,
   * or the shortest that keeps `qddmax` when that is given (then each blend is raised to what it
   * needs: all together when one time is given, each on its own when one per via is). 0 gives
   * straight segments with velocity steps at the vias.
   */
  readonly tacc?: number | readonly number[];
  /** Velocity of each axis at the start, per second (default 0: from rest), as the toolbox's `qd0`. */
  readonly qd0?: readonly number[];
  /** Velocity of each axis at the goal, per second (default 0: to rest), as the toolbox's `qdf`. */
  readonly qdf?: readonly number[];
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
  /** The blend time at each via point (s), whole periods. */
  readonly blendTimes: number[];
  /** The longest blend time (s): the one blend time of every via when `tacc` was one number. */
  readonly tacc: number;
  /** The duration of each straight segment between via points (s), whole periods. */
  readonly segmentTimes: number[];
}

function perAxis(value: number | readonly number[], field: string, n: number, unit: string): number[] {
  const v = typeof value === 'number' ? new Array<number>(n).fill(value) : vector(value, field, n);
  v.forEach((x, j) => positive(x, typeof value === 'number' ? field : `${field}[${j}]`, unit));
  return v;
}

const ceilTo = (x: number, dt: number) => Math.max(0, Math.ceil(x / dt - 1e-9) * dt);

/**
 * A multi-segment path through via points (rows of `vias`, the first row the start, the last the
 * goal), like the Robotics Toolbox's `mstraj`: straight segments between via points, all axes of a
 * segment arriving together, joined by blends; from rest to rest, or from `qd0` to `qdf`; sampled
 * at a fixed period dt, starting with the start itself at t = 0.
 *
 * Timing: with blend time tau_k at via k (`tacc`), the straight path L(t) passes via k at
 * `arrive[k]`, arrive[0] = tau_0 / 2, and segment i lasts T_i = max_j |V_i+1,j - V_i,j| / qdmax_j
 * (the slowest axis), or `tsegment[i]`, rounded up to whole periods and at least
 * (tau_i + tau_i+1) / 2 so that blends do not overlap; tf = arrive[last] + tau_last / 2. V is the
 * via points with the start moved to P_0 + qd0 tau_0 / 2 and the goal to P_last - qdf tau_last / 2
 * (where lines at qd0 from the start and at qdf into the goal pass at the blends' centres; V = P
 * when starting and ending at rest). Around each via a blend of duration tau_k centred on arrive[k]
 * changes the velocity from v_k-1 to v_k (v_i = (V_i+1 - V_i) / T_i, v_-1 = qd0, v_last = qdf;
 * u = time since the blend began, sigma = u / tau_k, dv = v_k - v_k-1):
 *
 *     quintic:   qd = v_k-1 + dv (3 sigma^2 - 2 sigma^3),   qdd = 6 dv sigma (1 - sigma) / tau_k
 *     parabolic: qd = v_k-1 + dv sigma,                     qdd = dv / tau_k
 *
 * with q the integral of qd from L(arrive[k] - tau_k / 2) (from the start itself for the first).
 * Each blend rejoins L exactly at its end.
 *
 * Via points are NOT reached exactly when tau > 0 (as in the toolbox): the path cuts each corner
 * and passes within `miss[k]` of via k; the start and the goal are reached exactly. With tacc = 0
 * every via point is reached exactly but the velocity steps there (qd is the incoming segment's
 * velocity at a via sample, qd0 and qdf at the ends; the acceleration, an impulse, is reported 0);
 * then the samples are the toolbox's `mstraj(vias, dt, 0, qdmax)` to 1e-12 (fixture test).
 *
 * How it differs from `mstraj`, on purpose (figures for the fixture case: vias (0, 0), (1, 0.5),
 * (1.5, -0.5), (0.5, 0), dt = 0.05 s, tacc = 0.4 s, qdmax = (1, 0.8); see docs/figures.md):
 * - The sample at t = 0: here row 0 is the start at t = 0. The toolbox leaves the start out and
 *   stamps its first row, the state at dt, t = 0, so its time stamps lag its samples by one dt
 *   (with tacc = 0 its 65 rows are rows 1-65 of these 66).
 * - The segment-time rule: here T_i is the straight-line time of the slowest axis, and the blends
 *   are centred on the via points, so a blend neither adds to nor takes from the segments; the
 *   toolbox adds each blend time to the following segment's travel time (half a blend for the
 *   first) and makes every segment at least 2 tacc. The same path takes 74 samples (3.65 s) here,
 *   85 there (its last stamped 4.2 s); the vias after the start are passed at 1.2, 2.45, 3.45 s
 *   here, at 1.2, 2.85, 4.25 s by the toolbox's own `arrive`.
 * - Never above qdmax: a blend's velocity lies between those of the segments it joins, so every
 *   |qd_j| <= qdmax_j (or <= |qd0_j|, |qdf_j| where those are larger). The toolbox starts and ends
 *   with half blends that must cover a full blend's distance, so its velocity overshoots qdmax
 *   there: 1.198 qdmax on the first axis in the fixture case (up to 37 % in general); here the
 *   peak is 1.000 qdmax on both axes. The interior blends are the same quintic as the toolbox's.
 * With `qddmax` the blend times are made long enough that |qdd_j| <= qddmax_j too.
 *
 * @throws InputError for fewer than 2 via points, ragged or non-finite rows, both or neither of
 *   qdmax / tsegment, non-positive limits and times, or tacc, qd0, qdf of the wrong length.
 */
export function viaPath(vias: readonly (readonly number[])[], options: ViaOptions = {}): ViaTrajectory {
  if (!Array.isArray(vias) || vias.length < 2) {
    throw new InputError(
      `vias must be an array of at least 2 points (start and goal), got ${describeValue(vias)}`,
      'vias',
    );
  }
  // Every segment lasts at least one period, so a path of more points than MAX_SAMPLES can never
  // be sampled: refused before any point is read.
  if (vias.length > MAX_SAMPLES) {
    throw new InputError(
      `vias must be at most ${MAX_SAMPLES} points (each segment lasts at least one sample period), got ${vias.length}`,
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
  const shared = !Array.isArray(options.tacc);
  let tau = blendTimes(options.tacc, m);
  const qd0 = options.qd0 === undefined ? new Array<number>(nj).fill(0) : vector(options.qd0, 'qd0', nj);
  const qdf = options.qdf === undefined ? new Array<number>(nj).fill(0) : vector(options.qdf, 'qdf', nj);
  const qdmax = options.qdmax === undefined ? null : perAxis(options.qdmax, 'qdmax', nj, 'units per second');
  const qddmax =
    options.qddmax === undefined ? null : perAxis(options.qddmax, 'qddmax', nj, 'units per second^2');
  const tsegment = qdmax ? null : vector(options.tsegment, 'tsegment', m - 1);
  tsegment?.forEach((x, i) => positive(x, `tsegment[${i}]`, 's'));
  const peak = blend === 'quintic' ? 1.5 : 1;
  // Blend times, the moved start and goal, segment times and velocities: raising a blend time for
  // qddmax moves the start and goal and can lengthen short segments, which changes the velocities;
  // repeat until the blend times needed stop growing.
  let V: number[][] = P;
  let T: number[] = [];
  let v: number[][] = [];
  for (let iter = 0; iter < 50; iter++) {
    tau = tau.map((x) => ceilTo(x, dt));
    V = P.map((row) => [...row]);
    V[0] = P[0]!.map((x, j) => x + (qd0[j]! * tau[0]!) / 2);
    V[m - 1] = P[m - 1]!.map((x, j) => x - (qdf[j]! * tau[m - 1]!) / 2);
    T = [];
    for (let i = 0; i < m - 1; i++) {
      let Ti = tsegment ? tsegment[i]! : 0;
      if (qdmax)
        for (let j = 0; j < nj; j++) Ti = Math.max(Ti, Math.abs(V[i + 1]![j]! - V[i]![j]!) / qdmax[j]!);
      T.push(Math.max(ceilTo(Ti, dt), ceilTo((tau[i]! + tau[i + 1]!) / 2, dt), dt));
    }
    v = T.map((Ti, i) => V[i]!.map((x, j) => (V[i + 1]![j]! - x) / Ti));
    if (!qddmax) break;
    const need = P.map((_, k) => {
      let n = 0;
      for (let j = 0; j < nj; j++) {
        const dv = Math.abs((k < m - 1 ? v[k]![j]! : qdf[j]!) - (k > 0 ? v[k - 1]![j]! : qd0[j]!));
        n = Math.max(n, (peak * dv) / qddmax[j]!);
      }
      return n;
    });
    const want = shared ? need.map(() => Math.max(...need)) : need;
    if (want.every((x, k) => x <= tau[k]! * (1 + 1e-12))) break;
    tau = tau.map((x, k) => Math.max(x, want[k]!));
  }
  const half = tau.map((x) => x / 2);
  const arrive: number[] = [half[0]!];
  for (let i = 0; i < m - 1; i++) arrive.push(arrive[i]! + T[i]!);
  const N = Math.round((arrive[m - 1]! + half[m - 1]!) / dt);
  const tf = N * dt;
  if (!(N + 1 <= MAX_SAMPLES)) {
    const ms = `${+(dt * 1000).toFixed(3)} ms`;
    throw new InputError(
      `the via path would have ${Number.isFinite(N) ? N + 1 : N} samples (${+tf.toFixed(2)} s at ${ms}); ` +
        `at most ${MAX_SAMPLES} are allowed (${+((MAX_SAMPLES - 1) * dt).toFixed(2)} s at ${ms})`,
      options.qdmax === undefined ? 'tsegment' : 'qdmax',
    );
  }
  /** Velocity before via k (qd0 for the start) and after it (qdf for the goal). */
  const vIn = (k: number) => (k === 0 ? qd0 : v[k - 1]!);
  const vOut = (k: number) => (k === m - 1 ? qdf : v[k]!);

  const t = new Array<number>(N + 1);
  const q: number[][] = new Array(N + 1);
  const qd: number[][] = new Array(N + 1);
  const qdd: number[][] = new Array(N + 1);
  let seg = 0; // the via whose blend or following segment contains the sample
  for (let s = 0; s <= N; s++) {
    const ts = s === N ? tf : s * dt;
    t[s] = ts;
    while (seg < m - 1 && ts > arrive[seg + 1]! - half[seg + 1]!) seg++;
    const rq = new Array<number>(nj);
    const rqd = new Array<number>(nj);
    const rqdd = new Array<number>(nj);
    const va = vIn(seg),
      vb = vOut(seg);
    const ta = tau[seg]!;
    const u = ts - (arrive[seg]! - half[seg]!);
    if (ta > 0 && u <= ta) {
      // In the blend around via `seg` (the first starts from the start itself).
      const sg = u / ta;
      for (let j = 0; j < nj; j++) {
        const v0 = va[j]!;
        const dv = vb[j]! - v0;
        const start = seg === 0 ? P[0]![j]! : V[seg]![j]! - v0 * half[seg]!;
        if (blend === 'quintic') {
          rq[j] = start + v0 * u + dv * ta * sg * sg * sg * (1 - sg / 2);
          rqd[j] = v0 + dv * sg * sg * (3 - 2 * sg);
          rqdd[j] = (6 * dv * sg * (1 - sg)) / ta;
        } else {
          rq[j] = start + v0 * u + (dv * u * u) / (2 * ta);
          rqd[j] = v0 + dv * sg;
          rqdd[j] = dv / ta;
        }
      }
    } else {
      // On the straight segment after via `seg`.
      for (let j = 0; j < nj; j++) {
        const vj = vb[j]!;
        rq[j] = V[seg]![j]! + vj * (ts - arrive[seg]!);
        rqd[j] = vj;
        rqdd[j] = 0;
      }
    }
    q[s] = rq;
    qd[s] = rqd;
    qdd[s] = rqdd;
  }
  q[0] = [...P[0]!];
  qd[0] = [...qd0];
  q[N] = [...P[m - 1]!];
  qd[N] = [...qdf];
  if (tau[0] === 0) qdd[0] = new Array<number>(nj).fill(0);
  if (tau[m - 1] === 0) qdd[N] = new Array<number>(nj).fill(0);

  const phases: Phase[] = [];
  for (let k = 0; k < m; k++) {
    if (tau[k]! > 0) phases.push({ name: 'blend', t0: arrive[k]! - half[k]!, t1: arrive[k]! + half[k]! });
    if (k < m - 1 && T[k]! - half[k]! - half[k + 1]! > 1e-12)
      phases.push({ name: 'segment', t0: arrive[k]! + half[k]!, t1: arrive[k + 1]! - half[k + 1]! });
  }
  const missK = blend === 'quintic' ? 3 / 32 : 1 / 8;
  const miss = P.map((_, k) => {
    if (k === 0 || k === m - 1 || tau[k] === 0) return 0;
    let worst = 0;
    for (let j = 0; j < nj; j++)
      worst = Math.max(worst, Math.abs(v[k]![j]! - v[k - 1]![j]!) * missK * tau[k]!);
    return worst;
  });
  finiteOutput('viaPath', q, qd, qdd);
  return {
    t,
    q,
    qd,
    qdd,
    source: 'viaPath',
    phases,
    arrive,
    miss,
    blendTimes: tau,
    tacc: Math.max(...tau),
    segmentTimes: T,
  };
}

/** The blend time of each of the m via points from the `tacc` option (checked, seconds >= 0). */
function blendTimes(tacc: ViaOptions['tacc'], m: number): number[] {
  if (tacc === undefined) return new Array<number>(m).fill(0);
  const one = (x: unknown, field: string) => {
    const v = finite(x, field, 'a blend time in seconds >= 0');
    if (v < 0) throw new InputError(`${field} must be a blend time in seconds >= 0, got ${v}`, field);
    return v;
  };
  if (!Array.isArray(tacc)) return new Array<number>(m).fill(one(tacc, 'tacc'));
  if (tacc.length !== m) {
    throw new InputError(
      `tacc must be one blend time, or one per via point (${m}, start and goal included), got ${tacc.length}`,
      'tacc',
    );
  }
  return tacc.map((x, k) => one(x, `tacc[${k}]`));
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
 * sample by {@link followPath}, exactly as {@link ctraj} does (the branch continuing from the
 * previous sample; stops with the sample and the reason when the path leaves the workspace, breaks
 * a limit or would make the joints jump).
 * qd, qdd are analytic through the Jacobian. Straight segments of the pen between via points; the
 * corners are cut by the blends (the pen passes within `path.miss[k]` cm / rad of via k).
 */
export function viaPathCartesian(
  arm: FollowChain,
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
