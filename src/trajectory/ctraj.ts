import type { ArmModel, Pose } from '../arm/model';
import { angleDiff } from '../arm/units';
import { checkPose } from '../kinematics/check';
import { cubic } from './cubic';
import { followCartesian, type CartesianResult, type FollowOptions } from './follow';
import { lspb } from './lspb';
import { quintic } from './quintic';
import type { Profile, Trajectory1 } from './types';
import { profile as checkProfile, timeVector } from './validate';

export interface CtrajOptions extends FollowOptions {
  /** Time profile of the path parameter s(t) from 0 to 1 (default 'lspb', as the toolbox). */
  readonly profile?: Profile;
}

/**
 * The path parameter s(t), 0 -> 1 over the sample times, with its rates (per second): the given
 * profile from 0 to 1 (lspb with its default V = 1.5 / tf, as the toolbox's ctraj). @internal
 */
export function pathParameter(t: readonly number[], profile: Profile): Trajectory1 {
  return profile === 'cubic' ? cubic(0, 1, t) : profile === 'quintic' ? quintic(0, 1, t) : lspb(0, 1, t);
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
  const s = pathParameter(t, prof);
  return followLine(arm, pose0, pose1, t, s.q, s.qd, s.qdd, options);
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
  param: 't' | 's' = 't',
): CartesianResult {
  const d = [pose1.x - pose0.x, pose1.y - pose0.y, angleDiff(pose0.phi, pose1.phi)];
  const n = t.length;
  const X: number[][] = new Array(n);
  const Xd: number[][] = new Array(n);
  const Xdd: number[][] = new Array(n);
  for (let k = 0; k < n; k++) {
    const sk = s[k]!,
      sdk = sd[k]!,
      sddk = sdd[k]!;
    X[k] = [pose0.x + sk * d[0]!, pose0.y + sk * d[1]!, pose0.phi + sk * d[2]!];
    Xd[k] = [sdk * d[0]!, sdk * d[1]!, sdk * d[2]!];
    Xdd[k] = [sddk * d[0]!, sddk * d[1]!, sddk * d[2]!];
  }
  // The end pose exactly when s ends at 1 (p0 + (p1 - p0) can differ from p1 by an ulp).
  if (s[n - 1] === 1) X[n - 1] = [pose1.x, pose1.y, pose0.phi + d[2]!];
  return followCartesian(arm, t, X, Xd, Xdd, 'ctraj', options, param);
}
