/**
 * Ellipses and elliptical arcs as chords within a distance tolerance: used by <circle>,
 * <ellipse> and the path command A (whose centre and angles svg-pathdata computes from the
 * endpoint form, SVG 1.1 appendix F.6.5).
 *
 * The ellipse is the unit circle mapped by diag(rx, ry), a rotation and the element's transform
 * m. A chord spanning the angle step h of the unit circle lies within 1 - cos(h / 2) of it, and a
 * linear map stretches distances by at most its largest singular value, so with sigma the largest
 * singular value of m times max(rx, ry) the chords stay within tol of the drawn curve when
 * sigma (1 - cos(h / 2)) <= tol.
 */
import type { InkSink } from './svg-ink';
import type { Matrix } from './svg-transform';

/** The largest singular value of m's linear part: the most it stretches a length. */
export function maxStretch(m: Matrix): number {
  const [a, b, c, d] = m;
  const t = a * a + b * b + c * c + d * d;
  const det = a * d - b * c;
  return Math.sqrt((t + Math.sqrt(Math.max(0, t * t - 4 * det * det))) / 2);
}

/** Most chords per full turn. */
const MAX_PER_TURN = 10_000;

/** Chords for an arc of `span` rad of an ellipse whose largest radius is sigma cm, within tol cm. */
export function chordsFor(sigma: number, span: number, tol: number): number {
  const h = sigma > tol / 2 ? 2 * Math.acos(1 - tol / sigma) : Math.PI;
  const perTurn = Math.min(MAX_PER_TURN, Math.max(8, Math.ceil((2 * Math.PI) / h)));
  return Math.max(1, Math.ceil((perTurn * Math.abs(span)) / (2 * Math.PI)));
}

export interface EllipseArc {
  readonly cx: number;
  readonly cy: number;
  readonly rx: number;
  readonly ry: number;
  /** Rotation of the x radius, rad. */
  readonly rot: number;
  /** Start and end parameter, rad (t1 < t0 runs clockwise in the ellipse's frame). */
  readonly t0: number;
  readonly t1: number;
}

/**
 * Adds the points of the arc at its parameters t0 + (t1 - t0) k / n for k = 1..n (k = 0 too when
 * `withStart`), in user units mapped by m, n chosen as above.
 */
export function addEllipseArc(
  ink: InkSink,
  m: Matrix,
  e: EllipseArc,
  tol: number,
  withStart: boolean,
  what: string,
): void {
  const n = chordsFor(Math.max(e.rx, e.ry) * maxStretch(m), e.t1 - e.t0, tol);
  ink.reserve(n + 1, what);
  const cr = Math.cos(e.rot),
    sr = Math.sin(e.rot);
  for (let k = withStart ? 0 : 1; k <= n; k++) {
    const t = e.t0 + ((e.t1 - e.t0) * k) / n;
    const u = e.rx * Math.cos(t),
      v = e.ry * Math.sin(t);
    ink.add(m, e.cx + u * cr - v * sr, e.cy + u * sr + v * cr, what);
  }
}
