/**
 * The arm model: plain data describing a 3R planar arm.
 *
 * Units: lengths in centimetres, angles in radians, speeds in rad/s, accelerations in rad/s^2.
 * Joint i rotates about the z axis of frame i-1 (standard DH, alpha = d = 0 for every link).
 */

/** Three numbers, one per joint (or per link). */
export type Vec3 = readonly [number, number, number];

/** Joint angles [theta1, theta2, theta3] in radians. */
export type JointVector = Vec3;

/** Closed joint range [min, max] in radians; min < max. */
export type JointRange = readonly [min: number, max: number];

/** A pose of the pen in the plane: x, y in cm, phi in radians (phi = theta1 + theta2 + theta3). */
export interface Pose {
  readonly x: number;
  readonly y: number;
  readonly phi: number;
}

/** One closed range per joint, [[min, max] x 3], radians. */
export type JointRanges = readonly [JointRange, JointRange, JointRange];

/**
 * The kinematic chain: what forward and inverse kinematics, the Jacobian and the workspace need.
 * As a robot made from link lengths in the Robotics Toolbox: `forward({ links: [10.5, 9.8, 1] }, q)`.
 *
 * Without `limits` every joint turns freely: IK gives each joint its principal value in (-pi, pi]
 * (or, given the current joints, the value a whole number of turns from it that is nearest).
 */
export interface Chain {
  /** Link lengths [a1, a2, a3] in cm (> 0); a3 is the pen holder. */
  readonly links: Vec3;
  /**
   * Joint limits [[min, max] x 3] in radians, min < max; a range may be wider than a turn, up to
   * 10 turns either way of zero (MAX_JOINT_LIMIT_RAD, arm/validate.ts).
   */
  readonly limits?: JointRanges;
}

/** The full arm: the chain plus what time scaling and the page need (servo limits, a name, home). */
export interface ArmModel extends Chain {
  /** Short human-readable name ("Paper (Table 1)"). */
  readonly name: string;
  /** Joint limits [[min, max] x 3] in radians, within 10 turns of zero (required for an arm that drives servos). */
  readonly limits: JointRanges;
  /** Largest joint speed of each servo in rad/s (MG995: about 60 deg in 0.17 s at 4.8 V). */
  readonly maxSpeed: Vec3;
  /** Largest joint acceleration of each servo in rad/s^2. */
  readonly maxAccel: Vec3;
  /**
   * Largest joint jerk of each servo in rad/s^3, used by the jerk-limited profile. Optional so that
   * arms saved before it existed still load: without it, {@link armJerk} gives the MG995 default
   * (MG995_JERK_RAD_S3, arm/presets.ts).
   */
  readonly maxJerk?: Vec3;
  /** The home configuration in radians. */
  readonly home: JointVector;
}
