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

export interface ArmModel {
  /** Short human-readable name ("Paper (Table 1)"). */
  readonly name: string;
  /** Link lengths [a1, a2, a3] in cm; a3 is the pen holder. */
  readonly links: Vec3;
  /** Joint limits [[min, max] x 3] in radians. */
  readonly limits: readonly [JointRange, JointRange, JointRange];
  /** Largest joint speed of each servo in rad/s (MG995: about 60 deg in 0.17 s at 4.8 V). */
  readonly maxSpeed: Vec3;
  /** Largest joint acceleration of each servo in rad/s^2. */
  readonly maxAccel: Vec3;
  /** The home configuration in radians. */
  readonly home: JointVector;
}
