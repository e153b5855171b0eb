/**
 * SVG transforms: the 2-D affine matrix [a b c d e f] (x' = a x + c y + e, y' = b x + d y + f),
 * its product, and the `transform` attribute (matrix, translate, scale, rotate, skewX, skewY)
 * read by a linear scanner.
 *
 * Finiteness: each argument is bounded (svg-numbers), but products of nested transforms are not
 * (fifty nested scale(1e7) give 1e350 = Infinity), so every product is checked and a matrix with
 * a non-finite entry is refused where it arises; points are checked again after the transform
 * (svg.ts), since a finite matrix can still send a point out of range.
 */
import { describeValue } from '../errors';
import type { Point } from './geometry';
import { scanNumbers } from './svg-numbers';
import { svgFail } from './svg-scan';

export type Matrix = readonly [a: number, b: number, c: number, d: number, e: number, f: number];

export const IDENTITY: Matrix = [1, 0, 0, 1, 0, 0];

/** m n: n applied first, then m. */
export function mul(m: Matrix, n: Matrix): Matrix {
  return [
    m[0] * n[0] + m[2] * n[1],
    m[1] * n[0] + m[3] * n[1],
    m[0] * n[2] + m[2] * n[3],
    m[1] * n[2] + m[3] * n[3],
    m[0] * n[4] + m[2] * n[5] + m[4],
    m[1] * n[4] + m[3] * n[5] + m[5],
  ];
}

export const apply = (m: Matrix, x: number, y: number): Point => [
  m[0] * x + m[2] * y + m[4],
  m[1] * x + m[3] * y + m[5],
];

/** mul(m, n), refused when the product has a non-finite entry (`where` names the element). */
export function compose(m: Matrix, n: Matrix, where: string): Matrix {
  const r = mul(m, n);
  if (!r.every(Number.isFinite))
    svgFail(
      `the transforms of ${where} multiply to a non-finite matrix (nested scales or matrices too large); ` +
        `the drawing must stay within finite coordinates`,
    );
  return r;
}

const NAMES = ['matrix', 'translate', 'scale', 'rotate', 'skewX', 'skewY'] as const;
type Name = (typeof NAMES)[number];
const ARITY: Readonly<Record<Name, readonly number[]>> = {
  matrix: [6],
  translate: [1, 2],
  scale: [1, 2],
  rotate: [1, 3],
  skewX: [1],
  skewY: [1],
};

const rad = (degrees: number) => (degrees * Math.PI) / 180;

function one(name: Name, a: readonly number[]): Matrix {
  switch (name) {
    case 'matrix':
      return [a[0]!, a[1]!, a[2]!, a[3]!, a[4]!, a[5]!];
    case 'translate':
      return [1, 0, 0, 1, a[0]!, a[1] ?? 0];
    case 'scale':
      return [a[0]!, 0, 0, a[1] ?? a[0]!, 0, 0];
    case 'rotate': {
      const c = Math.cos(rad(a[0]!)),
        s = Math.sin(rad(a[0]!));
      const cx = a[1] ?? 0,
        cy = a[2] ?? 0;
      // translate(cx, cy) rotate(angle) translate(-cx, -cy)
      return mul(mul([1, 0, 0, 1, cx, cy], [c, s, -s, c, 0, 0]), [1, 0, 0, 1, -cx, -cy]);
    }
    case 'skewX':
      return [1, 0, Math.tan(rad(a[0]!)), 1, 0, 0];
    case 'skewY':
      return [1, Math.tan(rad(a[0]!)), 0, 1, 0, 0];
  }
}

const isSep = (c: number) => c === 0x20 || c === 0x09 || c === 0x0a || c === 0x0d || c === 0x2c;

/**
 * The matrix of a `transform` attribute: the functions' matrices multiplied left to right.
 * @throws InputError for an unknown function, a wrong argument count, a bad number or a product
 * that is not finite.
 */
export function parseTransform(s: string, where: string): Matrix {
  function bad(): never {
    svgFail(
      `transform ${describeValue(s.slice(0, 40))} of ${where} is not understood (allowed: ${NAMES.join(', ')})`,
    );
  }
  let m = IDENTITY;
  let i = 0;
  for (;;) {
    while (i < s.length && isSep(s.charCodeAt(i))) i++;
    if (i >= s.length) return m;
    const name = NAMES.find((k) => s.startsWith(k, i));
    if (!name) bad();
    i += name.length;
    while (i < s.length && isSep(s.charCodeAt(i)) && s.charCodeAt(i) !== 0x2c) i++;
    if (s.charCodeAt(i) !== 0x28 /* ( */) bad();
    const close = s.indexOf(')', i);
    if (close < 0) bad();
    const args = scanNumbers(s.slice(i + 1, close), `transform ${name}`);
    if (!ARITY[name].includes(args.length))
      svgFail(
        `transform ${name}(${s.slice(i + 1, close)}) of ${where} has ${args.length} values; ` +
          `${name} takes ${ARITY[name].join(' or ')}`,
      );
    m = compose(m, one(name, args), where);
    i = close + 1;
  }
}
