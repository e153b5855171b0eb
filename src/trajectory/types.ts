/**
 * The trajectory value shared by every generator in src/trajectory.
 *
 * Conventions (as the Robotics Toolbox's `Trajectory`):
 * - time-major: element k of every array is sample k; for several joints, row k is the joint vector
 *   at time `t[k]`, one column per joint;
 * - `t` is in seconds, starts at exactly 0 and increases strictly; `t[t.length - 1]` is the duration;
 * - positions in radians (joints) or centimetres (Cartesian axes), velocities per second,
 *   accelerations per second squared, never per step.
 */

/** A time interval of a trajectory that plots mark (the accel / cruise / decel of a trapezoid). */
export interface Phase {
  readonly name: 'accel' | 'cruise' | 'decel' | 'blend' | 'segment';
  /** Start and end of the phase in seconds, 0 <= t0 < t1 <= tf. */
  readonly t0: number;
  readonly t1: number;
  /** The joint (column) this phase belongs to, when joints have different phases. */
  readonly joint?: number;
}

/** One axis: `q[k]` is the position at time `t[k]`. */
export interface Trajectory1 {
  readonly t: number[];
  readonly q: number[];
  readonly qd: number[];
  readonly qdd: number[];
  /** The function that made it: 'cubic', 'quintic', 'lspb'. */
  readonly source: string;
  /** Accel / cruise / decel intervals (lspb only); zero-length phases are left out. */
  readonly phases?: Phase[];
  /** lspb only: the blend (acceleration) duration tb in seconds, 0 <= tb <= tf / 2. */
  readonly blendTime?: number;
  /** lspb only: the signed cruise velocity V actually used, per second. */
  readonly V?: number;
}

/** Several axes: `q[k][j]` is axis j at time `t[k]`. */
export interface TrajectoryN {
  readonly t: number[];
  readonly q: number[][];
  readonly qd: number[][];
  readonly qdd: number[][];
  /** The function that made it: 'jtraj', 'ctraj', 'mstraj', ... */
  readonly source: string;
  readonly phases?: Phase[];
}

import type { ProfileName } from './profiles';

/** A time profile: a name of the profile table (src/trajectory/profiles.ts). */
export type Profile = ProfileName;
