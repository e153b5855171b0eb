/**
 * Potentiometers on the ADC: each joint's feedback pot as a voltage that follows an angle.
 *
 * A pot across 0..Vcc with its wiper on an analog input gives a voltage linear in its shaft
 * angle: V = Vcc * (angle - angleAt0V) / (angleAtVcc - angleAt0V), clamped to 0..Vcc at the ends
 * of its travel. The angle is read from a function when the firmware starts a conversion, so the
 * simulated arm's live joint angles feed straight back. Optional noise (a few ADC counts, from a
 * seeded generator so tests repeat) models a real wiper.
 */

/** Where a board's analog inputs can be set (VirtualMega's `analog` array). */
export interface AnalogInputs {
  readonly analog: (number | ((cycle: number) => number))[];
}

export interface PotCalibration {
  /** Shaft angle (degrees) that gives 0 V. */
  readonly angleAt0VDeg: number;
  /** Shaft angle (degrees) that gives Vcc. */
  readonly angleAtVccDeg: number;
}

/** A common 270-degree pot, centred: 0 V at -135 deg, Vcc at +135 deg. */
export const POT_270: PotCalibration = { angleAt0VDeg: -135, angleAtVccDeg: 135 };

/** The wiper voltage for `angleDeg`, clamped to the pot's travel. */
export function potVolts(angleDeg: number, cal: PotCalibration, vcc = 5): number {
  const span = cal.angleAtVccDeg - cal.angleAt0VDeg;
  if (!Number.isFinite(angleDeg) || span === 0) return 0;
  const f = (angleDeg - cal.angleAt0VDeg) / span;
  return vcc * Math.min(1, Math.max(0, f));
}

/** The angle a wiper voltage means (the inverse of potVolts inside the travel). */
export function potAngleDeg(volts: number, cal: PotCalibration, vcc = 5): number {
  return cal.angleAt0VDeg + (volts / vcc) * (cal.angleAtVccDeg - cal.angleAt0VDeg);
}

export interface PotOptions {
  readonly calibration?: PotCalibration;
  readonly vcc?: number;
  /** Peak noise in ADC counts (uniform, +-noiseCounts); default 0. */
  readonly noiseCounts?: number;
  /** Seed of the noise generator. */
  readonly seed?: number;
}

/**
 * Connects a pot on analog input `channel` (0..15 = A0..A15) to `angleDeg()`.
 * Returns a function that disconnects it (the input reads 0 V again).
 */
export function attachPot(
  board: AnalogInputs,
  channel: number,
  angleDeg: () => number,
  options: PotOptions = {},
): () => void {
  if (!Number.isInteger(channel) || channel < 0 || channel >= board.analog.length) {
    throw new RangeError(`analog channel ${channel} does not exist: A0..A${board.analog.length - 1}`);
  }
  const cal = options.calibration ?? POT_270;
  const vcc = options.vcc ?? 5;
  const noise = options.noiseCounts ?? 0;
  let state = (options.seed ?? 1) >>> 0 || 1;
  const rand = () => {
    // xorshift32: deterministic, good enough for wiper noise.
    state ^= state << 13;
    state ^= state >>> 17;
    state ^= state << 5;
    return (state >>> 0) / 0x1_0000_0000;
  };
  board.analog[channel] = () => {
    const v = potVolts(angleDeg(), cal, vcc);
    return noise ? v + ((rand() * 2 - 1) * noise * vcc) / 1024 : v;
  };
  return () => {
    board.analog[channel] = 0;
  };
}

/**
 * The calibration of a pot given two points, each an angle and the ADC count it reads (10-bit,
 * 1024 counts = Vcc): the form docs/protocol.md's `$F <j> <lo> <hi>` uses (counts at -90 and
 * +90 degrees of servo angle).
 */
export function potFromCounts(
  angleLoDeg: number,
  countsLo: number,
  angleHiDeg: number,
  countsHi: number,
): PotCalibration {
  const degPerCount = (angleHiDeg - angleLoDeg) / (countsHi - countsLo);
  return {
    angleAt0VDeg: angleLoDeg - countsLo * degPerCount,
    angleAtVccDeg: angleLoDeg + (1024 - countsLo) * degPerCount,
  };
}
