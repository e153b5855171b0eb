/**
 * The one shape of a move request: how the page, the settings document, the share link, programs
 * and the command line ask for a move to be planned (src/app/plan.ts plans it). Library units:
 * radians, seconds; an LSPB cruise speed in rad/s (joint space) or cm/s (Cartesian space).
 *
 * Where the move goes (the target pose, the elbow, via points) is kept beside it by each holder
 * (the App state, src/settings' SavedMove); how it is timed and shaped is this record, with one set
 * of defaults: {@link DEFAULT_MOVE}. Boundary conditions are always 3 numbers (zero: from and to
 * rest), never null; the settings document writes all-zero ones as null, for a student to read.
 */
import type { JointVector } from '../arm/model';
import type { Profile } from '../trajectory/types';

export const SPACES = ['joint', 'cartesian'] as const;
/** Joint space (each joint follows the profile) or a Cartesian straight line of the pen. */
export type Space = (typeof SPACES)[number];

export interface MoveRequest {
  readonly profile: Profile;
  readonly space: Space;
  /** Duration in seconds, or 'auto': as fast as the servos allow (speed and acceleration limits). */
  readonly duration: number | 'auto';
  /**
   * LSPB cruise speed, or null for the default 1.5 D / T. Joint space: rad/s of the joint that
   * travels farthest (the others scale with their travel, so all blend together); Cartesian space:
   * cm/s along the line.
   */
  readonly lspbV: number | null;
  /** Quintic (and cubic, velocities only) boundary conditions per joint (rad/s, rad/s^2), joint space only. */
  readonly qd0: JointVector;
  readonly qdf: JointVector;
  readonly qdd0: JointVector;
  readonly qddf: JointVector;
  /** Sample period in seconds (the rate the arm is streamed at). */
  readonly periodS: number;
}

/** The page streams setpoints every 20 ms. */
export const PAGE_PERIOD_S = 0.02;

const ZERO: JointVector = Object.freeze([0, 0, 0]) as unknown as JointVector;

/** The page's move before anyone changes it: a 2 s quintic in joint space, from and to rest. */
export const DEFAULT_MOVE: MoveRequest = Object.freeze({
  profile: 'quintic',
  space: 'joint',
  duration: 2,
  lspbV: null,
  qd0: ZERO,
  qdf: ZERO,
  qdd0: ZERO,
  qddf: ZERO,
  periodS: PAGE_PERIOD_S,
} as MoveRequest);

/** True when a boundary condition is all zeros (the move starts or ends at rest). */
export const isRest = (v: JointVector): boolean => v[0] === 0 && v[1] === 0 && v[2] === 0;
