/**
 * Layout: text into pen strokes placed in a writing area of the arm's plane.
 *
 * The writing area is a rectangle centred at (x, y) cm, its width along the baseline direction
 * `angle` (rad, 0 = along +x; the text reads along that direction, glyphs' "up" is angle + 90 deg).
 * The text block (lines of glyphs at `charHeight` cm cap height) is centred in the area.
 */
import { InputError, describeValue } from '../errors';
import {
  DEFAULT_FONT,
  characters,
  glyphFor,
  missingChars,
  missingMessage,
  type Font,
  type Glyph,
} from './font';
import { textTooLong } from './limits';
import type { Point, Stroke } from './geometry';

export interface WritingArea {
  /** Centre of the area, cm. */
  readonly x: number;
  readonly y: number;
  /** Direction of the baseline, rad (0: text along +x). */
  readonly angle: number;
  /** Size of the area along and across the baseline, cm. */
  readonly width: number;
  readonly height: number;
}

export interface TextStyle {
  /** Cap height of the letters, cm. */
  readonly charHeight: number;
  /** Extra space between letters, em (added to each glyph's advance; default 0, may be negative down to -0.2). */
  readonly letterSpacing?: number;
  /** Baseline to baseline, em (default 1.5). */
  readonly lineSpacing?: number;
}

export interface TextLayout {
  readonly strokes: Stroke[];
  /** The four corners of the area (cm), counter-clockwise from the lower left, for the view. */
  readonly areaCorners: Point[];
  /** The text block's size in cm along and across the baseline. */
  readonly blockWidth: number;
  readonly blockHeight: number;
  /** True when the text block is larger than the area (the strokes then overflow it). */
  readonly overflows: boolean;
}

function need(v: unknown, field: string, what: string, ok: (n: number) => boolean): number {
  if (typeof v !== 'number' || !Number.isFinite(v) || !ok(v))
    throw new InputError(`${field} must be ${what}, got ${describeValue(v)}`, field);
  return v;
}

/** Checks a writing area. @throws InputError naming the field and what is allowed. */
export function checkArea(area: WritingArea): WritingArea {
  if (area == null || typeof area !== 'object')
    throw new InputError(
      `the writing area must be {x, y, angle, width, height}, got ${describeValue(area)}`,
      'area',
    );
  need(area.x, 'area.x', 'a finite position in cm', () => true);
  need(area.y, 'area.y', 'a finite position in cm', () => true);
  need(area.angle, 'area.angle', 'a finite angle in radians', () => true);
  need(area.width, 'area.width', 'a width in cm from 0.1 to 100', (n) => n >= 0.1 && n <= 100);
  need(area.height, 'area.height', 'a height in cm from 0.1 to 100', (n) => n >= 0.1 && n <= 100);
  return area;
}

function checkStyle(style: TextStyle): Required<TextStyle> {
  if (style == null || typeof style !== 'object')
    throw new InputError(`the text style must be {charHeight, letterSpacing?, lineSpacing?}`, 'style');
  return {
    charHeight: need(
      style.charHeight,
      'charHeight',
      'a letter height in cm from 0.1 to 20',
      (n) => n >= 0.1 && n <= 20,
    ),
    letterSpacing: need(
      style.letterSpacing ?? 0,
      'letterSpacing',
      'an extra letter spacing in em from -0.2 to 5',
      (n) => n >= -0.2 && n <= 5,
    ),
    lineSpacing: need(
      style.lineSpacing ?? 1.5,
      'lineSpacing',
      'a line spacing in em from 1 to 5',
      (n) => n >= 1 && n <= 5,
    ),
  };
}

/**
 * Where a line's ink starts and ends, in em from the first glyph's pen origin: from the first
 * glyph's leftmost ink to the last glyph's rightmost ink (a glyph without ink, a space, counts
 * from its origin to its advance). Glyphs may have side bearings (the Hershey font's left bound is
 * left of its ink), so the line is centred on what is drawn, not on the pen origins.
 */
function lineExtentEm(
  chars: readonly string[],
  font: Font,
  letterSpacing: number,
): { start: number; end: number } {
  if (chars.length === 0) return { start: 0, end: 0 };
  let u = 0;
  for (let i = 0; i < chars.length - 1; i++) u += glyphFor(font, chars[i]!)!.advance + letterSpacing;
  const first = inkRange(glyphFor(font, chars[0]!)!);
  const last = inkRange(glyphFor(font, chars.at(-1)!)!);
  return { start: first.min, end: Math.max(first.min, u + last.max) };
}

function inkRange(g: Glyph): { min: number; max: number } {
  let min = Infinity,
    max = -Infinity;
  for (const s of g.strokes)
    for (const p of s) {
      min = Math.min(min, p[0]);
      max = Math.max(max, p[0]);
    }
  return min === Infinity ? { min: 0, max: g.advance } : { min, max };
}

/**
 * Lays `text` out in the area: lines split at '\n', each line centred, the block centred in the
 * area (cap height to cap height of the top and bottom lines). Spaces advance without ink.
 * Lower-case letters are written as capitals in a font without them (the default font); a letter
 * with accents is one character (font.ts `characters`), composed from its base letter and marks.
 * The text is refused by its length before anything else is looked at (WRITING_MAX_TEXT_CHARS).
 * @throws InputError: a text over the cap, the characters the font does not have (a few named),
 * or a bad area / style.
 */
export function layoutText(
  text: string,
  area: WritingArea,
  style: TextStyle,
  font: Font = DEFAULT_FONT,
): TextLayout {
  if (typeof text !== 'string')
    throw new InputError(`text must be a string, got ${describeValue(text)}`, 'text');
  const tooLong = textTooLong(text);
  if (tooLong) throw new InputError(tooLong, 'text');
  checkArea(area);
  const st = checkStyle(style);
  const missing = missingChars(text, font);
  if (missing.length) throw new InputError(missingMessage(missing, font), 'text');
  const h = st.charHeight / font.capHeight;
  const lines = text
    .replace(/\r\n?/g, '\n')
    .split('\n')
    .map((l) => characters(l));
  const extents = lines.map((l) => lineExtentEm(l, font, st.letterSpacing));
  const widths = extents.map((e) => (e.end - e.start) * h);
  // A loop, not Math.max(...widths): spreading one argument per line overflows the stack for a
  // long list (the cap keeps lines few, but the measure should not depend on it).
  let blockWidth = 0;
  for (const w of widths) if (w > blockWidth) blockWidth = w;
  const blockHeight = st.charHeight + (lines.length - 1) * st.lineSpacing * h;
  const c = Math.cos(area.angle),
    s = Math.sin(area.angle);
  // Local frame: u along the baseline, v up; origin at the area centre.
  const place = (u: number, v: number): Point => [area.x + u * c - v * s, area.y + u * s + v * c];
  const strokes: Stroke[] = [];
  let index = 0;
  lines.forEach((line, li) => {
    const baseV = blockHeight / 2 - st.charHeight - li * st.lineSpacing * h;
    let u = -widths[li]! / 2 - extents[li]!.start * h;
    for (const ch of line) {
      const g = glyphFor(font, ch)!;
      const shown = ch.normalize('NFC');
      for (const poly of g.strokes) {
        strokes.push({
          points: poly.map(([gx, gy]) => place(u + gx * h, baseV + gy * h)),
          char: { index, text: shown },
        });
      }
      u += (g.advance + st.letterSpacing) * h;
      index++;
    }
    index++; // the newline
  });
  const hw = area.width / 2,
    hh = area.height / 2;
  return {
    strokes,
    areaCorners: [place(-hw, -hh), place(hw, -hh), place(hw, hh), place(-hw, hh)],
    blockWidth,
    blockHeight,
    overflows: blockWidth > area.width + 1e-9 || blockHeight > area.height + 1e-9,
  };
}
