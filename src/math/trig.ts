/**
 * Sine and cosine for the kinematics hot paths, cheaper than V8's Math.sin + Math.cos (fdlibm, a
 * C call each) and within about one unit in the last place of them.
 *
 * ## The maths
 *
 * 1. Range reduction (Cody-Waite). k = nearest integer to x * 16 / pi, j = k mod 32, and
 *    ```
 *    r = ((x - k Q1) - k Q2) - k Q3,     Q1 + Q2 + Q3 = pi/16 to about 1e-32
 *    ```
 *    where 8 Q1 and 8 Q2 are the leading 33 bits of pi/2 and of what is left (each with 20 trailing
 *    zero bits) and 8 Q3 is the double nearest the rest (the split is exact: Qi = Pi / 8). For
 *    |k| < 2^20 the products k Q1, k Q2 are exact and x - k Q1 is exact (Sterbenz: k Q1 is within a
 *    factor 2 of x, or k = 0); k Q3 rounds by < 1e-31 and Q1 + Q2 + Q3 misses pi/16 by 1.3e-38. So r
 *    is x - k pi/16 to within the two last subtractions' roundings, |r - r_exact| <= 1.4e-17 with
 *    |r| <= pi/32 (plus rounding), and next to a multiple of pi/16 r keeps its relative precision
 *    (cos(Math.PI / 2) = 6.123233995736766e-17, as Math.cos). |x| <= 1e5 keeps |k| <= 5.1e5 < 2^19.
 * 2. Polynomials on |r| <= pi/32 ~ 0.0982, Taylor series with coefficients 1/n! (the doubles nearest):
 *    ```
 *    sin r     = r - r^3/3! + r^5/5! - r^7/7! + r^9/9!               truncation < r^11/11! < 2.2e-19
 *    1 - cos r = r^2/2! - r^4/4! + r^6/6! - r^8/8! + r^10/10!        truncation < r^12/12! < 1.8e-21
 *    ```
 * 3. The angle-addition formulas with a = j pi/16, whose sine and cosine are a table of 32 doubles
 *    (the nearest doubles to sin(j pi/16), from 9 values by symmetry), written so the table value
 *    is added last to a small correction:
 *    ```
 *    sin x = sin a + (cos a sin r - sin a (1 - cos r))
 *    cos x = cos a - (sin a sin r + cos a (1 - cos r))
 *    ```
 *    The quadrant (and the signs) come from the table: no branch on j.
 *
 * ## Error bound (absolute, for results in [-1, 1])
 *
 * Table value <= 5.6e-17 (half an ulp of [0.5, 1)), final addition <= 5.6e-17, reduction
 * <= 1.4e-17 (|d sin / dr| <= 1), the correction (magnitude <= 0.11) evaluated to about 3e-17,
 * truncation < 3e-19: |error| <= 1.6e-16 against the exact value, so <= 2.7e-16 against
 * Math.sin / Math.cos (< 1 ulp themselves). Measured by the tests: 1.1e-16 (one ulp of [0.5, 1))
 * over 2e5 random angles in [-20 pi, 20 pi]. Where the result is near 0 (x near a multiple of
 * pi, cos near an odd multiple of pi/2) the table term is exactly 0 and the result is the
 * correction alone, so it keeps its relative precision (sin(Math.PI) = 1.2246467991473532e-16,
 * as Math.sin).
 *
 * x = +-0 (so sin(-0) = -0), |x| > 1e5, NaN and +-Infinity are handed to Math.sin / Math.cos:
 * NaN and infinities give NaN.
 */

/** 16 / pi, the nearest double. */
const SIXTEEN_OVER_PI = 5.092958178940651;
/**
 * pi/2 = P1 + P2 + P3 to 1e-37: P1, P2 of 33 bits (0x3FF921FB54400000, 0x3DD0B4611A600000), P3 the
 * nearest double to the rest (0x3BA3198A2E037073), from a 120-digit pi; Qi = Pi / 8 (exact).
 */
const Q1 = 1.5707963267341256 / 8;
const Q2 = 6.077100506303966e-11 / 8;
const Q3 = 2.0222662487959506e-21 / 8;
/** 1.5 * 2^52: (t + ROUND) - ROUND is t rounded to the nearest integer, for |t| < 2^51. */
const ROUND = 6755399441055744;
/** Largest |x| reduced here (|k| < 2^19); beyond it Math.sin / Math.cos. */
const MAX_ARG = 1e5;

/** sin(j pi/16), j = 0..8: the nearest doubles (from a 60-digit evaluation). */
const SIN_J = [
  0, 0.19509032201612828, 0.3826834323650898, 0.5555702330196022, 0.7071067811865476, 0.8314696123025452,
  0.9238795325112867, 0.9807852804032304, 1,
];
/** TABLE[j] = sin(j pi/16) for j = 0..39, so TABLE[j + 8] = cos(j pi/16) for j = 0..31. */
const TABLE = new Float64Array(40);
for (let j = 0; j < 40; j++) {
  const m = j % 32;
  TABLE[j] = m <= 8 ? SIN_J[m]! : m <= 16 ? SIN_J[16 - m]! : m <= 24 ? -SIN_J[m - 16]! : -SIN_J[32 - m]!;
}

/**
 * Writes sin(x) to out[i] and cos(x) to out[i + 1] (x in radians). See the module comment for the
 * method and the error bound (<= 1.6e-16 absolute; 0, |x| > 1e5 and non-finite x go to Math).
 */
export function sincos(x: number, out: Float64Array, i: number): void {
  const ax = Math.abs(x);
  if (!(ax > 0 && ax <= MAX_ARG)) {
    sincosMath(x, out, i);
    return;
  }
  const k = x * SIXTEEN_OVER_PI + ROUND - ROUND;
  const r = x - k * Q1 - k * Q2 - k * Q3;
  const j = k & 31;
  const sa = TABLE[j]!,
    ca = TABLE[j + 8]!;
  const z = r * r;
  const sr = r + r * z * (-1 / 6 + z * (1 / 120 + z * (-1 / 5040 + z * (1 / 362880))));
  const hr = z * (1 / 2 + z * (-1 / 24 + z * (1 / 720 + z * (-1 / 40320 + z * (1 / 3628800)))));
  out[i] = sa + (ca * sr - sa * hr);
  out[i + 1] = ca - (sa * sr + ca * hr);
}

function sincosMath(x: number, out: Float64Array, i: number): void {
  out[i] = Math.sin(x);
  out[i + 1] = Math.cos(x);
}

const scratch = new Float64Array(2);

/** sin(x), x in radians: {@link sincos}'s sine. */
export function sin(x: number): number {
  sincos(x, scratch, 0);
  return scratch[0]!;
}

/** cos(x), x in radians: {@link sincos}'s cosine. */
export function cos(x: number): number {
  sincos(x, scratch, 0);
  return scratch[1]!;
}

// ---------------------------------------------------------------------------------------------
// atan2

/** atan(i / 16), i = 0..16, as the nearest double (hi) and the rest (lo), from a 80-digit evaluation. */
const ATAN_HI = [
  0, 0.06241880999595735, 0.12435499454676144, 0.18534794999569476, 0.24497866312686414, 0.3028848683749714,
  0.35877067027057225, 0.4124104415973873, 0.4636476090008061, 0.5123894603107377, 0.5585993153435624,
  0.6022873461349642, 0.6435011087932844, 0.6823165548747481, 0.7188299996216245, 0.7531512809621944,
  0.7853981633974483,
];
const ATAN_LO = [
  0, -1.5490756308295046e-18, -3.1253241424539383e-18, 4.180692268843079e-18, 1.0698755618734451e-17,
  -1.1010827903001369e-17, -2.4623815582638635e-17, -1.587652227770689e-17, 2.2698777452961687e-17,
  -2.5462781472855804e-17, -5.4556305485916264e-18, 2.950430737228402e-17, 1.5834785051444286e-17,
  6.943223671560008e-18, -2.1478388444456983e-17, -2.4256934659182068e-17, 3.061616997868383e-17,
];
/** pi/2 as the nearest double and the rest. */
const PIO2_HI = 1.5707963267948966;
const PIO2_LO = 6.123233995736766e-17;

/**
 * The angle of each octant's 17 table points, |atan2| = OFFSET[o] + SIGN[o] atan(i / 16), rounded
 * once from the double-double sum (hi + lo parts, the leading sum split exactly by Knuth's TwoSum),
 * i.e. to the nearest double (checked against a 80-digit table: all 68 equal):
 *
 * - o = 0, x > 0, |y| <= |x|: atan(t),         t = i/16 ~ |y| / |x|
 * - o = 1, x > 0, |y| >  |x|: pi/2 - atan(t),  t ~ |x| / |y|
 * - o = 2, x < 0, |y| <= |x|: pi - atan(t)
 * - o = 3, x < 0, |y| >  |x|: pi/2 + atan(t)
 */
const ATAN_OCT = new Float64Array(68);
const OCT_SIGN = new Float64Array([1, -1, -1, 1]);
for (let o = 0; o < 4; o++) {
  const m = o === 0 ? 0 : o === 2 ? 2 : 1;
  const oh = m * PIO2_HI,
    ol = m * PIO2_LO,
    sg = OCT_SIGN[o]!;
  for (let i = 0; i <= 16; i++) {
    const b = sg * ATAN_HI[i]!;
    const s = oh + b;
    const bb = s - oh;
    const e = oh - (s - bb) + (b - bb); // oh + b = s + e exactly
    ATAN_OCT[o * 17 + i] = s + (e + ol + sg * ATAN_LO[i]!);
  }
}

/**
 * Math.atan2(y, x) (radians, in [-pi, pi]), cheaper and within about one ulp of it.
 *
 * ## The maths
 *
 * With a = |x|, b = |y|, n = min(a, b), d = max(a, b) (so the ratio z = n / d is in (0, 1]) and
 * i = round(16 z), t = i / 16, |z - t| <= 1/32:
 * ```
 * atan z = atan t + atan u,   u = (z - t) / (1 + z t) = (n - t d) / (d + t n),   |u| <= 1/32
 * atan u = u - u^3/3 + u^5/5 - u^7/7 + u^9/9               truncation < u^11/11 < 2.6e-18
 * ```
 * and atan2 = +-(OFFSET + SIGN atan z) for the octant (see the table above), the sign of y.
 * u is computed from n and d without forming z (z only picks i): t d rounds by <= 2^-54 d, and
 * n - t d is then exact (Sterbenz: n is within a factor 2 of t d for i >= 1), so |u - u_exact|
 * <= 6.6e-17.
 *
 * ## Error bound (absolute)
 *
 * Table value and final addition half an ulp of the result each, u <= 6.6e-17, the polynomial
 * < 5e-18: |error| <= 1.8e-16 for |result| < 1, <= 5.1e-16 up to pi, so within about 2 ulp of
 * Math.atan2 (< 1 ulp itself). Measured by the tests: 2.2e-16 for |result| <= 1, 4.4e-16 above, over
 * 2e5 random points in all four quadrants and ratios up to 1e6.
 *
 * x or y zero (either sign), infinite or NaN, or |x| |y| under- or overflowing (so d + t n cannot
 * overflow), go to Math.atan2, which gives the IEEE results (signed zeros, +-pi, +-pi/4 multiples
 * for infinities, NaN).
 */
export function atan2(y: number, x: number): number {
  const ax = Math.abs(x),
    ay = Math.abs(y);
  const m = ax * ay;
  if (!(m > 0 && m < Infinity)) return Math.atan2(y, x);
  const swap = ay > ax;
  const n = swap ? ax : ay,
    d = swap ? ay : ax;
  const i = ((16 * n) / d + 0.5) | 0; // round(16 z), 0..16
  const t = i * 0.0625;
  const u = (n - t * d) / (d + t * n);
  const w = u * u;
  const p = u + u * w * (-1 / 3 + w * (1 / 5 + w * (-1 / 7 + w * (1 / 9))));
  const o = (x < 0 ? 2 : 0) + (swap ? 1 : 0);
  const r = ATAN_OCT[o * 17 + i]! + OCT_SIGN[o]! * p;
  return y < 0 ? -r : r;
}
