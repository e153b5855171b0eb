/**
 * Units on the wire: joint angles in 0.01 degree as integers (docs/protocol.md section 1).
 * Inside the library angles are radians. The conversions are the protocol codec's (src/protocol);
 * this file adds the limit check with a message in degrees.
 */

export {
  radToCentideg,
  centidegToRad,
  jointsToCentideg as jointsToWire,
  jointsFromCentideg as jointsFromWire,
} from '../protocol';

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
