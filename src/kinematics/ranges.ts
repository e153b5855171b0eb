/**
 * Bringing joint angles into their ranges by whole turns.
 *
 * A revolute joint at theta is in the same place at theta + 2 pi k, but a servo cannot wrap past
 * its stops: the value it is driven to must lie in its range [lo, hi]. A range narrower than a turn
 * holds at most one of these values; one a turn wide or wider holds one or more, and then the one
 * nearest the joint's current value is the one to drive to (from theta1 = 189 deg, a target of
 * -170 deg is 190 deg, a 1 deg move, not a 359 deg turn). A joint with no limits has the range
 * (-inf, inf).
 */
import { TWO_PI, wrapAngle } from '../arm/units';
import { LIMIT_TOL_RAD } from '../arm/limits';

/**
 * A joint value may lie LIMIT_TOL_RAD (1e-6 rad, src/arm/limits.ts: the one tolerance every limit
 * check uses) outside its range and still count as within it. Near full stretch or fold the joint
 * angles are ill-conditioned (the rounding of r moves theta2 by up to sqrt of it, about 1e-7 rad),
 * so a configuration on a limit next to a singularity can come back a little past the limit. 1e-6
 * rad is 6e-5 deg, far below the wire's 0.01 deg steps. Such values are left as computed, so that
 * forward() of the solution is still the pose to rounding; only an excess below
 * {@link LIMIT_CLAMP_RAD} is clamped onto the limit.
 */
export { LIMIT_TOL_RAD };

/**
 * Joint values at most this far past a limit (pure rounding: 1e-12 rad moves a 30 cm arm's pen by
 * 3e-11 cm) are clamped onto it, so a pose that needs theta1 = 180 deg gets exactly pi.
 */
export const LIMIT_CLAMP_RAD = 1e-12;

const INV_TWO_PI = 1 / TWO_PI;

/** w clamped onto [lo, hi] when it is past a limit by rounding only ({@link LIMIT_CLAMP_RAD}). */
function clampRounding(w: number, lo: number, hi: number): number {
  if (w < lo) return lo - w <= LIMIT_CLAMP_RAD ? lo : w;
  if (w > hi) return w - hi <= LIMIT_CLAMP_RAD ? hi : w;
  return w;
}

/**
 * v shifted by whole turns into [lo, hi] (within {@link LIMIT_TOL_RAD}), or NaN when no shift
 * brings it in. v itself when it is inside; otherwise the smallest value v + 2 pi k at or above
 * lo - tol (for a range narrower than a turn, the only one).
 */
export function shiftInto(v: number, lo: number, hi: number): number {
  if (v >= lo && v <= hi) return v;
  const loT = lo - LIMIT_TOL_RAD;
  // k = ceil((loT - v) / 2 pi) whole turns up (k < 0: down), then one step either way for the
  // rounding of the quotient.
  let w = v + TWO_PI * Math.ceil((loT - v) * INV_TWO_PI);
  if (w < loT) w += TWO_PI;
  else if (w - TWO_PI >= loT) w -= TWO_PI;
  if (!(w <= hi + LIMIT_TOL_RAD)) return NaN;
  return clampRounding(w, lo, hi);
}

/**
 * The value v + 2 pi k in [lo, hi] (within {@link LIMIT_TOL_RAD}) nearest `c`, for a range at least
 * a turn wide with c inside it: k = round((c - v) / 2 pi) puts it within half a turn of c (and is 0,
 * leaving v exactly as it is, when v already is); a turn less or more when that falls past a limit
 * (the range being a turn wide, the neighbour is inside).
 */
function nearestInto(v: number, lo: number, hi: number, c: number): number {
  const k = Math.round((c - v) * INV_TWO_PI);
  let w = v + TWO_PI * k;
  // The neighbour is formed from v itself, so that k - 1 = 0 or k + 1 = 0 gives v bit for bit.
  if (w > hi + LIMIT_TOL_RAD) w = v + TWO_PI * (k - 1);
  else if (w < lo - LIMIT_TOL_RAD) w = v + TWO_PI * (k + 1);
  return clampRounding(w, lo, hi);
}

/**
 * The value to drive joint to: v by whole turns into [lo, hi], the one nearest `c` when the range
 * holds several and c (the joint's current value, already brought into the range: see
 * {@link currentIn}) is known, else as {@link shiftInto}. NaN when no shift fits.
 */
export function fitJoint(v: number, lo: number, hi: number, c: number): number {
  if (hi - lo >= TWO_PI) return Number.isNaN(c) ? shiftInto(v, lo, hi) : nearestInto(v, lo, hi, c);
  return shiftInto(v, lo, hi);
}

/**
 * The current value c of a joint as the rule compares against it: c when it is within [lo, hi]
 * (to {@link LIMIT_TOL_RAD}), else the value a whole number of turns from c that is within the
 * range and nearest c (the smallest one when c is below it, the largest when above), else NaN: no
 * shift brings it in, and travel is then measured the shortest way round.
 */
export function currentIn(c: number, lo: number, hi: number): number {
  if (c >= lo - LIMIT_TOL_RAD && c <= hi + LIMIT_TOL_RAD) return c;
  return c < lo ? shiftInto(c, lo, hi) : -shiftInto(-c, -hi, -lo);
}

/**
 * Joint travel from the current value `c` to `q` (q within the range): q - cIn when the current
 * value could be brought into the range (cIn from {@link currentIn}), else the shortest way round.
 */
export function jointTravel(q: number, c: number, cIn: number): number {
  return Number.isNaN(cIn) ? wrapAngle(q - c) : q - cIn;
}
