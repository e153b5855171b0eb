/**
 * The elbow branches of the 3R arm and the one rule that chooses between them.
 *
 * For a reachable pen pose the closed-form IK has two solutions, mirror images about the line from
 * the base to the wrist: theta2 < 0 ('up') and theta2 > 0 ('down'). On the reach circles (fully
 * stretched or folded) they are one solution. Every place that drives the arm (solve, solveInto,
 * chooseSolution, the Cartesian follower) chooses with {@link pickElbow}.
 */
import type { Chain } from '../arm/model';
import { wrapAngle } from '../arm/units';
import { InputError, describeValue } from '../errors';
import { LIMIT_TOL_RAD } from './ranges';

/** The elbow branches: 'up' is theta2 in (-pi, 0), 'down' is theta2 in [0, pi]. */
export const ELBOWS = ['up', 'down'] as const;
/** An elbow branch of an IK solution. */
export type Elbow = (typeof ELBOWS)[number];

/**
 * The elbow branch a theta2 (rad) is on, whatever turn it is written in: a joint whose range is
 * wider than a turn may hold theta2 = 320 deg, which is -40 deg, elbow up.
 */
export function elbowOf(theta2: number): Elbow {
  return wrapAngle(theta2) < 0 ? 'up' : 'down';
}

/** What a user can ask for: the branch nearest the current joints, or one elbow. */
export const ELBOW_PREFERENCES = ['nearest', 'up', 'down'] as const;
/** The user's elbow preference ('nearest' is the default everywhere). */
export type ElbowPreference = (typeof ELBOW_PREFERENCES)[number];

/** The facts the rule decides on, for one pose. */
export interface BranchFacts {
  /** Each branch exists and has every joint within its limits. */
  readonly upOk: boolean;
  readonly downOk: boolean;
  /**
   * The branches coincide (|sin theta2| at or below the singularity tolerance, or the single
   * solution of a pose on a reach circle): the solution counts as either elbow.
   */
  readonly merged: boolean;
  /**
   * Squared joint travel from the current joints to each branch (rad^2), or NaN when there are no
   * current joints to compare with.
   */
  readonly travelUp: number;
  readonly travelDown: number;
}

/**
 * The one rule for choosing the elbow branch to drive to. Only branches within the limits qualify.
 *
 * 1. `prefer` 'up' or 'down': that branch when it qualifies (a merged solution counts as either);
 *    otherwise, with `strict`, none; without, go on to rule 2.
 * 2. Both qualify and the current joints are known: the one with less joint travel from them (ties
 *    go to 'up'), so a move along a path stays on its branch.
 * 3. Otherwise the one that qualifies, 'up' first when both do.
 *
 * Returns null when no branch qualifies (or none on the strict preference).
 */
export function pickElbow(f: BranchFacts, prefer: ElbowPreference = 'nearest', strict = false): Elbow | null {
  if (prefer !== 'nearest') {
    const want = prefer === 'up' ? f.upOk : f.downOk;
    if (want) return prefer;
    if (f.merged && (f.upOk || f.downOk)) return f.upOk ? 'up' : 'down';
    if (strict) return null;
  }
  if (f.upOk && f.downOk) {
    return f.travelDown < f.travelUp ? 'down' : 'up';
  }
  return f.upOk ? 'up' : f.downOk ? 'down' : null;
}

/** Throws unless `prefer` is undefined (the default, 'nearest') or one of {@link ELBOW_PREFERENCES}. */
export function checkPreference(prefer: unknown, field = 'prefer'): void {
  if (prefer === undefined || prefer === 'nearest' || prefer === 'up' || prefer === 'down') return;
  throw new InputError(
    `${field} must be one of ${ELBOW_PREFERENCES.join(', ')}, got ${describeValue(prefer)}`,
    field,
  );
}

/**
 * Which elbow branches the chain's theta2 range allows at all: 'down' needs some theta2 > 0, 'up'
 * some theta2 < 0 (the paper's [-120, 0] deg allows only 'up'; theta2 = 0 exactly, full stretch,
 * counts as either and so makes neither possible on its own). Without limits, both.
 */
export function elbowsInRange(chain: Chain): { readonly up: boolean; readonly down: boolean } {
  const r = chain.limits?.[1];
  if (!r) return { up: true, down: true };
  return { up: r[0] < -LIMIT_TOL_RAD, down: r[1] > LIMIT_TOL_RAD };
}
