/** Input checks shared by the trajectory generators; each throws an InputError that says what is allowed. */
import { InputError, describeValue } from '../errors';
import { MIN_PERIOD_S, checkSampleCount } from './bounds';

export function finite(value: unknown, field: string, what = 'a finite number'): number {
  if (typeof value !== 'number' || !Number.isFinite(value)) {
    throw new InputError(`${field} must be ${what}, got ${describeValue(value)}`, field);
  }
  return value;
}

export function positive(value: unknown, field: string, unit: string): number {
  if (typeof value !== 'number' || !Number.isFinite(value) || value <= 0) {
    throw new InputError(
      `${field} must be a positive finite number in ${unit}, got ${describeValue(value)}`,
      field,
    );
  }
  return value;
}

export function optionalFinite(value: unknown, field: string, fallback: number): number {
  return value === undefined ? fallback : finite(value, field);
}

/** A finite vector; `length` when given is the required number of elements. */
export function vector(value: unknown, field: string, length?: number): number[] {
  if (!Array.isArray(value) && !ArrayBuffer.isView(value)) {
    throw new InputError(`${field} must be an array of finite numbers, got ${describeValue(value)}`, field);
  }
  const v = Array.from(value as ArrayLike<unknown>);
  if (length !== undefined && v.length !== length) {
    throw new InputError(
      `${field} must have ${length} element${length === 1 ? '' : 's'} (one per joint), got ${v.length}`,
      field,
    );
  }
  if (v.length === 0) throw new InputError(`${field} must not be empty`, field);
  v.forEach((x, i) => finite(x, `${field}[${i}]`));
  return v as number[];
}

/**
 * A time vector: at least two and at most MAX_SAMPLES samples (checked before anything is read),
 * finite, starting at exactly 0, strictly increasing, lasting at least MIN_PERIOD_S (see bounds.ts:
 * its cost is its samples, so any finite duration is allowed). Returns the duration tf = t[t.length - 1].
 */
export function timeVector(t: unknown, field = 't'): number {
  if (!Array.isArray(t) && !ArrayBuffer.isView(t)) {
    throw new InputError(
      `${field} must be an array of sample times in seconds starting at 0 (use time(tf, dt) or timeVector(tf, n)), got ${describeValue(t)}`,
      field,
    );
  }
  const a = t as ArrayLike<unknown>;
  if (a.length < 2) {
    throw new InputError(`${field} must have at least 2 samples (0 and tf), got ${a.length}`, field);
  }
  checkSampleCount(a.length, field);
  let prev = -Infinity;
  for (let k = 0; k < a.length; k++) {
    const x = a[k];
    if (typeof x !== 'number' || !Number.isFinite(x)) {
      throw new InputError(`${field}[${k}] must be a finite time in seconds, got ${describeValue(x)}`, field);
    }
    if (k === 0 && x !== 0) {
      throw new InputError(`${field} must start at 0 s, got ${field}[0] = ${describeValue(x)}`, field);
    }
    if (x <= prev) {
      throw new InputError(
        `${field} must be strictly increasing, got ${field}[${k}] = ${x} after ${field}[${k - 1}] = ${prev}`,
        field,
      );
    }
    prev = x;
  }
  if (prev < MIN_PERIOD_S * (1 - 1e-9)) {
    throw new InputError(
      `${field} must last at least ${MIN_PERIOD_S} s (the shortest stream period), got ${prev} s`,
      field,
    );
  }
  return prev;
}

/**
 * Throws an InputError at the first non-finite value of a generator's output (inputs so large that
 * the arithmetic overflows, e.g. |qf - q0| near 1e308): no generator returns NaN or Infinity.
 * x - x is 0 for every finite x and NaN for NaN and either infinity, so a row's sum of x - x is 0
 * exactly when all its values are finite: one pass, no call per value.
 */
export function finiteOutput(
  source: string,
  ...series: readonly (readonly (number | readonly number[])[])[]
): void {
  for (const s of series) {
    const k =
      typeof s[0] === 'number'
        ? firstNonFinite(s as readonly number[])
        : firstBadRow(s as readonly (readonly number[])[]);
    if (k >= 0)
      throw new InputError(
        `${source} overflows at sample ${k}: the inputs are too large for finite results (keep positions and rates within about 1e150)`,
        source,
      );
  }
}

/** The index of the first non-finite value (x - x is NaN, not 0), or -1. */
function firstNonFinite(xs: readonly number[]): number {
  for (let k = 0; k < xs.length; k++) if (xs[k]! - xs[k]! !== 0) return k;
  return -1;
}

/** The index of the first row holding a non-finite value, or -1. */
function firstBadRow(rows: readonly (readonly number[])[]): number {
  for (let k = 0; k < rows.length; k++) {
    const row = rows[k]!;
    let z = 0;
    for (let j = 0; j < row.length; j++) z += row[j]! - row[j]!;
    if (z !== 0) return k;
  }
  return -1;
}
