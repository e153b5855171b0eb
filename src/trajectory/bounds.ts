/**
 * The bounds every trajectory obeys, so that no input can make a plan cost more than a few
 * megabytes and milliseconds, and no plan is too short to stream:
 *
 * | bound | value | why |
 * |---|---|---|
 * | {@link MIN_PERIOD_S} | 0.005 s | the firmware's shortest stream period (`$P` takes 5..1000 ms) |
 * | {@link MAX_PERIOD_S} | 1 s | the firmware's longest stream period |
 * | {@link MAX_DURATION_S} | 300 s (5 minutes) | a single move or via path; a classroom demo never needs longer, and at the fastest period it is {@link MAX_SAMPLES} samples |
 * | {@link MAX_SAMPLES} | 60,001 | 300 s at 5 ms; a joint trajectory that long is about 10 MB |
 *
 * Every generator (cubic, quintic, lspb, jtraj, ctraj, viaPath and the time scaling) refuses a
 * duration below MIN_PERIOD_S or above MAX_DURATION_S and more than MAX_SAMPLES samples, with the
 * range in the message. A planner that streams at a period dt also refuses a duration below dt
 * ({@link durationProblem}): a move shorter than one period cannot be streamed.
 */
import { InputError, describeValue } from '../errors';

/** The shortest sample period and the shortest duration of any trajectory, s (the firmware's 5 ms). */
export const MIN_PERIOD_S = 0.005;
/** The longest sample period, s (the firmware's 1000 ms). */
export const MAX_PERIOD_S = 1;
/** The longest duration of one trajectory, s: 5 minutes. */
export const MAX_DURATION_S = 300;
/** The most samples of one trajectory: MAX_DURATION_S at MIN_PERIOD_S, plus the sample at t = 0. */
export const MAX_SAMPLES = Math.round(MAX_DURATION_S / MIN_PERIOD_S) + 1;

const fmt = (x: number) => String(+x.toPrecision(4));

/**
 * Why a duration of T seconds cannot be planned at the sample period dt, or null when it can:
 * T must be a finite number from one period (dt, at least {@link MIN_PERIOD_S}) to
 * {@link MAX_DURATION_S}. The message names the field the user sees ("duration", "T").
 */
export function durationProblem(T: unknown, dt: number = MIN_PERIOD_S, field = 'duration'): string | null {
  const min = Math.max(dt, MIN_PERIOD_S);
  if (typeof T === 'number' && Number.isFinite(T) && T >= min * (1 - 1e-9) && T <= MAX_DURATION_S)
    return null;
  return `${field} must be from ${fmt(min)} s (one sample period) to ${MAX_DURATION_S} s (5 minutes), got ${describeValue(T)}${typeof T === 'number' ? ' s' : ''}`;
}

/** Throws an InputError when {@link durationProblem} finds one. Returns T. */
export function checkDuration(T: unknown, dt: number = MIN_PERIOD_S, field = 'duration'): number {
  const p = durationProblem(T, dt, field);
  if (p) throw new InputError(p, field);
  return T as number;
}

/** Throws an InputError unless dt is a period from MIN_PERIOD_S to MAX_PERIOD_S. Returns dt. */
export function checkPeriod(dt: unknown, field = 'dt'): number {
  if (typeof dt === 'number' && dt >= MIN_PERIOD_S * (1 - 1e-9) && dt <= MAX_PERIOD_S) return dt;
  throw new InputError(
    `${field} must be a sample period from ${MIN_PERIOD_S} s to ${MAX_PERIOD_S} s, got ${describeValue(dt)}`,
    field,
  );
}

/** Throws an InputError when n samples are more than {@link MAX_SAMPLES}. */
export function checkSampleCount(n: number, field = 't'): void {
  if (n > MAX_SAMPLES) {
    throw new InputError(
      `${field} has ${n} samples; at most ${MAX_SAMPLES} are allowed (${MAX_DURATION_S} s at ${MIN_PERIOD_S * 1000} ms)`,
      field,
    );
  }
}
