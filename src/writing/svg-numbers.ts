/**
 * Numbers in SVG attributes (points, viewBox, transform arguments, lengths), read by a linear
 * scanner with the SVG number grammar and bounded in size and magnitude:
 *
 *     number   ::= sign? (digits ("." digits?)? | "." digits) exponent?
 *     exponent ::= ("e" | "E") sign? digits
 *
 * A number is at most {@link SVG_MAX_NUMBER_CHARS} characters (a double has 17 significant
 * digits; longer numbers are padding, or an attempt to make Number() overflow) and at most
 * {@link SVG_MAX_ABS} in magnitude, so nothing non-finite can come out of a parsed attribute.
 */
import { describeValue } from '../errors';
import { svgFail } from './svg-scan';

/** Largest magnitude of a number in an attribute or in path data, user units. */
export const SVG_MAX_ABS = 1e7;
/** Longest number, characters. */
export const SVG_MAX_NUMBER_CHARS = 40;

const isDigit = (c: number) => c >= 0x30 && c <= 0x39;
const isSign = (c: number) => c === 0x2b || c === 0x2d;

/**
 * The index just after the number that starts at `i` in `s`, or -1 when no number starts there.
 * Greedy, as the SVG grammar reads "1.5.5" as 1.5 then .5 and "1-2" as 1 then -2.
 */
export function numberEnd(s: string, i: number): number {
  let p = i;
  if (isSign(s.charCodeAt(p))) p++;
  let digits = 0;
  while (isDigit(s.charCodeAt(p))) {
    p++;
    digits++;
  }
  if (s.charCodeAt(p) === 0x2e /* . */) {
    let frac = 0;
    while (isDigit(s.charCodeAt(p + 1 + frac))) frac++;
    if (digits > 0 || frac > 0) {
      p += 1 + frac;
      digits += frac;
    }
  }
  if (digits === 0) return -1;
  const e = s.charCodeAt(p);
  if (e === 0x65 || e === 0x45) {
    let q = p + 1;
    if (isSign(s.charCodeAt(q))) q++;
    if (isDigit(s.charCodeAt(q))) {
      while (isDigit(s.charCodeAt(q))) q++;
      p = q;
    }
  }
  return p;
}

const isSep = (c: number) => c === 0x20 || c === 0x09 || c === 0x0a || c === 0x0d || c === 0x2c;

/** Parses one number token s[from, to): finite, within SVG_MAX_ABS, at most SVG_MAX_NUMBER_CHARS long. */
export function boundedNumber(s: string, from: number, to: number, what: string): number {
  if (to - from > SVG_MAX_NUMBER_CHARS)
    svgFail(`${what} has a number longer than ${SVG_MAX_NUMBER_CHARS} characters`);
  const v = Number(s.slice(from, to));
  if (!(Math.abs(v) <= SVG_MAX_ABS))
    svgFail(`${what} has a number out of range (|v| <= ${SVG_MAX_ABS}): ${s.slice(from, to)}`);
  return v;
}

/**
 * The numbers of a list separated by white space and/or commas ("0,0 10,5", "0 0 100 50"),
 * each bounded as above, at most `maxCount` of them (counted as they are read, so a refusal costs
 * no more than the cap). @throws InputError naming `what` when anything else is found.
 */
export function scanNumbers(
  s: string,
  what: string,
  maxCount = Infinity,
  limitText = `at most ${maxCount} are allowed here`,
): number[] {
  const out: number[] = [];
  let i = 0;
  const n = s.length;
  while (i < n) {
    const c = s.charCodeAt(i);
    if (isSep(c)) {
      i++;
      continue;
    }
    const end = numberEnd(s, i);
    if (end < 0) svgFail(`${what} has something that is not a number: ${describeValue(s.slice(i, i + 20))}`);
    out.push(boundedNumber(s, i, end, what));
    if (out.length > maxCount) svgFail(`${what} has more than ${maxCount} numbers; ${limitText}`);
    i = end;
  }
  return out;
}

/** The single number of an attribute, with an optional unit suffix from `units`; null if it is not one. */
export function numberWithUnit(s: string, units: readonly string[]): { value: number; unit: string } | null {
  let a = 0,
    b = s.length;
  while (a < b && isSep(s.charCodeAt(a)) && s.charCodeAt(a) !== 0x2c) a++;
  while (b > a && isSep(s.charCodeAt(b - 1)) && s.charCodeAt(b - 1) !== 0x2c) b--;
  const end = numberEnd(s, a);
  if (end < 0) return null;
  let e = end;
  while (e < b && isSep(s.charCodeAt(e)) && s.charCodeAt(e) !== 0x2c) e++;
  const unit = s.slice(e, b);
  if (!units.includes(unit) || end - a > SVG_MAX_NUMBER_CHARS) return null;
  return { value: Number(s.slice(a, end)), unit };
}
