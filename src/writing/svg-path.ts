/**
 * SVG path data (`<path d="...">`) into polylines.
 *
 * Parsing is svg-pathdata's: its parser is a single left-to-right pass that throws a SyntaxError
 * with the position on malformed data, and its transformers make the commands absolute, turn
 * H/V into L and S/T into C/Q, and annotate each elliptical arc (A) with its centre, corrected
 * radii and start and end angles (the endpoint-to-centre conversion of SVG 1.1 appendix F.6.5), so
 * only M L C Q A Z are left to flatten here. Arcs are sampled on the ellipse itself
 * (svg-ellipse.ts), not through the library's cubic approximation, whose own error (up to
 * 2.7e-4 of the radius per quarter turn) would add to the tolerance.
 *
 * Cost: before the library sees the data, one cheap pass ({@link pathSegments}) counts the
 * segments the data holds (a lower bound on the points it will produce) and checks every number's
 * length, so a path that would pass the point cap is refused before any parsing or allocation.
 *
 * Flattening (cm, after the transform m): uniform subdivision with n from the second differences
 * of the control points, which bounds the distance of the chords from the curve by tol:
 * cubic n = ceil(sqrt(0.75 max(|P0 - 2P1 + P2|, |P1 - 2P2 + P3|) / tol)),
 * quadratic n = ceil(sqrt(|P0 - 2P1 + P2| / (4 tol))).
 */
import { SVGPathData, SVGPathDataTransformer, type SVGCommand } from 'svg-pathdata';
import { addEllipseArc } from './svg-ellipse';
import type { InkSink } from './svg-ink';
import { SVG_MAX_ABS, SVG_MAX_NUMBER_CHARS, numberEnd } from './svg-numbers';
import { svgFail } from './svg-scan';
import { apply, type Matrix } from './svg-transform';

/** Numbers per segment of each path command (lower case the same). */
const ARITY_OF: Readonly<Record<string, number>> = {
  M: 2,
  L: 2,
  H: 1,
  V: 1,
  C: 6,
  S: 4,
  Q: 4,
  T: 2,
  A: 7,
  Z: 0,
};
/** ARITY_OF by character code, both cases; -1 for anything that is not a command. */
const ARITY = new Int8Array(128).fill(-1);
for (const [k, v] of Object.entries(ARITY_OF)) {
  ARITY[k.charCodeAt(0)] = v;
  ARITY[k.toLowerCase().charCodeAt(0)] = v;
}

const isSep = (c: number) => c === 0x20 || c === 0x09 || c === 0x0a || c === 0x0d || c === 0x2c;

/**
 * A lower bound on the points the path data produces: one per segment (each group of numbers a
 * command takes, each Z), counted in one pass. Arc flags written without separators ("a5 5 0 11
 * 10 0") count as fewer numbers, which keeps it a lower bound.
 * @throws InputError for a character that is neither a command nor part of a number, or a number
 * longer than SVG_MAX_NUMBER_CHARS. Stops counting once past `stopAfter` (the caller refuses
 * then, so a refusal costs no more than the cap, whatever the length of the data).
 */
export function pathSegments(d: string, stopAfter = Infinity): number {
  let segments = 0;
  let arity = -1;
  let pending = 0;
  let i = 0;
  while (i < d.length) {
    const c = d.charCodeAt(i);
    if (isSep(c)) {
      i++;
      continue;
    }
    const a = c < 128 ? ARITY[c]! : -1;
    if (a >= 0) {
      arity = a;
      pending = 0;
      if (a === 0) segments++;
      i++;
      continue;
    }
    const end = numberEnd(d, i);
    if (end < 0)
      svgFail(
        `path data has something that is not a command or a number at character ${i}: ${JSON.stringify(d.slice(i, i + 20))}`,
      );
    if (end - i > SVG_MAX_NUMBER_CHARS)
      svgFail(`path data has a number longer than ${SVG_MAX_NUMBER_CHARS} characters at character ${i}`);
    if (arity > 0 && ++pending === arity) {
      segments++;
      pending = 0;
    }
    if (segments > stopAfter) return segments;
    i = end;
  }
  return segments;
}

const ok = (v: number) => Math.abs(v) <= SVG_MAX_ABS;

/** Every number of the command within SVG_MAX_ABS (the parser accepts "1e400" as Infinity). */
function checkNumbers(c: SVGCommand): void {
  let fine: boolean;
  switch (c.type) {
    case SVGPathData.CLOSE_PATH:
      return;
    case SVGPathData.HORIZ_LINE_TO:
      fine = ok(c.x);
      break;
    case SVGPathData.VERT_LINE_TO:
      fine = ok(c.y);
      break;
    case SVGPathData.CURVE_TO:
      fine = ok(c.x1) && ok(c.y1) && ok(c.x2) && ok(c.y2) && ok(c.x) && ok(c.y);
      break;
    case SVGPathData.SMOOTH_CURVE_TO:
      fine = ok(c.x2) && ok(c.y2) && ok(c.x) && ok(c.y);
      break;
    case SVGPathData.QUAD_TO:
      fine = ok(c.x1) && ok(c.y1) && ok(c.x) && ok(c.y);
      break;
    case SVGPathData.ARC:
      fine = ok(c.rX) && ok(c.rY) && ok(c.xRot) && ok(c.x) && ok(c.y);
      break;
    default:
      fine = ok(c.x) && ok(c.y);
  }
  if (!fine) svgFail(`path number out of range (|v| <= ${SVG_MAX_ABS}) in ${JSON.stringify(c).slice(0, 80)}`);
}

const dist2 = (p: readonly number[], q: readonly number[], r: readonly number[]) =>
  Math.hypot(p[0]! - 2 * q[0]! + r[0]!, p[1]! - 2 * q[1]! + r[1]!);

/** Most chords per curve segment (the point cap bounds the total anyway). */
const MAX_CHORDS = 10_000;

/**
 * Flattens the path data `d` into `ink` (points in user units mapped by m into cm), chords within
 * `tol` cm of the curves. @throws InputError for malformed data, out-of-range numbers or caps.
 */
export function flattenPath(d: string, m: Matrix, tol: number, ink: InkSink): void {
  ink.reserve(pathSegments(d, ink.maxPoints - ink.points), '<path> d');
  let commands: SVGCommand[];
  try {
    commands = SVGPathData.parse(d);
  } catch (e) {
    svgFail(`path data is malformed: ${e instanceof Error ? e.message : String(e)}`);
  }
  if (commands.length === 0) return;
  if (commands[0]!.type !== SVGPathData.MOVE_TO) svgFail('path data must start with a moveto (M)');
  // The library's transformers, applied to each command in turn (each keeps its own current point).
  const T = SVGPathDataTransformer;
  const toAbs = T.TO_ABS(),
    hvToL = T.NORMALIZE_HVZ(false),
    stToCQ = T.NORMALIZE_ST(),
    arcs = T.ANNOTATE_ARCS();
  const what = '<path>';
  let cx = 0,
    cy = 0,
    sx = 0,
    sy = 0;
  for (const raw of commands) {
    checkNumbers(raw);
    const c = arcs(stToCQ(hvToL(toAbs(raw)))) as SVGCommand;
    switch (c.type) {
      case SVGPathData.MOVE_TO:
        ink.begin();
        ink.add(m, c.x, c.y, what);
        cx = sx = c.x;
        cy = sy = c.y;
        break;
      case SVGPathData.LINE_TO:
        ink.add(m, c.x, c.y, what);
        cx = c.x;
        cy = c.y;
        break;
      case SVGPathData.CLOSE_PATH:
        // Back to the subpath's start; drawing on without a moveto starts there again.
        ink.add(m, sx, sy, what);
        ink.begin();
        ink.add(m, sx, sy, what);
        cx = sx;
        cy = sy;
        break;
      case SVGPathData.CURVE_TO: {
        const P = [apply(m, cx, cy), apply(m, c.x1, c.y1), apply(m, c.x2, c.y2), apply(m, c.x, c.y)];
        const M = Math.max(dist2(P[0]!, P[1]!, P[2]!), dist2(P[1]!, P[2]!, P[3]!));
        const n = Math.min(MAX_CHORDS, Math.max(1, Math.ceil(Math.sqrt((0.75 * M) / tol))));
        ink.reserve(n, what);
        for (let k = 1; k <= n; k++) {
          const u = k / n,
            v = 1 - u;
          const b0 = v * v * v,
            b1 = 3 * v * v * u,
            b2 = 3 * v * u * u,
            b3 = u * u * u;
          ink.add(
            m,
            b0 * cx + b1 * c.x1 + b2 * c.x2 + b3 * c.x,
            b0 * cy + b1 * c.y1 + b2 * c.y2 + b3 * c.y,
            what,
          );
        }
        cx = c.x;
        cy = c.y;
        break;
      }
      case SVGPathData.QUAD_TO: {
        const P = [apply(m, cx, cy), apply(m, c.x1, c.y1), apply(m, c.x, c.y)];
        const n = Math.min(
          MAX_CHORDS,
          Math.max(1, Math.ceil(Math.sqrt(dist2(P[0]!, P[1]!, P[2]!) / (4 * tol)))),
        );
        ink.reserve(n, what);
        for (let k = 1; k <= n; k++) {
          const u = k / n,
            v = 1 - u;
          ink.add(
            m,
            v * v * cx + 2 * v * u * c.x1 + u * u * c.x,
            v * v * cy + 2 * v * u * c.y1 + u * u * c.y,
            what,
          );
        }
        cx = c.x;
        cy = c.y;
        break;
      }
      case SVGPathData.ARC:
        // An arc onto its own start draws nothing (F.6.2); a zero radius is a straight line.
        if (c.x === cx && c.y === cy) break;
        if (c.rX === 0 || c.rY === 0) ink.add(m, c.x, c.y, what);
        else {
          const e = {
            cx: c.cX!,
            cy: c.cY!,
            rx: c.rX,
            ry: c.rY,
            rot: (c.xRot * Math.PI) / 180,
            t0: (c.phi1! * Math.PI) / 180,
            t1: (c.phi2! * Math.PI) / 180,
          };
          addEllipseArc(ink, m, e, tol, false, what);
        }
        cx = c.x;
        cy = c.y;
        break;
      default:
        // The transformers above leave only M L C Q A Z.
        svgFail(`path command type ${c.type} was not normalised`);
    }
  }
}
