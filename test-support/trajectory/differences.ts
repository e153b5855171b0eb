/** Helpers for the trajectory tests (not exported from index.ts). */

/** Second-order central differences of y over t (unequal spacing allowed), interior samples only. */
export function centralDiff(t: readonly number[], y: readonly number[]): number[] {
  const d: number[] = [];
  for (let k = 1; k < t.length - 1; k++) {
    const h0 = t[k]! - t[k - 1]!;
    const h1 = t[k + 1]! - t[k]!;
    d.push(
      (-h1 / (h0 * (h0 + h1))) * y[k - 1]! +
        ((h1 - h0) / (h0 * h1)) * y[k]! +
        (h0 / (h1 * (h0 + h1))) * y[k + 1]!,
    );
  }
  return d;
}

/** Largest |a[i] - b[i + offset]| over a. */
export function maxAbsDiff(a: readonly number[], b: readonly number[], offset = 0): number {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i]! - b[i + offset]!));
  return m;
}
