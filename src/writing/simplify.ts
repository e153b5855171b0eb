/**
 * Polyline simplification within a distance tolerance, by simplify-js's Ramer-Douglas-Peucker
 * (its "high quality" mode: no radial pre-pass, whose error would add to the tolerance).
 *
 * Guarantee (both directions, so the Hausdorff distance is at most tol): every removed vertex lies
 * within tol of the kept chord that replaces it (simplify-js measures the distance to the chord
 * segment), and every point of a kept chord lies within tol of the original polyline, because
 * the original sub-polyline joins the chord's two ends and none of its vertices, hence none of its
 * points, is farther than tol from the chord's line.
 *
 * Cost: RDP is O(n log n) on ordinary input but O(n^2) on a crafted one (each split peels off one
 * vertex), with recursion as deep as n. The polyline is therefore simplified in runs of at most
 * CHUNK vertices (the runs share their end vertices, which are kept): at most O(n CHUNK) work and
 * recursion CHUNK deep, whatever the input. It costs at most one extra kept vertex per run.
 */
import simplify from 'simplify-js';
import type { Point } from './geometry';

const CHUNK = 256;

/** The polyline with the vertices RDP can drop within tolCm (cm); the ends are always kept. */
export function simplifyPolyline(points: readonly Point[], tolCm: number): Point[] {
  if (points.length <= 2) return [...points];
  const out: Point[] = [points[0]!];
  for (let from = 0; from < points.length - 1; from += CHUNK) {
    const to = Math.min(points.length - 1, from + CHUNK);
    const run: { x: number; y: number }[] = [];
    for (let i = from; i <= to; i++) run.push({ x: points[i]![0], y: points[i]![1] });
    const kept = simplify(run, tolCm, true);
    for (let k = 1; k < kept.length; k++) out.push([kept[k]!.x, kept[k]!.y]);
  }
  return out;
}
