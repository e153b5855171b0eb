/**
 * SVG: export what was drawn as an SVG document (a string), and import a simple SVG into strokes.
 * Pure string work, no DOM, so it runs the same in Node and in the page.
 *
 * Import accepts <svg>, <g>, <line>, <polyline>, <polygon>, <rect>, <circle>, <ellipse> and
 * <path> with the commands M L H V C Q Z (either case; S and T too), `transform` attributes
 * (matrix, translate, scale, rotate, skewX, skewY), and skips <title>, <desc>, <metadata>, <defs>,
 * <style> and comments. Curves are flattened to straight segments within `toleranceCm`. Anything
 * else that draws (text, images, <use>, arcs in paths) or could be hostile (DOCTYPE / entities,
 * scripts, CDATA, more than 1 MB, more than 100 000 points) is refused with a message saying what
 * was found and what is allowed.
 *
 * Coordinates: the imported strokes are in cm with y up (SVG's y points down), from the
 * document's size (width/height with units, against the viewBox; user units without them are CSS
 * pixels, 1/96 in). Use {@link fitStrokes} to place them in a writing area.
 */
import { InputError, describeValue } from '../errors';
import { boundsOf, dedupe, type Point, type Stroke } from './geometry';
import type { WritingArea } from './layout';

// ------------------------------------------------------------------------------ export

export interface SvgExportOptions {
  /** Pen line width, mm (default 0.5). */
  readonly penWidthMm?: number;
  /** Margin round the drawing, cm (default 0.5). */
  readonly marginCm?: number;
  /** Pen-up moves to draw dashed (from the end of one stroke to the start of the next); default none. */
  readonly travel?: boolean;
  /** A title element (escaped). */
  readonly title?: string;
}

const n4 = (v: number) => {
  const r = Math.round(v * 1e4) / 1e4;
  return Object.is(r, -0) ? '0' : String(r);
};

function escapeXml(s: string): string {
  return s.replace(
    /[<>&"']/g,
    (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;', "'": '&apos;' })[c]!,
  );
}

/**
 * The strokes (cm, y up) as an SVG document in cm: one <polyline> per stroke (a dot is a
 * zero-length <line> with a round cap), y flipped so the drawing reads as on the paper, sized to
 * the strokes' bounds plus the margin.
 */
export function toSvg(strokes: readonly Stroke[], options: SvgExportOptions = {}): string {
  const pen = (options.penWidthMm ?? 0.5) / 10;
  const m = options.marginCm ?? 0.5;
  const b = boundsOf(strokes) ?? { minX: 0, minY: 0, maxX: 0, maxY: 0 };
  const w = b.maxX - b.minX + 2 * m,
    h = b.maxY - b.minY + 2 * m;
  const X = (x: number) => n4(x - b.minX + m);
  const Y = (y: number) => n4(b.maxY - y + m);
  const out: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${n4(w)}cm" height="${n4(h)}cm" viewBox="0 0 ${n4(w)} ${n4(h)}">`,
  ];
  if (options.title) out.push(`  <title>${escapeXml(options.title)}</title>`);
  out.push(
    `  <g fill="none" stroke="#000" stroke-width="${n4(pen)}" stroke-linecap="round" stroke-linejoin="round">`,
  );
  for (const s of strokes) {
    const p = s.points;
    if (p.length === 1)
      out.push(`    <line x1="${X(p[0]![0])}" y1="${Y(p[0]![1])}" x2="${X(p[0]![0])}" y2="${Y(p[0]![1])}"/>`);
    else out.push(`    <polyline points="${p.map(([x, y]) => `${X(x)},${Y(y)}`).join(' ')}"/>`);
  }
  out.push('  </g>');
  if (options.travel && strokes.length > 1) {
    out.push(
      `  <g fill="none" stroke="#888" stroke-width="${n4(pen / 2)}" stroke-dasharray="${n4(pen * 3)} ${n4(pen * 3)}">`,
    );
    for (let i = 1; i < strokes.length; i++) {
      const a = strokes[i - 1]!.points.at(-1)!,
        c = strokes[i]!.points[0]!;
      out.push(`    <line x1="${X(a[0])}" y1="${Y(a[1])}" x2="${X(c[0])}" y2="${Y(c[1])}"/>`);
    }
    out.push('  </g>');
  }
  out.push('</svg>');
  return out.join('\n') + '\n';
}

// ------------------------------------------------------------------------------ import

export interface SvgImportOptions {
  /** Largest distance of the flattened segments from a curve, cm (default 0.005 = 0.05 mm). */
  readonly toleranceCm?: number;
}

export const SVG_MAX_BYTES = 1_000_000;
export const SVG_MAX_POINTS = 100_000;
const MAX_DEPTH = 64;

type M = [number, number, number, number, number, number]; // a b c d e f: x' = a x + c y + e
const IDENTITY: M = [1, 0, 0, 1, 0, 0];
const mul = (m: M, n: M): M => [
  m[0] * n[0] + m[2] * n[1],
  m[1] * n[0] + m[3] * n[1],
  m[0] * n[2] + m[2] * n[3],
  m[1] * n[2] + m[3] * n[3],
  m[0] * n[4] + m[2] * n[5] + m[4],
  m[1] * n[4] + m[3] * n[5] + m[5],
];
const apply = (m: M, x: number, y: number): Point => [m[0] * x + m[2] * y + m[4], m[1] * x + m[3] * y + m[5]];

const NUM = /[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?/g;

function fail(msg: string): never {
  throw new InputError(`SVG import: ${msg}`, 'svg');
}

function numbers(s: string, what: string): number[] {
  const rest = s.replace(NUM, ' ').replace(/[\s,]+/g, '');
  if (rest.length) fail(`${what} has something that is not a number: ${describeValue(rest.slice(0, 20))}`);
  const out = (s.match(NUM) ?? []).map(Number);
  for (const v of out)
    if (!Number.isFinite(v) || Math.abs(v) > 1e7)
      fail(`${what} has a number out of range (|v| <= 1e7): ${v}`);
  return out;
}

function parseTransform(s: string): M {
  let m: M = IDENTITY;
  const re = /\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^)]*)\)\s*,?/gy;
  let pos = 0;
  for (;;) {
    re.lastIndex = pos;
    const t = re.exec(s);
    if (!t) break;
    pos = re.lastIndex;
    const a = numbers(t[2]!, `transform ${t[1]}`);
    const need = (ok: boolean) => ok || fail(`transform ${t[1]}(${t[2]}) has the wrong number of values`);
    let n: M;
    switch (t[1]) {
      case 'matrix':
        need(a.length === 6);
        n = a as M;
        break;
      case 'translate':
        need(a.length === 1 || a.length === 2);
        n = [1, 0, 0, 1, a[0]!, a[1] ?? 0];
        break;
      case 'scale':
        need(a.length === 1 || a.length === 2);
        n = [a[0]!, 0, 0, a[1] ?? a[0]!, 0, 0];
        break;
      case 'rotate': {
        need(a.length === 1 || a.length === 3);
        const r = (a[0]! * Math.PI) / 180,
          c = Math.cos(r),
          si = Math.sin(r);
        const cx = a[1] ?? 0,
          cy = a[2] ?? 0;
        n = mul(mul([1, 0, 0, 1, cx, cy], [c, si, -si, c, 0, 0]), [1, 0, 0, 1, -cx, -cy]);
        break;
      }
      case 'skewX':
        need(a.length === 1);
        n = [1, 0, Math.tan((a[0]! * Math.PI) / 180), 1, 0, 0];
        break;
      default:
        need(a.length === 1);
        n = [1, Math.tan((a[0]! * Math.PI) / 180), 0, 1, 0, 0];
    }
    m = mul(m, n);
  }
  if (s.slice(pos).trim().length)
    fail(
      `transform ${describeValue(s.slice(0, 40))} is not understood (allowed: matrix, translate, scale, rotate, skewX, skewY)`,
    );
  return m;
}

function decodeEntities(s: string): string {
  return s.replace(/&(#x[0-9a-fA-F]+|#\d+|amp|lt|gt|quot|apos);/g, (_, e: string) => {
    if (e[0] === '#') {
      const cp = e[1] === 'x' ? parseInt(e.slice(2), 16) : parseInt(e.slice(1), 10);
      return cp > 0 && cp <= 0x10ffff ? String.fromCodePoint(cp) : '';
    }
    return ({ amp: '&', lt: '<', gt: '>', quot: '"', apos: "'" } as Record<string, string>)[e]!;
  });
}

function parseAttrs(s: string, tag: string): Map<string, string> {
  const attrs = new Map<string, string>();
  const re = /\s*([A-Za-z_:][\w:.-]*)\s*=\s*("([^"]*)"|'([^']*)')/y;
  let pos = 0;
  while (pos < s.length) {
    re.lastIndex = pos;
    const m = re.exec(s);
    if (!m) {
      if (s.slice(pos).trim() === '' || s.slice(pos).trim() === '/') break;
      fail(`<${tag}> has a malformed attribute near ${describeValue(s.slice(pos, pos + 30).trim())}`);
    }
    attrs.set(m[1]!, decodeEntities(m[3] ?? m[4] ?? ''));
    pos = re.lastIndex;
  }
  return attrs;
}

const SKIP = new Set(['title', 'desc', 'metadata', 'defs', 'style']);
const GROUP = new Set(['svg', 'g']);
const SHAPES = new Set(['line', 'polyline', 'polygon', 'path', 'rect', 'circle', 'ellipse']);

/** Length in cm of an SVG length ("21cm", "100mm", "8.5in", "300", "300px"); null for % or none. */
function lengthCm(v: string | undefined): number | null {
  if (v === undefined) return null;
  const m = /^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(cm|mm|in|pt|pc|px|)\s*$/.exec(v);
  if (!m) return null;
  const k = { cm: 1, mm: 0.1, in: 2.54, pt: 2.54 / 72, pc: 2.54 / 6, px: 2.54 / 96, '': 2.54 / 96 }[
    m[2] as 'cm'
  ];
  const x = Number(m[1]) * k;
  return x > 0 && Number.isFinite(x) ? x : null;
}

/** The root's user unit -> cm scale (and the y flip, applied at the end). */
function rootMatrix(attrs: Map<string, string>): M {
  const vb = attrs.get('viewBox');
  const w = lengthCm(attrs.get('width')),
    h = lengthCm(attrs.get('height'));
  if (vb) {
    const v = numbers(vb, 'viewBox');
    if (v.length !== 4 || !(v[2]! > 0 && v[3]! > 0))
      fail(`viewBox must be 4 numbers "minX minY width height" with positive size, got ${describeValue(vb)}`);
    const sx = w !== null ? w / v[2]! : h !== null ? h / v[3]! : 2.54 / 96;
    const sy = h !== null ? h / v[3]! : sx;
    return [sx, 0, 0, sy, -v[0]! * sx, -v[1]! * sy];
  }
  const s = 2.54 / 96;
  return [s, 0, 0, s, 0, 0];
}

/**
 * Flattens the path data `d` into polylines (in the element's user units, transformed by m).
 * Curves: uniform subdivision with n from the second differences of the control points, so the
 * chords stay within tol of the curve (cubic: n = ceil(sqrt(0.75 max|P0 - 2P1 + P2|, |P1 - 2P2 + P3| / tol));
 * quadratic: n = ceil(sqrt(|P0 - 2P1 + P2| / (4 tol)))), all in cm after the transform.
 */
function parsePath(d: string, m: M, tol: number, out: Point[][], budget: { n: number }): void {
  const tokens = d.match(/[A-Za-z]|[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?/g) ?? [];
  const junk = d.replace(/[A-Za-z]|[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|[\s,]/g, '');
  if (junk.length)
    fail(`path data has characters that are not commands or numbers: ${describeValue(junk.slice(0, 20))}`);
  let i = 0;
  let cx = 0,
    cy = 0,
    sx = 0,
    sy = 0;
  let lastCtrl: [number, number] | null = null;
  let lastCmd = '';
  let cur: Point[] | null = null;
  const add = (x: number, y: number) => {
    if (++budget.n > SVG_MAX_POINTS)
      fail(`more than ${SVG_MAX_POINTS} points after flattening curves; simplify the drawing`);
    cur!.push(apply(m, x, y));
  };
  const num = (): number => {
    const t = tokens[i];
    if (t === undefined || /^[A-Za-z]$/.test(t)) fail(`path command ${lastCmd} is missing a number`);
    i++;
    const v = Number(t);
    if (!Number.isFinite(v) || Math.abs(v) > 1e7) fail(`path number out of range (|v| <= 1e7): ${t}`);
    return v;
  };
  let cmd = '';
  let prevC = ''; // the previous segment's command, upper case (for S and T reflections)
  while (i < tokens.length) {
    const t = tokens[i]!;
    if (/^[A-Za-z]$/.test(t)) {
      cmd = t;
      i++;
      if (!'MmLlHhVvCcQqSsTtZz'.includes(cmd))
        fail(
          `path command '${cmd}' is not supported (allowed: M L H V C Q S T Z${cmd === 'A' || cmd === 'a' ? '; convert arcs to curves first' : ''})`,
        );
    } else if (cmd === '') fail('path data must start with a moveto (M)');
    else if (cmd === 'Z' || cmd === 'z') fail('path has numbers after Z');
    lastCmd = cmd;
    const rel = cmd === cmd.toLowerCase();
    const C = cmd.toUpperCase();
    const ox = rel ? cx : 0,
      oy = rel ? cy : 0;
    if (C === 'M') {
      cx = ox + num();
      cy = oy + num();
      sx = cx;
      sy = cy;
      cur = [];
      out.push(cur);
      add(cx, cy);
      cmd = rel ? 'l' : 'L'; // later pairs are linetos
      lastCtrl = null;
      prevC = 'M';
      continue;
    }
    if (C === 'Z') {
      if (cur) {
        add(sx, sy);
        cx = sx;
        cy = sy;
        cur = [];
        out.push(cur);
        add(cx, cy);
      }
      lastCtrl = null;
      prevC = 'Z';
      continue;
    }
    if (!cur) fail('path data must start with a moveto (M)');
    if (C === 'L') {
      cx = ox + num();
      cy = oy + num();
      add(cx, cy);
      lastCtrl = null;
    } else if (C === 'H') {
      cx = ox + num();
      add(cx, cy);
      lastCtrl = null;
    } else if (C === 'V') {
      cy = oy + num();
      add(cx, cy);
      lastCtrl = null;
    } else if (C === 'C' || C === 'S') {
      let x1: number, y1: number;
      if (C === 'C') {
        x1 = ox + num();
        y1 = oy + num();
      } else {
        const prevCubic = lastCtrl !== null && (prevC === 'C' || prevC === 'S');
        x1 = prevCubic ? 2 * cx - lastCtrl![0] : cx;
        y1 = prevCubic ? 2 * cy - lastCtrl![1] : cy;
      }
      const x2 = ox + num(),
        y2 = oy + num(),
        x3 = ox + num(),
        y3 = oy + num();
      const P = [apply(m, cx, cy), apply(m, x1, y1), apply(m, x2, y2), apply(m, x3, y3)];
      const M1 = Math.hypot(P[0]![0] - 2 * P[1]![0] + P[2]![0], P[0]![1] - 2 * P[1]![1] + P[2]![1]);
      const M2 = Math.hypot(P[1]![0] - 2 * P[2]![0] + P[3]![0], P[1]![1] - 2 * P[2]![1] + P[3]![1]);
      const n = Math.min(10000, Math.max(1, Math.ceil(Math.sqrt((0.75 * Math.max(M1, M2)) / tol))));
      for (let k = 1; k <= n; k++) {
        const u = k / n,
          v = 1 - u;
        const b0 = v * v * v,
          b1 = 3 * v * v * u,
          b2 = 3 * v * u * u,
          b3 = u * u * u;
        const x = b0 * cx + b1 * x1 + b2 * x2 + b3 * x3,
          y = b0 * cy + b1 * y1 + b2 * y2 + b3 * y3;
        add(x, y);
      }
      lastCtrl = [x2, y2];
      cx = x3;
      cy = y3;
    } else {
      // Q / T
      let x1: number, y1: number;
      if (C === 'Q') {
        x1 = ox + num();
        y1 = oy + num();
      } else {
        const prevQuad = lastCtrl !== null && (prevC === 'Q' || prevC === 'T');
        x1 = prevQuad ? 2 * cx - lastCtrl![0] : cx;
        y1 = prevQuad ? 2 * cy - lastCtrl![1] : cy;
      }
      const x2 = ox + num(),
        y2 = oy + num();
      const P = [apply(m, cx, cy), apply(m, x1, y1), apply(m, x2, y2)];
      const M1 = Math.hypot(P[0]![0] - 2 * P[1]![0] + P[2]![0], P[0]![1] - 2 * P[1]![1] + P[2]![1]);
      const n = Math.min(10000, Math.max(1, Math.ceil(Math.sqrt(M1 / (4 * tol)))));
      for (let k = 1; k <= n; k++) {
        const u = k / n,
          v = 1 - u;
        add(v * v * cx + 2 * v * u * x1 + u * u * x2, v * v * cy + 2 * v * u * y1 + u * u * y2);
      }
      lastCtrl = [x1, y1];
      cx = x2;
      cy = y2;
    }
    prevC = C;
  }
}

/**
 * Parses a simple SVG document into strokes (cm, y up). @throws InputError saying what was found
 * that is not allowed (see the module comment), or that nothing drawable was found.
 */
export function parseSvg(svg: string, options: SvgImportOptions = {}): Stroke[] {
  if (typeof svg !== 'string') fail(`expected the SVG text, got ${describeValue(svg)}`);
  if (svg.length > SVG_MAX_BYTES)
    fail(`the file is ${svg.length} characters; at most ${SVG_MAX_BYTES} are allowed`);
  const tolCm = options.toleranceCm ?? 0.005;
  if (!(typeof tolCm === 'number' && tolCm >= 1e-4 && tolCm <= 1))
    throw new InputError(
      `toleranceCm must be a distance in cm from 0.0001 to 1, got ${describeValue(tolCm)}`,
      'toleranceCm',
    );
  if (/<!DOCTYPE|<!ENTITY/i.test(svg))
    fail('DOCTYPE and ENTITY declarations are not allowed (they can expand without bound)');
  if (/<!\[CDATA\[/i.test(svg)) fail('CDATA sections are not allowed');
  const text = svg.replace(/<!--[\s\S]*?-->/g, '').replace(/<\?[\s\S]*?\?>/g, '');
  if (/<!--/.test(text)) fail('a comment is not closed');
  const tagRe = /<(\/?)([A-Za-z_][\w:.-]*)([^>]*?)(\/?)>/g;
  const polylines: Point[][] = [];
  const stack: { name: string; m: M; skip: boolean }[] = [];
  const budget = { n: 0 };
  let sawRoot = false;
  let lastEnd = 0;
  for (let t = tagRe.exec(text); t; t = tagRe.exec(text)) {
    const between = text.slice(lastEnd, t.index);
    if (between.includes('<'))
      fail(
        `a tag is malformed near ${describeValue(between.slice(between.indexOf('<'), between.indexOf('<') + 30))}`,
      );
    lastEnd = tagRe.lastIndex;
    const closing = t[1] === '/';
    const raw = t[2]!;
    const name = raw.replace(/^svg:/, '');
    const selfClose = t[4] === '/';
    if (closing) {
      const top = stack.pop();
      if (!top || top.name !== name)
        fail(`</${raw}> does not match the open element${top ? ` <${top.name}>` : ''}`);
      continue;
    }
    const parent = stack[stack.length - 1];
    if (parent?.skip) {
      if (!selfClose) stack.push({ name, m: parent.m, skip: true });
      continue;
    }
    if (!sawRoot) {
      if (name !== 'svg') fail(`the document must start with <svg>, got <${raw}>`);
      sawRoot = true;
    }
    if (stack.length >= MAX_DEPTH) fail(`elements are nested more than ${MAX_DEPTH} deep`);
    const attrs = parseAttrs(t[3]!, name);
    for (const k of attrs.keys())
      if (/^on/i.test(k)) fail(`<${name}> has an event handler attribute (${k}); scripts are not allowed`);
    if (name === 'script' || name === 'foreignObject') fail(`<${name}> is not allowed`);
    let m: M = parent ? parent.m : IDENTITY;
    if (name === 'svg' && !parent) {
      m = rootMatrix(attrs);
    }
    const tr = attrs.get('transform');
    if (tr !== undefined) m = mul(m, parseTransform(tr));
    const skip = SKIP.has(name);
    if (!skip && !GROUP.has(name) && !SHAPES.has(name))
      fail(
        `<${raw}> is not supported (allowed: svg, g, line, polyline, polygon, rect, circle, ellipse, path; ignored: ${[...SKIP].join(', ')})`,
      );
    if (name === 'svg' && parent) fail('nested <svg> elements are not supported');
    if (SHAPES.has(name)) shape(name, attrs, m, tolCm, polylines, budget);
    if (!selfClose) stack.push({ name, m, skip });
  }
  if (!sawRoot) fail('no <svg> element found');
  if (stack.length) fail(`<${stack[stack.length - 1]!.name}> is not closed`);
  // y up: flip and keep the drawing where it was relative to its top.
  // A lone moveto draws nothing; a zero-length segment ("M x y Z", a line onto itself) is a dot.
  const drawn: Stroke[] = [];
  for (const pl of polylines) {
    if (pl.length < 2) continue;
    drawn.push({
      points: dedupe(
        pl.map(([x, y]) => [x, -y] as Point),
        1e-7,
      ),
    });
  }
  if (drawn.length === 0)
    fail('nothing to draw: no line, polyline, polygon, rect, circle, ellipse or path with points');
  return drawn;
}

function attrNum(attrs: Map<string, string>, key: string, tag: string, fallback?: number): number {
  const v = attrs.get(key);
  if (v === undefined) {
    if (fallback !== undefined) return fallback;
    fail(`<${tag}> needs the attribute ${key}`);
  }
  const m = /^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(px)?\s*$/.exec(v);
  if (!m) fail(`<${tag}> ${key} must be a number in user units, got ${describeValue(v)}`);
  const x = Number(m[1]);
  if (!Number.isFinite(x) || Math.abs(x) > 1e7) fail(`<${tag}> ${key} is out of range: ${v}`);
  return x;
}

function shape(
  name: string,
  a: Map<string, string>,
  m: M,
  tol: number,
  out: Point[][],
  budget: { n: number },
): void {
  const count = (n: number) => {
    budget.n += n;
    if (budget.n > SVG_MAX_POINTS) fail(`more than ${SVG_MAX_POINTS} points; simplify the drawing`);
  };
  if (name === 'line') {
    count(2);
    out.push([
      apply(m, attrNum(a, 'x1', name, 0), attrNum(a, 'y1', name, 0)),
      apply(m, attrNum(a, 'x2', name, 0), attrNum(a, 'y2', name, 0)),
    ]);
  } else if (name === 'polyline' || name === 'polygon') {
    const v = numbers(a.get('points') ?? '', `<${name}> points`);
    if (v.length % 2 || v.length < 2) fail(`<${name}> points must be x,y pairs, got ${v.length} numbers`);
    count(v.length / 2 + 1);
    const pts: Point[] = [];
    for (let i = 0; i < v.length; i += 2) pts.push(apply(m, v[i]!, v[i + 1]!));
    if (name === 'polygon') pts.push(pts[0]!);
    out.push(pts);
  } else if (name === 'rect') {
    const x = attrNum(a, 'x', name, 0),
      y = attrNum(a, 'y', name, 0),
      w = attrNum(a, 'width', name),
      h = attrNum(a, 'height', name);
    if (a.has('rx') || a.has('ry')) fail('<rect> with rounded corners (rx, ry) is not supported');
    count(5);
    out.push([
      apply(m, x, y),
      apply(m, x + w, y),
      apply(m, x + w, y + h),
      apply(m, x, y + h),
      apply(m, x, y),
    ]);
  } else if (name === 'circle' || name === 'ellipse') {
    const cx = attrNum(a, 'cx', name, 0),
      cy = attrNum(a, 'cy', name, 0);
    const rx = name === 'circle' ? attrNum(a, 'r', name) : attrNum(a, 'rx', name);
    const ry = name === 'circle' ? rx : attrNum(a, 'ry', name);
    // Chord sagitta r (1 - cos(pi / n)) <= tol, r measured in cm after the transform.
    const rCm = Math.max(rx, ry) * Math.sqrt(Math.abs(m[0] * m[3] - m[1] * m[2]));
    const n = Math.min(
      10000,
      Math.max(8, Math.ceil(Math.PI / Math.acos(Math.max(-1, 1 - tol / Math.max(rCm, 1e-9))))),
    );
    count(n + 1);
    const pts: Point[] = [];
    for (let k = 0; k <= n; k++) {
      const t = (2 * Math.PI * k) / n;
      pts.push(apply(m, cx + rx * Math.cos(t), cy + ry * Math.sin(t)));
    }
    out.push(pts);
  } else {
    parsePath(a.get('d') ?? '', m, tol, out, budget);
  }
}

// ------------------------------------------------------------------------------ placing

/**
 * Scales and moves strokes (any units, y up) uniformly so their bounding box fits the area's
 * width and height (rotated with it) and is centred in it. Keeps the aspect ratio.
 */
export function fitStrokes(strokes: readonly Stroke[], area: WritingArea): Stroke[] {
  const b = boundsOf(strokes);
  if (!b) return [];
  const w = b.maxX - b.minX,
    h = b.maxY - b.minY;
  const k = Math.min(w > 0 ? area.width / w : Infinity, h > 0 ? area.height / h : Infinity);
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
