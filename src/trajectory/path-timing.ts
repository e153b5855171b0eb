/**
 * Time scaling along the path: the fastest timing s(t) of a Cartesian straight line that keeps
 * every joint within its speed and acceleration limits, slowing down only where the joints need
 * it (at a singular pose such as home, at full stretch, where the joints' rates blow up).
 *
 * A line p(s) = p0 + s (p1 - p0), s in [0, 1], followed by IK gives the joints q(s) and, through
 * the Jacobian, their path derivatives q'(s) and q''(s). With x = sd^2 (the squared path speed) and
 * u = sdd, the joint rates are
 *
 *     qd = q' sd,        qdd = q' u + q'' x
 *
 * so the limits read |q'_j| sqrt(x) <= maxSpeed_j and |q'_j u + q''_j x| <= maxAccel_j: bounds on
 * x, and for each x an interval [umin(x), umax(x)] of allowed u. On a grid s_0 = 0 < ... < s_M = 1
 * (dense at both ends, where singular poses sit) with u constant on each interval,
 * x_{i+1} = x_i + 2 u_i (s_{i+1} - s_i). The time-optimal timing is then found by reachability
 * (Pham & Pham, "A new approach to time-optimal path parameterization based on reachability
 * analysis", IEEE T-RO 2018): a backward pass gives the largest x_i from which the arm can still
 * stop at the end (x_M = 0), a forward pass from rest (x_0 = 0) takes the largest u that stays
 * within it. The time of each interval is 2 ds / (sqrt(x_i) + sqrt(x_{i+1})).
 *
 * The grid's limits are met only at its points, so they are used with a margin (speed 97 %,
 * acceleration 90 %), and the line sampled at the stream period is checked ({@link checkTrajectory})
 * and stretched uniformly until it fits ({@link stretchToFit}).
 */
import type { ArmModel, Pose } from '../arm/model';
import { linePath } from './ctraj';
import { followPath, type CartesianResult, type FollowOptions } from './follow';
import { fixedRateDuration } from './time';

/** Grid intervals along the line. */
const M = 400;
/** Share of the limits the grid plans with (the samples between grid points are checked after). */
const SPEED_MARGIN = 0.97;
const ACCEL_MARGIN = 0.9;

/** A timing of the line: path-time t_i at each grid point s_i, and x_i = sd^2 there. */
export interface PathTiming {
  readonly s: Float64Array;
  readonly t: Float64Array;
  readonly x: Float64Array;
  /** The duration, s (t at s = 1). */
  readonly duration: number;
}

/** Grid points clustered at both ends: s_i = (1 - cos(pi i / M)) / 2. */
function grid(): Float64Array {
  const s = new Float64Array(M + 1);
  for (let i = 0; i <= M; i++) s[i] = (1 - Math.cos((Math.PI * i) / M)) / 2;
  s[0] = 0;
  s[M] = 1;
  return s;
}

/**
 * The time-optimal timing of the line from pose0 to pose1 under the joints' limits, or a string
 * saying why the line cannot be followed (as ctraj says it) or timed.
 */
export function timeAlongLine(
  arm: ArmModel,
  pose0: Pose,
  pose1: Pose,
  maxSpeed: readonly number[],
  maxAccel: readonly number[],
  options: FollowOptions,
): PathTiming | CartesianResult {
  const s = grid();
  const ones = new Array<number>(M + 1).fill(1);
  const zeros = new Array<number>(M + 1).fill(0);
  // With s as the "time", sd = 1 and sdd = 0, the follower's rates are the path derivatives.
  const grid1 = Array.from(s);
  const path = followPath(arm, linePath(pose0, pose1, grid1, { s: grid1, sd: ones, sdd: zeros }), options);
  if (!path.ok) return path;
  const d1 = path.traj.qd,
    d2 = path.traj.qdd;
  const nj = maxSpeed.length;
  const vmax = maxSpeed.map((v) => v * SPEED_MARGIN);
  const amax = maxAccel.map((a) => a * ACCEL_MARGIN);

  // The largest x at each point from the speed limits (and from joints with q' = 0, whose
  // acceleration is q'' x alone).
  const xv = new Float64Array(M + 1);
  for (let i = 0; i <= M; i++) {
    let lim = Infinity;
    for (let j = 0; j < nj; j++) {
      const a = Math.abs(d1[i]![j]!),
        b = Math.abs(d2[i]![j]!);
      if (a > 0) lim = Math.min(lim, (vmax[j]! / a) ** 2);
      else if (b > 0) lim = Math.min(lim, amax[j]! / b);
    }
    xv[i] = lim;
  }
  // The interval [ur[0], ur[1]] of u allowed at point i with x: each joint gives
  // |q' u + q'' x| <= amax (written into a scratch pair: this runs some 70,000 times per line).
  const ur = new Float64Array(2);
  const uRange = (i: number, x: number): Float64Array => {
    let lo = -Infinity,
      hi = Infinity;
    const r1 = d1[i]!,
      r2 = d2[i]!;
    for (let j = 0; j < nj; j++) {
      const a = r1[j]!,
        b = r2[j]! * x;
      if (a === 0) continue;
      const u1 = (-amax[j]! - b) / a,
        u2 = (amax[j]! - b) / a;
      lo = Math.max(lo, Math.min(u1, u2));
      hi = Math.min(hi, Math.max(u1, u2));
    }
    ur[0] = lo;
    ur[1] = hi;
    return ur;
  };
  // Backward: the largest x_i from which x_{i+1} <= b_{i+1} can be reached (and x stays >= 0).
  const b = new Float64Array(M + 1);
  b[M] = 0;
  for (let i = M - 1; i >= 0; i--) {
    const ds = s[i + 1]! - s[i]!;
    const ok = (x: number) => {
      const u = uRange(i, x);
      return u[0]! <= u[1]! && x + 2 * ds * u[0]! <= b[i + 1]! && x + 2 * ds * u[1]! >= 0;
    };
    // The allowed x form an interval [0, xb] (the conditions are convex in x): bisection.
    let lo = 0,
      hi = Number.isFinite(xv[i]!) ? xv[i]! : 1e12;
    if (ok(hi)) b[i] = hi;
    else {
      // 50 halvings: x to about 1e-15 of its bound.
      for (let k = 0; k < 50; k++) {
        const mid = (lo + hi) / 2;
        if (ok(mid)) lo = mid;
        else hi = mid;
      }
      b[i] = lo;
    }
  }
  // Forward from rest: the largest u that stays within the backward bound.
  const x = new Float64Array(M + 1);
  const t = new Float64Array(M + 1);
  x[0] = 0;
  for (let i = 0; i < M; i++) {
    const ds = s[i + 1]! - s[i]!;
    const hi = uRange(i, x[i]!)[1]!;
    x[i + 1] = Math.max(0, Math.min(b[i + 1]!, x[i]! + 2 * ds * hi));
    const v = Math.sqrt(x[i]!) + Math.sqrt(x[i + 1]!);
    t[i + 1] = t[i]! + (v > 0 ? (2 * ds) / v : Infinity);
  }
  x[M] = 0;
  return { s, t, x, duration: t[M]! };
}

/**
 * The path parameter and its rates at the sample times k dt of a timing stretched uniformly to
 * `duration` (>= timing.duration): s(t) = s_path(t / k), sd / k, sdd / k^2 with k = duration /
 * timing.duration. On each grid interval u is constant, so s is a parabola in time there.
 */
export function sampleTiming(
  timing: PathTiming,
  duration: number,
  dt: number,
): { t: number[]; s: number[]; sd: number[]; sdd: number[] } {
  const T = fixedRateDuration(duration, dt);
  const n = Math.round(T / dt);
  const k = T / timing.duration;
  const t: number[] = [],
    s: number[] = [],
    sd: number[] = [],
    sdd: number[] = [];
  let i = 0;
  for (let m = 0; m <= n; m++) {
    const tm = m === n ? T : m * dt;
    const tau = Math.min(timing.duration, tm / k);
    while (i < M - 1 && timing.t[i + 1]! <= tau) i++;
    const ds = timing.s[i + 1]! - timing.s[i]!;
    const u = (timing.x[i + 1]! - timing.x[i]!) / (2 * ds);
    const v0 = Math.sqrt(timing.x[i]!);
    const dtau = tau - timing.t[i]!;
    t.push(tm);
    s.push(Math.min(1, timing.s[i]! + v0 * dtau + (u * dtau * dtau) / 2));
    sd.push(Math.max(0, v0 + u * dtau) / k);
    sdd.push(u / (k * k));
  }
  s[n] = 1;
  sd[n] = 0;
  sd[0] = 0;
  return { t, s, sd, sdd };
}
