/**
 * Units on the wire: joint angles in 0.01 degree as integers (docs/protocol.md section 1).
 * Inside the library angles are radians.
 */
import type { JointVector } from '../arm/model';

/** radians -> 0.01 degree, rounded to the nearest integer. */
export const radToCentideg = (rad: number): number => Math.round((rad * 18000) / Math.PI);

/** 0.01 degree -> radians. */
export const centidegToRad = (cd: number): number => (cd * Math.PI) / 18000;

export const jointsToWire = (q: JointVector): [number, number, number] => [
  radToCentideg(q[0]),
  radToCentideg(q[1]),
  radToCentideg(q[2]),
];

export const jointsFromWire = (c: readonly number[]): JointVector => [
  centidegToRad(c[0]!),
  centidegToRad(c[1]!),
  centidegToRad(c[2]!),
];

/** Joint limits as the firmware reports them (`[LIM:j min max vmax]`), 0.01 degree and 0.01 deg/s. */
export interface WireLimit {
  readonly min: number;
  readonly max: number;
  readonly vmax: number;
}

/**
 * Checks wire angles against the limits; null when allowed, else a message naming the joint, the
 * value and the allowed range in degrees.
 */
export function checkWireJoints(
  a: readonly number[],
  limits: readonly WireLimit[],
  what: string,
): string | null {
  if (a.length !== 3) return `${what} must have 3 joint angles, got ${a.length}`;
  for (let j = 0; j < 3; j++) {
    const v = a[j]!;
    if (!Number.isFinite(v)) return `${what}: joint ${j + 1} must be a finite angle, got ${v}`;
    const l = limits[j];
    if (l && (v < l.min || v > l.max))
      return (
        `${what}: joint ${j + 1} = ${(v / 100).toFixed(2)} deg is outside the board's limits ` +
        `${(l.min / 100).toFixed(2)}..${(l.max / 100).toFixed(2)} deg`
      );
  }
  return null;
}
