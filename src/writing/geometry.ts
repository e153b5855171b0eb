/**
 * Plane geometry for writing: points, strokes and the distance of a point to a polyline.
 * Lengths in cm in the arm's base frame (x forward, y left), unless a comment says em.
 */

/** A point in the plane [x, y]. */
export type Point = readonly [x: number, y: number];

/**
 * One pen-down stroke: the pen drops at points[0], follows the polyline and lifts at the last point.
 * A single point is a dot (drop, settle, lift).
 */
export interface Stroke {
  readonly points: readonly Point[];
  /** Where it came from: the index of the character in the text (and the character), when known. */
  readonly char?: { readonly index: number; readonly text: string };
}

export interface Bounds {
  readonly minX: number;
  readonly minY: number;
  readonly maxX: number;
  readonly maxY: number;
}

/** Bounding box of every point of the strokes (null when there is no point). */
export function boundsOf(strokes: readonly Stroke[]): Bounds | null {
  let minX = Infinity,
    minY = Infinity,
    maxX = -Infinity,
    maxY = -Infinity;
  for (const s of strokes) {
    for (const [x, y] of s.points) {
      if (x < minX) minX = x;
      if (x > maxX) maxX = x;
      if (y < minY) minY = y;
      if (y > maxY) maxY = y;
    }
  }
  return minX <= maxX ? { minX, minY, maxX, maxY } : null;
}

/** Distance from (px, py) to the segment a-b. */
export function distToSegment(px: number, py: number, a: Point, b: Point): number {
  const dx = b[0] - a[0],
    dy = b[1] - a[1];
  const l2 = dx * dx + dy * dy;
  let u = l2 > 0 ? ((px - a[0]) * dx + (py - a[1]) * dy) / l2 : 0;
  u = u < 0 ? 0 : u > 1 ? 1 : u;
  const ex = a[0] + u * dx - px,
    ey = a[1] + u * dy - py;
  return Math.sqrt(ex * ex + ey * ey);
}

/** Distance from (px, py) to the polyline (a single point counts as a dot). */
export function distToPolyline(px: number, py: number, points: readonly Point[]): number {
  if (points.length === 1) return Math.hypot(px - points[0]![0], py - points[0]![1]);
  let best = Infinity;
  for (let i = 1; i < points.length; i++) {
    const d = distToSegment(px, py, points[i - 1]!, points[i]!);
    if (d < best) best = d;
  }
  return best;
}

/** Length of a polyline. */
export function polylineLength(points: readonly Point[]): number {
  let L = 0;
  for (let i = 1; i < points.length; i++)
    L += Math.hypot(points[i]![0] - points[i - 1]![0], points[i]![1] - points[i - 1]![1]);
  return L;
}

/**
 * The polyline without repeated points (closer than `tol`); a polyline that collapses to one point
 * is a dot.
 */
export function dedupe(points: readonly Point[], tol = 1e-9): Point[] {
  const out: Point[] = [];
  const tol2 = tol * tol;
  for (const p of points) {
    const q = out[out.length - 1];
    if (q) {
      const dx = p[0] - q[0],
        dy = p[1] - q[1];
      if (dx * dx + dy * dy <= tol2) continue;
    }
    out.push(p);
  }
  return out;
}

/**
 * Points along every segment of the strokes, at most `stepCm` apart (the vertices included), with
 * the stroke and vertex they belong to: what the reach check tests.
 */
export function densify(
  strokes: readonly Stroke[],
  stepCm: number,
): { x: number; y: number; stroke: number; vertex: number }[] {
  const out: { x: number; y: number; stroke: number; vertex: number }[] = [];
  strokes.forEach((s, si) => {
    const pts = s.points;
    pts.forEach((p, i) => {
      if (i > 0) {
        const a = pts[i - 1]!;
        const n = Math.ceil(Math.hypot(p[0] - a[0], p[1] - a[1]) / stepCm);
        for (let k = 1; k < n; k++) {
          out.push({
            x: a[0] + ((p[0] - a[0]) * k) / n,
            y: a[1] + ((p[1] - a[1]) * k) / n,
            stroke: si,
            vertex: i - 1,
          });
        }
      }
      out.push({ x: p[0], y: p[1], stroke: si, vertex: i });
    });
  });
  return out;
}
