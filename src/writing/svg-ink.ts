/**
 * Where the importer puts what it draws: polylines of points in cm (after every transform), with
 * the import's caps enforced as points arrive: at most `maxPoints` points in all, each finite and
 * within {@link SVG_MAX_EXTENT_CM} of the document's origin.
 */
import type { Point } from './geometry';
import { apply, type Matrix } from './svg-transform';
import { svgFail } from './svg-scan';

/** Points are refused beyond this distance from the document's origin on either axis, cm (100 m). */
export const SVG_MAX_EXTENT_CM = 10_000;

export class InkSink {
  readonly polylines: Point[][] = [];
  private count = 0;
  private cur: Point[] | null = null;

  constructor(readonly maxPoints: number) {}

  /** Points taken so far. */
  get points(): number {
    return this.count;
  }

  /** Refuses now when `n` more points would pass the cap (a cheap check before expensive work). */
  reserve(n: number, what: string): void {
    if (this.count + n > this.maxPoints)
      svgFail(
        `${what} would take at least ${this.count + n} points in all; at most ${this.maxPoints} are allowed ` +
          `(simplify the drawing, e.g. with a larger flattening tolerance)`,
      );
  }

  /** Starts a new polyline (the next point is a pen-down). */
  begin(): void {
    this.cur = [];
    this.polylines.push(this.cur);
  }

  /** Adds the point (x, y) in user units, transformed by m into cm. */
  add(m: Matrix, x: number, y: number, what: string): void {
    if (++this.count > this.maxPoints)
      svgFail(
        `more than ${this.maxPoints} points after flattening curves (at ${what}); simplify the drawing`,
      );
    const p = apply(m, x, y);
    if (!(Math.abs(p[0]) <= SVG_MAX_EXTENT_CM && Math.abs(p[1]) <= SVG_MAX_EXTENT_CM))
      svgFail(
        `${what} has a point at (${p[0]}, ${p[1]}) cm after its transforms; points must lie within ` +
          `${SVG_MAX_EXTENT_CM} cm of the document's origin`,
      );
    if (!this.cur) this.begin();
    this.cur!.push(p);
  }
}
