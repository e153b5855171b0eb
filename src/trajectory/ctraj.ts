import type { ArmModel, Pose } from '../arm/model';
import { angleDiff } from '../arm/units';
import { checkPose } from '../kinematics/check';
import { cubic } from './cubic';
import { followCartesian, type CartesianResult, type FollowOptions } from './follow';
import { lspb } from './lspb';
import { quintic } from './quintic';
import type { Profile, Trajectory1 } from './types';
import { profile as checkProfile, timeVector } from './validate';
import { InputError } from '../errors';

export interface CtrajOptions extends FollowOptions {
  /** Time profile of the path parameter s(t) from 0 to 1 (default 'lspb', as the toolbox). */
  readonly profile?: Profile;
  /**
   * LSPB only: the cruise rate of the path parameter s, per second (the pen's cruise speed along
   * the line is V L for a line of length L). It must lie in [1 / tf, 2 / tf]; default 1.5 / tf, as
   * the toolbox. A V given with another profile is refused.
   */
  readonly V?: number;
}

/**
 * The path parameter s(t), 0 -> 1 over the sample times, with its rates (per second): the given
 * profile from 0 to 1 (lspb with its default V = 1.5 / tf, as the toolbox's ctraj). @internal
 */
export function pathParameter(t: readonly number[], profile: Profile, V?: number): Trajectory1 {
  if (profile === 'cubic') return cubic(0, 1, t);
  if (profile === 'quintic') return quintic(0, 1, t);
  return V === undefined ? lspb(0, 1, t) : lspb(0, 1, t, { V });
}

/**
 * Cartesian straight line of the pen from pose0 to pose1 over the sample times `t` (seconds from 0):
 *
 *     p(t) = p0 + s(t) (p1 - p0),   (x, y in cm; phi turns the shorter way, dphi = wrap(phi1 - phi0))
 *
 * with s(t) from the profile (trapezoidal by default, as the Robotics Toolbox's `ctraj`, whose s(t)
 * the fixture test checks), and the joints from the closed-form IK at every sample, each sample
 * taking the solution within limits nearest to the previous one (the first: nearest to
 * `options.current`, default the arm's home, or on `options.elbow`), so the arm never swaps elbow
 * mid-line.
 *
 * qd and qdd are analytic: the pen's velocity (p1 - p0) sd and acceleration (p1 - p0) sdd mapped
 * through the Jacobian (see `jointRates` in follow.ts), not finite differences; only at a singular
 * sample (|sin theta2| < 1e-9, e.g. starting at home at full stretch) where the Jacobian cannot be
 * inverted are they finite differences of the neighbouring samples (listed in `singularSamples`;
 * a sample at rest keeps qd = 0).
 *
 * Instead of a silently wrong path it returns `{ ok: false, sample, t, kind, reason }` at the first
 * sample that is out of reach (`unreachable`: beyond reach / inside the inner hole), outside the
 * joint limits on every branch (`limit`), or where a joint step is not accounted for by the joint
 * velocities (`jump`: more than 1 deg and more than half of it unexplained by the trapezoid rule on
 * qd, i.e. the arm would have to snap to the other elbow or sweep through a singularity).
 *
 * With the lspb profile, `traj.phases` holds the accel / cruise / decel intervals of s(t).
 * For speed limits use {@link scaledCtraj}, which picks tf.
 *
 * @throws InputError for an invalid arm, pose or time vector, or an unknown profile.
 */
export function ctraj(
  arm: ArmModel,
  pose0: Pose,
  pose1: Pose,
  t: readonly number[],
  options: CtrajOptions = {},
): CartesianResult {
  checkPose(pose0, 'pose0');
  checkPose(pose1, 'pose1');
  timeVector(t);
  const prof = checkProfile(options.profile, 'profile', 'lspb');
  if (options.V !== undefined && prof !== 'lspb')
    throw new InputError(
      `V is the cruise rate of an LSPB profile; the profile is '${prof}' (leave V out, or use 'lspb')`,
      'V',
    );
  const s = pathParameter(t, prof, options.V);
  const r = followLine(arm, pose0, pose1, t, s.q, s.qd, s.qdd, options);
  // The accel / cruise / decel of s(t), for plots (lspb only).
  return r.ok && s.phases ? { ...r, traj: { ...r.traj, phases: s.phases } } : r;
}

/** The line p0 + s (p1 - p0) at the given s, sd, sdd, followed by IK. @internal */
export function followLine(
  arm: ArmModel,
  pose0: Pose,
  pose1: Pose,
  t: readonly number[],
  s: readonly number[],
  sd: readonly number[],
  sdd: readonly number[],
  options: FollowOptions,
): CartesianResult {
  const dx = pose1.x - pose0.x,
    dy = pose1.y - pose0.y,
    dp = angleDiff(pose0.phi, pose1.phi);
  const n = t.length;
  const X = new Float64Array(3 * n);
  const Xd = new Float64Array(3 * n);
  const Xdd = new Float64Array(3 * n);
  for (let k = 0, i = 0; k < n; k++, i += 3) {
    const sk = s[k]!,
      sdk = sd[k]!,
      sddk = sdd[k]!;
    X[i] = pose0.x + sk * dx;
    X[i + 1] = pose0.y + sk * dy;
    X[i + 2] = pose0.phi + sk * dp;
    Xd[i] = sdk * dx;
    Xd[i + 1] = sdk * dy;
    Xd[i + 2] = sdk * dp;
    Xdd[i] = sddk * dx;
    Xdd[i + 1] = sddk * dy;
    Xdd[i + 2] = sddk * dp;
  }
  // The end pose exactly when s ends at 1 (p0 + (p1 - p0) can differ from p1 by an ulp).
  if (s[n - 1] === 1) {
    X[3 * n - 3] = pose1.x;
    X[3 * n - 2] = pose1.y;
  }
  return followCartesian(arm, t, X, Xd, Xdd, 'ctraj', options);
}
