/**
 * Cartesian straight lines of the pen (the Robotics Toolbox's `ctraj`): the line as a sampled path
 * ({@link linePath}) and followed by the closed-form IK ({@link ctraj}).
 */
import type { Pose } from '../arm/model';
import { angleDiff } from '../arm/units';
import { checkPose } from '../kinematics/check';
import {
  followCartesian,
  type CartesianPath,
  type CartesianResult,
  type FollowChain,
  type FollowOptions,
} from './follow';
import { PROFILE_TABLE, checkProfile } from './profiles';
import type { Profile, Trajectory1 } from './types';
import { timeVector } from './validate';
import { InputError, describeValue } from '../errors';

/** The path parameter with its rates: s from 0 (pose0) to 1 (pose1), sd per second, sdd per second^2. */
export interface PathParameter {
  readonly s: readonly number[];
  readonly sd: readonly number[];
  readonly sdd: readonly number[];
}

export interface CtrajOptions extends FollowOptions {
  /** Time profile of the path parameter s(t) from 0 to 1 (default 'lspb', as the toolbox). */
  readonly profile?: Profile;
  /**
   * LSPB only: the cruise rate of the path parameter s, per second (the pen's cruise speed along
   * the line is V L for a line of length L). It must lie in [1 / tf, 2 / tf]; default 1.5 / tf, as
   * the toolbox. A V given with another profile is refused.
   */
  readonly V?: number;
  /**
   * The path parameter at each sample instead of a profile, as the toolbox's `ctraj(T0, T1, s)`:
   * one value per sample time, in [0, 1] (0 is pose0, 1 is pose1; it may go back and forth). Either
   * the values alone, whose rates are then second-order finite differences over t, or a
   * trajectory with its own rates, e.g. `quintic(0, 1, t)` (its q, qd, qdd are s, sd, sdd).
   * Not together with `profile` or `V`.
   */
  readonly s?: readonly number[] | Pick<Trajectory1, 'q' | 'qd' | 'qdd'>;
}

/**
 * The path parameter s(t), 0 -> 1 over the sample times, with its rates (per second): the given
 * profile from 0 to 1 (lspb with its default V = 1.5 / tf, as the toolbox's ctraj). @internal
 */
export function pathParameter(t: readonly number[], profile: Profile, V?: number): Trajectory1 {
  // The table's shape; a name not in the table is refused (it used to run as LSPB).
  return PROFILE_TABLE[checkProfile(profile, 'profile')].path(t, V);
}

/**
 * dy/dt at every sample, second order on any spacing: the derivative of the parabola through
 * samples k - 1, k, k + 1 (the three first or last at the ends); a straight line for 2 samples.
 */
function derivative(t: readonly number[], y: readonly number[]): number[] {
  const n = t.length;
  if (n === 2) {
    const d = (y[1]! - y[0]!) / (t[1]! - t[0]!);
    return [d, d];
  }
  const out = new Array<number>(n);
  for (let k = 0; k < n; k++) {
    const c = k === 0 ? 1 : k === n - 1 ? n - 2 : k; // centre of the three samples used
    const t0 = t[c - 1]!,
      t1 = t[c]!,
      t2 = t[c + 1]!;
    const x = t[k]!;
    // Derivative at x of the Lagrange parabola through (t0, y0), (t1, y1), (t2, y2).
    out[k] =
      (y[c - 1]! * (2 * x - t1 - t2)) / ((t0 - t1) * (t0 - t2)) +
      (y[c]! * (2 * x - t0 - t2)) / ((t1 - t0) * (t1 - t2)) +
      (y[c + 1]! * (2 * x - t0 - t1)) / ((t2 - t0) * (t2 - t1));
  }
  return out;
}

function checkParameter(values: unknown, field: string, n: number, unit: boolean): readonly number[] {
  if (!Array.isArray(values) && !ArrayBuffer.isView(values)) {
    throw new InputError(
      `${field} must be an array of ${n} numbers (one per sample), got ${describeValue(values)}`,
      field,
    );
  }
  const a = values as ArrayLike<unknown>;
  if (a.length !== n) {
    throw new InputError(`${field} must have one value per sample time: ${n}, got ${a.length}`, field);
  }
  for (let k = 0; k < n; k++) {
    const v = a[k];
    if (typeof v !== 'number' || !Number.isFinite(v) || (unit && (v < 0 || v > 1))) {
      throw new InputError(
        `${field}[${k}] must be a ${unit ? 'path parameter in [0, 1]' : 'finite number'}, got ${describeValue(v)}`,
        `${field}[${k}]`,
      );
    }
  }
  return a as readonly number[];
}

/** The `s` option of {@link ctraj}, checked, with its rates. */
function givenParameter(s: NonNullable<CtrajOptions['s']>, t: readonly number[]): PathParameter {
  if (Array.isArray(s) || ArrayBuffer.isView(s)) {
    const v = checkParameter(s, 's', t.length, true);
    const sd = derivative(t, v);
    return { s: v, sd, sdd: derivative(t, sd) };
  }
  const tr = s as Pick<Trajectory1, 'q' | 'qd' | 'qdd'>;
  if (tr === null || typeof tr !== 'object') {
    throw new InputError(
      `s must be an array of path parameters in [0, 1] or a trajectory {q, qd, qdd}, got ${describeValue(s)}`,
      's',
    );
  }
  return {
    s: checkParameter(tr.q, 's.q', t.length, true),
    sd: checkParameter(tr.qd, 's.qd', t.length, false),
    sdd: checkParameter(tr.qdd, 's.qdd', t.length, false),
  };
}

/**
 * The straight line of the pen from pose0 to pose1 as a sampled path, at the path parameter `s`:
 *
 *     p(t) = p0 + s(t) (p1 - p0),  pd = sd (p1 - p0),  pdd = sdd (p1 - p0)
 *
 * (x, y in cm; phi turns the shorter way, dphi = wrap(phi1 - phi0), and is not wrapped along the
 * way). Where s = 1 the pose is pose1 exactly. Follow it with {@link followPath}, or use
 * {@link ctraj}, which does both.
 * @throws InputError for a non-finite pose, a bad time vector or rates not one per sample.
 */
export function linePath(pose0: Pose, pose1: Pose, t: readonly number[], s: PathParameter): CartesianPath {
  checkPose(pose0, 'pose0');
  checkPose(pose1, 'pose1');
  timeVector(t);
  const n = t.length;
  checkParameter(s?.s, 's', n, false);
  checkParameter(s.sd, 'sd', n, false);
  checkParameter(s.sdd, 'sdd', n, false);
  const dx = pose1.x - pose0.x,
    dy = pose1.y - pose0.y,
    dp = angleDiff(pose0.phi, pose1.phi);
  const X = new Float64Array(3 * n);
  const Xd = new Float64Array(3 * n);
  const Xdd = new Float64Array(3 * n);
  for (let k = 0, i = 0; k < n; k++, i += 3) {
    const sk = s.s[k]!,
      sdk = s.sd[k]!,
      sddk = s.sdd[k]!;
    // p0 + (p1 - p0) can differ from p1 by an ulp: the end pose exactly where s is 1.
    X[i] = sk === 1 ? pose1.x : pose0.x + sk * dx;
    X[i + 1] = sk === 1 ? pose1.y : pose0.y + sk * dy;
    X[i + 2] = pose0.phi + sk * dp;
    Xd[i] = sdk * dx;
    Xd[i + 1] = sdk * dy;
    Xd[i + 2] = sdk * dp;
    Xdd[i] = sddk * dx;
    Xdd[i + 1] = sddk * dy;
    Xdd[i + 2] = sddk * dp;
  }
  return { t, pose: X, velocity: Xd, acceleration: Xdd };
}

/**
 * Cartesian straight line of the pen from pose0 to pose1 over the sample times `t` (seconds from 0):
 *
 *     p(t) = p0 + s(t) (p1 - p0),   (x, y in cm; phi turns the shorter way, dphi = wrap(phi1 - phi0))
 *
 * with s(t) from the profile (trapezoidal by default, as the Robotics Toolbox's `ctraj`, whose s(t)
 * the fixture test checks) or given as `options.s` (the toolbox's `s`), and the joints from the
 * closed-form IK at every sample by {@link followPath}: the first sample on the branch the elbow
 * rule picks from `options.current` (default the arm's home) or `options.elbow`, every later one
 * continuing from the previous, so the arm never swaps elbow mid-line.
 *
 * qd and qdd are analytic: the pen's velocity (p1 - p0) sd and acceleration (p1 - p0) sdd mapped
 * through the Jacobian (see `jointRates` in follow.ts), not finite differences; only at a singular
 * sample (|sin theta2| < 1e-9, e.g. starting at home at full stretch) where the Jacobian cannot be
 * inverted are they finite differences of the neighbouring samples (listed in `singularSamples`;
 * a sample at rest keeps qd = 0).
 *
 * Instead of a silently wrong path it returns `{ ok: false, sample, t, kind, reason }` at the first
 * sample that is out of reach (`unreachable`: beyond reach / inside the inner hole, also between
 * samples), outside the joint limits on every branch (`limit`), or where the joints would jump
 * (`jump`: the solution is not continuous along the line, e.g. the arm would have to snap to the
 * other elbow or a joint wrap through its stops; decided between the samples, so it does not depend
 * on how finely the line is sampled).
 *
 * With the lspb profile, `traj.phases` holds the accel / cruise / decel intervals of s(t).
 * For speed limits use {@link scaledCtraj}, which picks tf.
 *
 * @throws InputError for an invalid arm, pose, time vector or s, or an unknown profile.
 */
export function ctraj(
  arm: FollowChain,
  pose0: Pose,
  pose1: Pose,
  t: readonly number[],
  options: CtrajOptions = {},
): CartesianResult {
  checkPose(pose0, 'pose0');
  checkPose(pose1, 'pose1');
  timeVector(t);
  if (options.s !== undefined) {
    if (options.profile !== undefined || options.V !== undefined) {
      throw new InputError(
        `s gives the path parameter itself; leave out ${options.profile !== undefined ? 'profile' : 'V'}`,
        options.profile !== undefined ? 'profile' : 'V',
      );
    }
    const path = linePath(pose0, pose1, t, givenParameter(options.s, t));
    return followCartesian(arm, t, path.pose, path.velocity, path.acceleration, 'ctraj', options);
  }
  const prof = checkProfile(options.profile, 'profile', 'lspb');
  const s = pathParameter(t, prof, options.V);
  const path = linePath(pose0, pose1, t, { s: s.q, sd: s.qd, sdd: s.qdd });
  const r = followCartesian(arm, t, path.pose, path.velocity, path.acceleration, 'ctraj', options);
  // The accel / cruise / decel of s(t), for plots (lspb only).
  return r.ok && s.phases ? { ...r, traj: { ...r.traj, phases: s.phases } } : r;
}
