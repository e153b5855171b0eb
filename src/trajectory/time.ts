/** Sample-time helpers: every time vector starts at 0 and ends exactly at tf. */
import { InputError } from '../errors';
import { MAX_SAMPLES } from './bounds';
import { positive } from './validate';

/**
 * Sample times at a fixed period: 0, dt, 2 dt, ... ending exactly at tf (seconds).
 *
 * t[k] = k dt (computed as a product, never accumulated, so there is no drift). When tf is not a
 * whole number of periods the last interval is shorter than dt; a remainder below 1e-9 dt counts as
 * rounding and is dropped (tf = 1, dt = 0.02 gives 51 samples). Use {@link fixedRateDuration} to
 * round a duration up to whole periods first, as the time-scaling functions do.
 */
export function time(tf: number, dt: number): number[] {
  positive(tf, 'tf', 's');
  positive(dt, 'dt', 's');
  const n = Math.max(1, Math.ceil(tf / dt - 1e-9));
  if (n + 1 > MAX_SAMPLES) {
    throw new InputError(
      `tf / dt must be at most ${MAX_SAMPLES - 1} periods, got ${tf} / ${dt} = ${n}`,
      'dt',
    );
  }
  const t = new Array<number>(n + 1);
  for (let k = 0; k < n; k++) t[k] = k * dt;
  t[n] = tf;
  return t;
}

/** n equally spaced sample times from 0 to exactly tf: t[k] = tf k / (n - 1); n >= 2. */
export function timeVector(tf: number, n: number): number[] {
  positive(tf, 'tf', 's');
  if (!Number.isInteger(n) || n < 2 || n > MAX_SAMPLES) {
    throw new InputError(`n must be a whole number of samples from 2 to ${MAX_SAMPLES}, got ${n}`, 'n');
  }
  const t = new Array<number>(n);
  for (let k = 0; k < n - 1; k++) t[k] = (tf * k) / (n - 1);
  t[n - 1] = tf;
  return t;
}

/**
 * The shortest whole number of periods dt lasting at least `duration` seconds, as a duration:
 * ceil(duration / dt) dt, at least one period (so a motionless move still lasts one period).
 * A duration within 1e-9 dt of a whole number of periods is not rounded up.
 */
export function fixedRateDuration(duration: number, dt: number): number {
  positive(dt, 'dt', 's');
  if (!Number.isFinite(duration) || duration < 0) {
    throw new InputError(`duration must be a finite number of seconds >= 0, got ${duration}`, 'duration');
  }
  return Math.max(1, Math.ceil(duration / dt - 1e-9)) * dt;
}
