/**
 * The firmware's calibration maths (docs/protocol.md section 5.4, firmware/arm3r/calibration.cpp),
 * in the same integer arithmetic, so the page and the Virtual Arduino can predict a pulse to the
 * timer tick. Checked against the shared vectors.
 *
 *   u     = dir * (theta - offset)                      servo angle from its centre, 0.01 deg
 *   us    = center + uspd/100 * u/100 + corr(u)         corr linear between the table points
 *   ticks = clamp(round(2 * us), 1000, 5000)            0.5 us per tick
 */

/** One joint's calibration, in wire units. */
export interface ServoCalibration {
  /** Joint angle at the servo's centre, 0.01 deg. */
  readonly offset: number;
  readonly dir: 1 | -1;
  /** 0.01 us per degree. */
  readonly uspd: number;
  /** Pulse at the centre, us. */
  readonly center: number;
  /** Correction in us at servo angles -90, -60, ..., 90 degrees (seven values). */
  readonly corr: readonly number[];
  /** ADC counts of the potentiometer at servo angles -90 and +90 degrees. */
  readonly fbLo: number;
  readonly fbHi: number;
}

/** The firmware's defaults (MG995, the paper's arm), joints 1..3. */
export const DEFAULT_CALIBRATION: readonly ServoCalibration[] = [
  { offset: 9000, dir: 1, uspd: 1000, center: 1500, corr: [0, 0, 0, 0, 0, 0, 0], fbLo: 102, fbHi: 921 },
  { offset: -9000, dir: -1, uspd: 1000, center: 1500, corr: [0, 0, 0, 0, 0, 0, 0], fbLo: 102, fbHi: 921 },
  { offset: 9000, dir: 1, uspd: 1000, center: 1500, corr: [0, 0, 0, 0, 0, 0, 0], fbLo: 102, fbHi: 921 },
];

export const PULSE_MIN_US = 500;
export const PULSE_MAX_US = 2500;
const STEP = 3000;

/** Rounded a / b for b > 0, halves away from zero (the firmware's div_round). */
export function divRound(a: number, b: number): number {
  return a >= 0 ? Math.trunc((a + Math.trunc(b / 2)) / b) : -Math.trunc((-a + Math.trunc(b / 2)) / b);
}

/** Correction in 0.01 us at servo angle u (0.01 deg). */
export function correctionCentiUs(c: ServoCalibration, u: number): number {
  const lo = -3 * STEP;
  const hi = 3 * STEP;
  const t = (i: number): number => (c.corr[i] ?? 0) * 100;
  if (u <= lo) return t(0);
  if (u >= hi) return t(6);
  const k = Math.trunc((u - lo) / STEP);
  const r = u - lo - k * STEP;
  return t(k) + divRound((t(k + 1) - t(k)) * r, STEP);
}

/** Pulse width in 0.01 us for joint angle theta (0.01 deg), before the absolute clamp. */
export function pulseCentiUs(c: ServoCalibration, theta: number): number {
  const u = c.dir * (theta - c.offset);
  return c.center * 100 + divRound(c.uspd * u, 100) + correctionCentiUs(c, u);
}

/** Timer ticks (0.5 us) the firmware drives for joint angle theta (0.01 deg). */
export function pulseTicks(c: ServoCalibration, theta: number): number {
  const ticks = divRound(pulseCentiUs(c, theta), 50);
  return Math.min(2 * PULSE_MAX_US, Math.max(2 * PULSE_MIN_US, ticks));
}

/** The pulse in microseconds the firmware drives for joint angle theta (0.01 deg). */
export const pulseUs = (c: ServoCalibration, theta: number): number => pulseTicks(c, theta) / 2;

/** Joint angle (0.01 deg) the firmware reports for a filtered ADC value scaled by 16 (0..16368). */
export function feedbackAngle(c: ServoCalibration, adcX16: number): number {
  const lo = c.fbLo * 16;
  const span = (c.fbHi - c.fbLo) * 16;
  if (span === 0) return c.offset;
  const num = 18000 * (adcX16 - lo);
  const u = (span > 0 ? divRound(num, span) : divRound(-num, -span)) - 9000;
  return c.offset + c.dir * u;
}
