import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { distToPolyline, type Point } from './geometry';
import { simplifyPolyline } from './simplify';

/** Both directed distances: original vertices to the simplified line, simplified chords (sampled) to the original. */
function hausdorff(a: readonly Point[], b: readonly Point[]): number {
  let d = 0;
  for (const [x, y] of a) d = Math.max(d, distToPolyline(x, y, b));
  for (let i = 1; i < b.length; i++)
    for (let k = 0; k <= 16; k++) {
      const u = k / 16;
      const x = b[i - 1]![0] + u * (b[i]![0] - b[i - 1]![0]),
        y = b[i - 1]![1] + u * (b[i]![1] - b[i - 1]![1]);
      d = Math.max(d, distToPolyline(x, y, a));
    }
  return d;
}

describe('simplifyPolyline', () => {
  it('keeps both ends and a subset of the vertices, within the tolerance both ways', () => {
    const pt = fc.tuple(
      fc.double({ min: -5, max: 5, noNaN: true }),
      fc.double({ min: -5, max: 5, noNaN: true }),
    );
    fc.assert(
      fc.property(
        fc.array(pt, { minLength: 2, maxLength: 700 }),
        fc.double({ min: 1e-4, max: 1, noNaN: true }),
        (pts, tol) => {
          const s = simplifyPolyline(pts, tol);
          expect(s[0]).toEqual(pts[0]);
          expect(s.at(-1)).toEqual(pts.at(-1));
          let j = 0;
          for (const p of s) {
            while (j < pts.length && (pts[j]![0] !== p[0] || pts[j]![1] !== p[1])) j++;
            expect(j).toBeLessThan(pts.length); // in order, from the original
          }
          expect(hausdorff(pts, s)).toBeLessThanOrEqual(tol * (1 + 1e-9));
        },
      ),
      { numRuns: 200 },
    );
  }, 60_000);

  it('drops the points of a densely sampled smooth curve', () => {
    const pts: Point[] = Array.from({ length: 100_000 }, (_, i) => [i * 1e-4, Math.sin(i * 1e-4)] as Point);
    const s = simplifyPolyline(pts, 0.005);
    expect(s.length).toBeLessThan(2000);
    expect(s.length).toBeGreaterThan(10);
  }, 60_000);

  it('survives the input that makes Ramer-Douglas-Peucker recurse once per vertex', () => {
    // A zigzag of shrinking amplitude: the farthest vertex from every chord is the second one, so
    // unchunked RDP recurses once per vertex (simplify-js alone overflows the stack on 100,000 of
    // them, after about 30 s of quadratic work). Every zig is kept: each is wider than the tolerance.
    const n = 30_000;
    const pts: Point[] = Array.from({ length: n }, (_, i) => [i, (i % 2) * 1e-3 * (n - i)] as Point);
    const s = simplifyPolyline(pts, 1e-9);
    expect(s).toHaveLength(n);
    expect(s.every((p, i) => p[0] === pts[i]![0] && p[1] === pts[i]![1])).toBe(true);
  }, 60_000);
});
