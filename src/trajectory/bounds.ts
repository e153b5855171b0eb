/**
 * The bounds of the trajectory library and of the page's moves.
 *
 * The library bounds what a plan costs: its samples (memory and time grow with them, about 170
 * bytes a joint-trajectory sample), never its duration as such. A 1000 s quintic on three samples
 * costs nothing and is planned; 60,002 samples are refused, whatever their duration.
 *
 * | bound | value | why |
 * |---|---|---|
 * | {@link MIN_PERIOD_S} | 0.005 s | the firmware's shortest stream period (`$P` takes 5..1000 ms), and the shortest trajectory |
 * | {@link MAX_PERIOD_S} | 1 s | the firmware's longest stream period |
 * | {@link MAX_SAMPLES} | 60,001 | a joint trajectory that long is about 10 MB; 300 s at 5 ms, 1200 s at the page's 20 ms |
 * | {@link MAX_DURATION_S} | 300 s (5 minutes) | **not a library bound**: the longest single move or via path the page plans and streams (a classroom demo never needs longer); applied by the plan layer (src/app/plan.ts, via.ts through {@link durationProblem}), the program and settings schemas, and the CLI |
 *
 * Every generator (cubic, quintic, lspb, jtraj, ctraj, viaPath and the time scaling) refuses a
 * duration below MIN_PERIOD_S and more than MAX_SAMPLES samples, with the range in the message,
 * and returns only finite numbers. A planner that streams at a period dt also refuses a duration
 * below dt ({@link durationProblem}): a move shorter than one period cannot be streamed. The
 * stream itself is bounded in src/link/streamer.ts (MAX_STREAM_S).
 */
import { InputError, describeValue } from '../errors';

/** The shortest sample period and the shortest duration of any trajectory, s (the firmware's 5 ms). */
export const MIN_PERIOD_S = 0.005;
/** The longest sample period, s (the firmware's 1000 ms). */
export const MAX_PERIOD_S = 1;
/**
 * The longest single move or via path the page plans, s: 5 minutes. Not applied by the generators
 * (their cost is their samples, {@link MAX_SAMPLES}); the plan layer applies it.
 */
export const MAX_DURATION_S = 300;
/**
 * The most samples of one trajectory: 300 s at MIN_PERIOD_S, plus the sample at t = 0 (about
 * 10 MB as a joint trajectory, t, q, qd, qdd of 3 joints).
 */
export const MAX_SAMPLES = 60_001;

const fmt = (x: number) => String(+x.toPrecision(4));

/**
 * The longest duration at the period dt that stays within MAX_SAMPLES samples, s (300 s at 5 ms,
 * 1200 s at 20 ms): the longest any generator samples at that period.
 */
export function longestSampled(dt: number): number {
  return (MAX_SAMPLES - 1) * dt;
}

/**
 * Why the page cannot plan a move of T seconds at the sample period dt, or null when it can:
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
      `${field} has ${n} samples; at most ${MAX_SAMPLES} are allowed (300 s at ${MIN_PERIOD_S * 1000} ms, 1200 s at 20 ms)`,
      field,
    );
  }
}
