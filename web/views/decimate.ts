/**
 * A long plan drawn at what the screen can show (issue 16, section 1: a 300 s move has 15,001
 * samples, and drawing every one of them blocked the page for about a second). DOM-free, so the
 * error bounds are unit-tested (decimate.test.ts).
 *
 * - Plots: min/max per bucket of samples (a bucket per pixel column of the plot). Each bucket is
 *   drawn as two vertices at its first and last sample's time, carrying the bucket's minimum and
 *   maximum in the order they occur. Vertically nothing is lost (every column spans exactly the
 *   values its samples span, so a peak of one sample is still drawn at its height); horizontally
 *   a value moves by less than one bucket, i.e. at most one pixel column.
 * - Paths (top view, 3D): a point is kept when it is at least a tolerance away from the last one
 *   kept (and the last point always), so the drawn polyline is within that distance of the full
 *   one (see simplifyPath). Not Ramer-Douglas-Peucker (src/writing/simplify.ts keeps fewer
 *   points): this is a few lines in the page's first load, whose size is budgeted (e2e/perf).
 */
import type { PathPoint } from '../../src/app/plan';

/** A path in columns: point i is (x[i], y[i]) (a plan's pen path: src/app/move-columns.ts). */
export interface PathColumns {
  readonly x: ArrayLike<number>;
  readonly y: ArrayLike<number>;
}

/** The empty path. */
export const NO_PATH: PathColumns = { x: [], y: [] };

export interface MinMaxColumns {
  /** The drawn times: two per bucket (its first and last sample's), or the samples' own. */
  readonly t: Float64Array;
  /** Per input column, the drawn values (null: no value in that bucket, a gap). */
  readonly cols: (number | null)[][];
}

/**
 * Sample columns reduced to min/max per bucket, at most 2 * buckets vertices each. `t` must be
 * sorted; null values are gaps. With no more than 2 * buckets samples they are returned as they
 * are (nothing to gain).
 */
export function minMaxColumns(
  t: ArrayLike<number>,
  cols: readonly ArrayLike<number | null>[],
  buckets: number,
): MinMaxColumns {
  const n = t.length;
  const b = Math.max(1, Math.floor(buckets));
  if (n <= 2 * b) {
    return {
      t: Float64Array.from(t),
      cols: cols.map((c) => Array.from({ length: n }, (_, i) => c[i] ?? null)),
    };
  }
  const outT = new Float64Array(2 * b);
  const out = cols.map(() => new Array<number | null>(2 * b).fill(null));
  for (let k = 0; k < b; k++) {
    // Bucket k holds samples [i0, i1]: at least two of them, as n > 2 b.
    const i0 = Math.floor((k * n) / b);
    const i1 = Math.floor(((k + 1) * n) / b) - 1;
    outT[2 * k] = t[i0]!;
    outT[2 * k + 1] = t[i1]!;
    for (let c = 0; c < cols.length; c++) {
      const col = cols[c]!;
      let lo = Infinity,
        hi = -Infinity,
        iLo = -1,
        iHi = -1;
      for (let i = i0; i <= i1; i++) {
        const v = col[i];
        if (v == null) continue;
        if (v < lo) {
          lo = v;
          iLo = i;
        }
        if (v > hi) {
          hi = v;
          iHi = i;
        }
      }
      if (iLo < 0) continue;
      const o = out[c]!;
      // In the order they occur, so a rise is drawn rising and a fall falling.
      o[2 * k] = iLo <= iHi ? lo : hi;
      o[2 * k + 1] = iLo <= iHi ? hi : lo;
    }
  }
  return { t: outT, cols: out };
}

/**
 * The path (in columns: only the points kept become objects) without the points closer than `tol` to the last point kept (same unit as the points);
 * both ends are kept. Within tol both ways (Hausdorff): a dropped point is within tol of the kept
 * vertex before it; and on a drawn chord from kept a to kept b, the full path's last segment
 * (p, b) has p within tol of a and shares b, so each point of the chord, the same mix of a and b
 * as a point of (p, b) is of p and b, is within tol of that point.
 */
export function simplifyPath(pts: PathColumns, tol: number): PathPoint[] {
  const { x, y } = pts;
  const n = x.length;
  const at = (i: number): PathPoint => ({ x: x[i]!, y: y[i]! });
  if (n <= 2 || !(tol > 0)) return Array.from({ length: n }, (_, i) => at(i));
  const out: PathPoint[] = [at(0)];
  let lx = x[0]!,
    ly = y[0]!;
  for (let i = 1; i < n - 1; i++) {
    if (Math.hypot(x[i]! - lx, y[i]! - ly) < tol) continue;
    out.push(at(i));
    lx = x[i]!;
    ly = y[i]!;
  }
  out.push(at(n - 1));
  return out;
}
