/**
 * Units and angle helpers. Inside the library angles are radians and lengths centimetres; the UI
 * shows degrees. These are the only conversions, so the factor is written once.
 */

/** 2 pi. */
export const TWO_PI = 2 * Math.PI;

const DEG_TO_RAD = Math.PI / 180;
const RAD_TO_DEG = 180 / Math.PI;

/** Degrees to radians: `deg(90) === Math.PI / 2`. */
export function deg(degrees: number): number {
  return degrees * DEG_TO_RAD;
}

/** Radians to degrees: `toDeg(Math.PI) === 180`. */
export function toDeg(radians: number): number {
  return radians * RAD_TO_DEG;
}

/**
 * Wraps an angle to (-pi, pi]: pi stays pi, -pi becomes pi. Angles already in range are returned
 * unchanged (bit for bit), so wrapping is idempotent. NaN and infinities give NaN.
 */
export function wrapAngle(rad: number): number {
  if (rad > -Math.PI && rad <= Math.PI) return rad;
  let w = rad - TWO_PI * Math.floor((rad + Math.PI) / TWO_PI);
  // Rounding can leave w a hair outside (-pi, pi]; fold it back.
  if (w <= -Math.PI) w += TWO_PI;
  else if (w > Math.PI) w -= TWO_PI;
  return w;
}

/**
 * Signed shortest rotation from `from` to `to` in radians, in (-pi, pi]: the wrap-aware difference
 * (`angleDiff(deg(170), deg(-170))` is +20 deg, not -340 deg).
 */
export function angleDiff(from: number, to: number): number {
  return wrapAngle(to - from);
}
