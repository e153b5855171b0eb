/**
 * The kinematics of one chain as an explicit object, for hot loops (Cartesian paths, samplers,
 * writing, plots): {@link ArmSolver} checks the chain once, when it is made, and keeps its numbers
 * and its own IK working record, so its forwardInto and solveInto do no lookup and no allocation.
 * Nothing is kept at module level: two solvers never share state, and a solver's only state is its
 * chain's numbers (fixed) and the scratch record each solveInto overwrites.
 *
 * The free functions (forward, forwardInto, inverse, solve) give the same results for one-off
 * calls; they look the chain's numbers up by identity each time.
 */
import type { Chain, JointVector, Pose } from '../arm/model';
import { checkJoints, checkPose } from './check';
import { chainParams, type ChainParams } from './params';
import { IkBranches, SINGULAR_TOL, branchesOf, checkSingularTol } from './branches';
import { eq8Into } from './forward';
import { checkPreference, pickElbow, type Elbow } from './elbow';
import type { SolveOptions } from './inverse';

export class ArmSolver {
  private readonly p: ChainParams;
  private readonly b = new IkBranches();

  /** @throws InputError on an invalid chain (every bad field named). */
  constructor(chain: Chain) {
    this.p = chainParams(chain);
  }

  /**
   * Allocation-free forward kinematics (eq 8): writes [x (cm), y (cm), phi (rad, wrapped)] into
   * `out` and returns it; the same maths as {@link forwardInto}.
   * @throws InputError on a non-finite q.
   */
  forwardInto<T extends Float64Array | number[]>(q: JointVector, out: T): T {
    return eq8Into(this.p, q, out);
  }

  /**
   * Allocation-free {@link solve}: the closed-form IK with both branches, the limit check and the
   * choice of {@link chooseSolution} (same options, the same rule), writing the chosen joint angles
   * (rad) into out[0..2]. Returns the chosen elbow, or null when no solution is within limits (then
   * out is untouched; call {@link inverse} or {@link solve} for the reason). A singular pose's
   * single solution is reported as 'down' (theta2 = 0 or pi).
   * @throws InputError on a non-finite pose or bad options.
   */
  solveInto(pose: Pose, out: Float64Array | number[], options?: SolveOptions): Elbow | null {
    checkPose(pose);
    const tol = checkSingularTol(options?.singularTol);
    const current = options?.current;
    if (current !== undefined) checkJoints(current, 'current');
    checkPreference(options?.prefer);
    const b = branchesOf(this.p, pose.x, pose.y, pose.phi, current, tol, this.b, false);
    const pick = pickElbow(b, options?.prefer, options?.strictElbow);
    if (pick !== null) {
      const q = pick === 'up' ? b.up : b.down;
      out[0] = q[0]!;
      out[1] = q[1]!;
      out[2] = q[2]!;
    }
    return pick;
  }

  /**
   * Both IK branches of the pen pose (x, y in cm, phi in rad) into `out`, for path followers that
   * apply {@link pickElbow} themselves (the Cartesian follower, its continuity check): with no
   * lookup and no allocation, and exact in what the elbow rule reads (upOk, downOk, merged, travel,
   * the branch that qualifies; a branch out of range is left at its first joint that does not fit).
   * `current`, when given, is 3 finite joint angles (rad) the travel is measured from.
   * @throws InputError on a non-finite x, y, phi or current.
   */
  branchesInto(x: number, y: number, phi: number, out: IkBranches, current?: ArrayLike<number>): IkBranches {
    if (!(Number.isFinite(x) && Number.isFinite(y) && Number.isFinite(phi))) checkPose({ x, y, phi });
    if (current !== undefined) checkJoints(current as JointVector, 'current');
    return branchesOf(this.p, x, y, phi, current, SINGULAR_TOL, out, false);
  }
}
