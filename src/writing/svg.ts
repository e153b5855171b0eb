/**
 * SVG: import a simple SVG into strokes (and, re-exported from svg-export.ts, export what was
 * drawn). Pure string work, no DOM, so it runs the same in Node, a Worker and the page.
 *
 * Import accepts <svg>, <g>, <line>, <polyline>, <polygon>, <rect>, <circle>, <ellipse> and
 * <path> with every path command (M L H V C S Q T A Z, either case; elliptical arcs are converted
 * to cubic curves), `transform` attributes (matrix, translate, scale, rotate, skewX, skewY), and
 * skips <title>, <desc>, <metadata>, <defs>, <style>, comments and processing instructions.
 * Curves are flattened to straight segments within `toleranceCm`. Anything else that draws (text,
 * images, <use>) or could be hostile (DOCTYPE / entities, scripts, event handlers, CDATA, external
 * references) is refused with a message saying what was found and what is allowed. Sizes follow
 * SVG's rules: a <rect> of negative width or height is an error (refused, as a negative radius
 * is), and a zero width, height or radius disables rendering of the element (nothing is drawn).
 *
 * Bounds (each refused with a message naming the limit): at most SVG_MAX_BYTES characters,
 * SVG_MAX_ELEMENTS elements, nesting 64 deep, SVG_MAX_POINTS points after flattening, numbers of
 * at most 40 characters and magnitude 1e7, a document size from 0.001 to 10000 cm, every point
 * finite and within SVG_MAX_EXTENT_CM of the origin after its transforms. The scan is linear
 * (svg-scan.ts) and path data is counted before it is parsed (svg-path.ts), so the cost of any
 * input is proportional to its length, and refusals come at the first item past a limit.
 *
 * Coordinates: the imported strokes are in cm with y up (SVG's y points down), from the
 * document's size (width/height with units, against the viewBox; user units without them are CSS
 * pixels, 1/96 in). Use {@link fitStrokes} to place them in a writing area.
 */
import { InputError, describeValue } from '../errors';
import { boundsOf, dedupe, type Point, type Stroke } from './geometry';
import type { WritingArea } from './layout';
import { addEllipseArc } from './svg-ellipse';
import { InkSink } from './svg-ink';
import { scanNumbers, numberWithUnit, SVG_MAX_ABS } from './svg-numbers';
import { flattenPath } from './svg-path';
import { scanTags, svgFail, type SvgTag } from './svg-scan';
import { compose, parseTransform, type Matrix } from './svg-transform';

export { toSvg, type SvgExportOptions } from './svg-export';
export { SVG_MAX_EXTENT_CM } from './svg-ink';

export interface SvgImportOptions {
  /** Largest distance of the flattened segments from a curve, cm (default 0.005 = 0.05 mm). */
  readonly toleranceCm?: number;
}

export const SVG_MAX_BYTES = 1_000_000;
export const SVG_MAX_POINTS = 100_000;
export const SVG_MAX_ELEMENTS = 20_000;
const MAX_DEPTH = 64;
/** The document's width and height, when given, cm. */
const DOC_MIN_CM = 0.001,
  DOC_MAX_CM = 10_000;

const SKIP = new Set(['title', 'desc', 'metadata', 'defs', 'style']);
const GROUP = new Set(['svg', 'g']);
const SHAPES = new Set(['line', 'polyline', 'polygon', 'path', 'rect', 'circle', 'ellipse']);
const ALLOWED = 'svg, g, line, polyline, polygon, rect, circle, ellipse, path';

const UNIT_CM: Readonly<Record<string, number>> = {
  cm: 1,
  mm: 0.1,
  in: 2.54,
  pt: 2.54 / 72,
  pc: 2.54 / 6,
  px: 2.54 / 96,
  '': 2.54 / 96,
};
const UNITS = Object.keys(UNIT_CM);

/**
 * The root's width or height in cm ("21cm", "100mm", "8.5in", "300", "300px"); null for % or
 * none. @throws InputError when it is a length outside DOC_MIN_CM..DOC_MAX_CM.
 */
function lengthCm(attrs: ReadonlyMap<string, string>, key: 'width' | 'height'): number | null {
  const v = attrs.get(key);
  if (v === undefined) return null;
  const r = numberWithUnit(v, UNITS);
  if (!r) return null;
  const cm = r.value * UNIT_CM[r.unit]!;
  if (!(cm >= DOC_MIN_CM && cm <= DOC_MAX_CM))
    svgFail(
      `the document's ${key} ${describeValue(v)} is out of range: it must be from ${DOC_MIN_CM} to ${DOC_MAX_CM} cm`,
    );
  return cm;
}

/** The root's user unit -> cm scale (the y flip is applied at the end). */
function rootMatrix(attrs: ReadonlyMap<string, string>): Matrix {
  const vb = attrs.get('viewBox');
  const w = lengthCm(attrs, 'width'),
    h = lengthCm(attrs, 'height');
  if (vb !== undefined) {
    const v = scanNumbers(vb, 'viewBox');
    if (v.length !== 4 || !(v[2]! > 0 && v[3]! > 0))
      svgFail(
        `viewBox must be 4 numbers "minX minY width height" with positive size, got ${describeValue(vb)}`,
      );
    const sx = w !== null ? w / v[2]! : h !== null ? h / v[3]! : 2.54 / 96;
    const sy = h !== null ? h / v[3]! : sx;
    return compose([sx, 0, 0, sy, 0, 0], [1, 0, 0, 1, -v[0]!, -v[1]!], '<svg>');
  }
  const s = 2.54 / 96;
  return [s, 0, 0, s, 0, 0];
}

function attrNum(attrs: ReadonlyMap<string, string>, key: string, tag: string, fallback?: number): number {
  const v = attrs.get(key);
  if (v === undefined) {
    if (fallback !== undefined) return fallback;
    svgFail(`<${tag}> needs the attribute ${key}`);
  }
  const r = numberWithUnit(v, ['', 'px']);
  if (!r) svgFail(`<${tag}> ${key} must be a number in user units, got ${describeValue(v)}`);
  if (!(Math.abs(r.value) <= SVG_MAX_ABS))
    svgFail(`<${tag}> ${key} is out of range (|v| <= ${SVG_MAX_ABS}): ${describeValue(v)}`);
  return r.value;
}

function shape(name: string, a: ReadonlyMap<string, string>, m: Matrix, tol: number, ink: InkSink): void {
  const where = `<${name}>`;
  const poly = (pts: readonly (readonly [number, number])[]) => {
    ink.reserve(pts.length, where);
    ink.begin();
    for (const [x, y] of pts) ink.add(m, x, y, where);
  };
  if (name === 'line') {
    poly([
      [attrNum(a, 'x1', name, 0), attrNum(a, 'y1', name, 0)],
      [attrNum(a, 'x2', name, 0), attrNum(a, 'y2', name, 0)],
    ]);
  } else if (name === 'polyline' || name === 'polygon') {
    // Two numbers per point, within what is left of the point cap (a polygon closes with one more).
    const left = ink.maxPoints - ink.points - (name === 'polygon' ? 1 : 0);
    const v = scanNumbers(
      a.get('points') ?? '',
      `<${name}> points`,
      2 * Math.max(0, left),
      `that is more than the ${left} points left of the ${SVG_MAX_POINTS} allowed in all`,
    );
    if (v.length % 2 || v.length < 2) svgFail(`<${name}> points must be x,y pairs, got ${v.length} numbers`);
    const pts: [number, number][] = [];
    for (let i = 0; i < v.length; i += 2) pts.push([v[i]!, v[i + 1]!]);
    if (name === 'polygon') pts.push(pts[0]!);
    poly(pts);
  } else if (name === 'rect') {
    const x = attrNum(a, 'x', name, 0),
      y = attrNum(a, 'y', name, 0),
      w = attrNum(a, 'width', name),
      h = attrNum(a, 'height', name);
    if (a.has('rx') || a.has('ry')) svgFail('<rect> with rounded corners (rx, ry) is not supported');
    // SVG's rule: a negative width or height is an error (browsers draw nothing), so the file is
    // refused saying so; zero disables rendering of the element, so it draws nothing here either.
    for (const [k, v] of [
      ['width', w],
      ['height', h],
    ] as const)
      if (v < 0) svgFail(`<rect> ${k} must not be negative, got ${v} (SVG draws nothing for it)`);
    if (w === 0 || h === 0) return;
    poly([
      [x, y],
      [x + w, y],
      [x + w, y + h],
      [x, y + h],
      [x, y],
    ]);
  } else if (name === 'circle' || name === 'ellipse') {
    const cx = attrNum(a, 'cx', name, 0),
      cy = attrNum(a, 'cy', name, 0);
    const rx = name === 'circle' ? attrNum(a, 'r', name) : attrNum(a, 'rx', name);
    const ry = name === 'circle' ? rx : attrNum(a, 'ry', name);
    if (!(rx >= 0 && ry >= 0)) svgFail(`<${name}> radii must not be negative, got ${rx}, ${ry}`);
    // A zero radius disables rendering of the element (SVG), as a zero-sized rect does.
    if (rx === 0 || ry === 0) return;
    ink.begin();
    addEllipseArc(ink, m, { cx, cy, rx, ry, rot: 0, t0: 0, t1: 2 * Math.PI }, tol, true, where);
  } else {
    flattenPath(a.get('d') ?? '', m, tol, ink);
  }
}

/** Refuses what could run code or fetch something: event handlers, external references. */
function checkHostileAttrs(tag: SvgTag): void {
  for (const k of tag.attrs.keys()) {
    if (k.length > 2 && (k[0] === 'o' || k[0] === 'O') && (k[1] === 'n' || k[1] === 'N'))
      svgFail(`<${tag.name}> has an event handler attribute (${k}); scripts are not allowed`);
    if (k === 'href' || k.endsWith(':href'))
      svgFail(`<${tag.name}> has a reference (${k}); external and internal references are not allowed`);
  }
}

/**
 * Parses a simple SVG document into strokes (cm, y up). @throws InputError saying what was found
 * that is not allowed or past which limit (see the module comment), or that nothing drawable was
 * found.
 */
export function parseSvg(svg: string, options: SvgImportOptions = {}): Stroke[] {
  if (typeof svg !== 'string') svgFail(`expected the SVG text, got ${describeValue(svg)}`);
  if (svg.length > SVG_MAX_BYTES)
    svgFail(`the file is ${svg.length} characters; at most ${SVG_MAX_BYTES} are allowed`);
  const tolCm = options.toleranceCm ?? 0.005;
  if (!(typeof tolCm === 'number' && tolCm >= 1e-4 && tolCm <= 1))
    throw new InputError(
      `toleranceCm must be a distance in cm from 0.0001 to 1, got ${describeValue(tolCm)}`,
      'toleranceCm',
    );
  const ink = new InkSink(SVG_MAX_POINTS);
  const stack: { name: string; m: Matrix; skip: boolean }[] = [];
  let sawRoot = false;
  let elements = 0;
  scanTags(svg, (t) => {
    if (t.closing) {
      const top = stack.pop();
      if (!top || top.name !== t.name)
        svgFail(`</${t.raw}> does not match the open element${top ? ` <${top.name}>` : ''}`);
      return;
    }
    if (++elements > SVG_MAX_ELEMENTS)
      svgFail(`more than ${SVG_MAX_ELEMENTS} elements; at most ${SVG_MAX_ELEMENTS} are allowed`);
    if (stack.length >= MAX_DEPTH) svgFail(`elements are nested more than ${MAX_DEPTH} deep`);
    const parent = stack[stack.length - 1];
    if (parent?.skip) {
      if (!t.selfClosing) stack.push({ name: t.name, m: parent.m, skip: true });
      return;
    }
    if (!sawRoot) {
      if (t.name !== 'svg') svgFail(`the document must start with <svg>, got <${t.raw}>`);
      sawRoot = true;
    } else if (!parent) svgFail(`<${t.raw}> comes after the end of the <svg> element`);
    checkHostileAttrs(t);
    if (t.name === 'script' || t.name === 'foreignObject') svgFail(`<${t.name}> is not allowed`);
    const skip = SKIP.has(t.name);
    if (!skip && !GROUP.has(t.name) && !SHAPES.has(t.name))
      svgFail(`<${t.raw}> is not supported (allowed: ${ALLOWED}; ignored: ${[...SKIP].join(', ')})`);
    if (t.name === 'svg' && parent) svgFail('nested <svg> elements are not supported');
    // The root's matrix also flips y (SVG's y points down, the strokes' up).
    let m: Matrix = parent ? parent.m : compose([1, 0, 0, -1, 0, 0], rootMatrix(t.attrs), '<svg>');
    const tr = t.attrs.get('transform');
    if (tr !== undefined && !skip) m = compose(m, parseTransform(tr, `<${t.name}>`), `<${t.name}>`);
    if (SHAPES.has(t.name)) shape(t.name, t.attrs, m, tolCm, ink);
    if (!t.selfClosing) stack.push({ name: t.name, m, skip });
  });
  if (!sawRoot) svgFail('no <svg> element found');
  if (stack.length) svgFail(`<${stack[stack.length - 1]!.name}> is not closed`);
  // A lone moveto draws nothing; a zero-length segment ("M x y Z", a line onto itself) is a dot.
  const drawn: Stroke[] = [];
  for (const pl of ink.polylines) if (pl.length >= 2) drawn.push({ points: dedupe(pl, 1e-7) });
  if (drawn.length === 0)
    svgFail('nothing to draw: no line, polyline, polygon, rect, circle, ellipse or path with points');
  return drawn;
}

// ------------------------------------------------------------------------------ placing

/** Sides shorter than this, cm, count as zero when fitting (a dot is not blown up to the area). */
const FIT_MIN_SIDE_CM = 1e-6;

/**
 * Scales and moves strokes (any units, y up) uniformly so their bounding box fits the area's
 * width and height (rotated with it) and is centred in it. Keeps the aspect ratio; a drawing that
 * is a single dot (or smaller than 1e-6 cm) is moved, not scaled.
 */
export function fitStrokes(strokes: readonly Stroke[], area: WritingArea): Stroke[] {
  const b = boundsOf(strokes);
  if (!b) return [];
  const w = b.maxX - b.minX,
    h = b.maxY - b.minY;
  const k = Math.min(
    w > FIT_MIN_SIDE_CM ? area.width / w : Infinity,
    h > FIT_MIN_SIDE_CM ? area.height / h : Infinity,
  );
  const scale = Number.isFinite(k) ? k : 1;
  const mx = (b.minX + b.maxX) / 2,
    my = (b.minY + b.maxY) / 2;
  const c = Math.cos(area.angle),
    s = Math.sin(area.angle);
  return strokes.map((st) => ({
    ...st,
    points: st.points.map(([x, y]) => {
      const u = (x - mx) * scale,
        v = (y - my) * scale;
      return [area.x + u * c - v * s, area.y + u * s + v * c] as Point;
    }),
  }));
}
