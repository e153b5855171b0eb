/**
 * Arm3R's single-stroke font: digits, capital letters and basic punctuation drawn as pen
 * polylines, designed for this project (font.json; not derived from any other font's data).
 *
 * Em box: the baseline is y = 0 and the cap height is y = 1; x runs from the glyph's left edge
 * (ink starts at x = 0). `advance` is how far the pen origin moves to the next glyph and includes
 * the space between letters (0.22 em). Commas and the tail of Q go below the baseline.
 *
 * Each stroke in the file is a string "x,y x,y ..." (em units, 3 decimals); round parts are
 * polygons with a vertex every 15 degrees of the arc. A stroke of one point is a dot.
 *
 * Lower-case letters are written as their capitals (the font has no lower case).
 *
 * The second font, HERSHEY_SIMPLEX (hershey-simplex.json), is Dr. A. V. Hershey's Simplex Roman
 * (U.S. National Bureau of Standards, 1967; public domain), the single-stroke face pen plotters
 * use, with every printable ASCII character 0x20-0x7E, lower case included. Its file keeps integer
 * Hershey units (unitsPerEm 21: the cap height), the left bound of each glyph at x = 0 and the
 * advance from the Hershey left and right bounds, so letters sit as Hershey spaced them; where it
 * came from and how it was converted is in the file itself and in scripts/hershey-font.mjs.
 */
import fontData from './font.json';
import hersheyData from './hershey-simplex.json';
import { InputError } from '../errors';
import type { Point } from './geometry';

export interface Glyph {
  /** Pen origin step to the next glyph, em. */
  readonly advance: number;
  /** Polylines in em units, baseline y = 0, cap height 1. */
  readonly strokes: readonly (readonly Point[])[];
}

export interface Font {
  readonly name: string;
  readonly capHeight: number;
  readonly glyphs: ReadonlyMap<string, Glyph>;
}

interface FontFile {
  name: string;
  capHeight: number;
  /** File units per em (default 1): coordinates and advances are divided by it. */
  unitsPerEm?: number;
  glyphs: Record<string, { advance: number; strokes: string[] }>;
}

/**
 * Parses and checks a font file (the format of font.json; coordinates and advances in em, or in
 * units of 1/unitsPerEm em). Returns em units. @throws InputError naming the glyph.
 */
export function parseFont(file: unknown): Font {
  const f = file as FontFile;
  if (!f || typeof f !== 'object' || typeof f.glyphs !== 'object' || f.glyphs === null)
    throw new InputError('a font must be {name, capHeight, glyphs: {char: {advance, strokes}}}', 'font');
  const units = f.unitsPerEm ?? 1;
  if (!(typeof units === 'number' && units >= 1 && units <= 10000))
    throw new InputError(`font unitsPerEm must be a number from 1 to 10000, got ${units}`, 'font');
  const glyphs = new Map<string, Glyph>();
  for (const [ch, g] of Object.entries(f.glyphs)) {
    const where = `font glyph '${ch}'`;
    if ([...ch].length !== 1) throw new InputError(`${where}: a glyph key must be one character`, 'font');
    const advance = typeof g.advance === 'number' ? g.advance / units : NaN;
    if (!(advance > 0 && advance < 10))
      throw new InputError(`${where}: advance must be a number of em in (0, 10), got ${g.advance}`, 'font');
    if (!Array.isArray(g.strokes))
      throw new InputError(`${where}: strokes must be a list of "x,y x,y" strings`, 'font');
    const strokes = g.strokes.map((s, si) => {
      const pts = String(s)
        .trim()
        .split(/\s+/)
        .map((pair) => pair.split(',').map((v) => Number(v) / units));
      for (const p of pts) {
        if (p.length !== 2 || !p.every((v) => Number.isFinite(v) && Math.abs(v) <= 10))
          throw new InputError(
            `${where}: stroke ${si} has a point that is not "x,y" in em: ${s.slice(0, 40)}`,
            'font',
          );
      }
      return Object.freeze(pts.map(([x, y]) => Object.freeze([x!, y!] as const))) as readonly Point[];
    });
    glyphs.set(ch, Object.freeze({ advance, strokes: Object.freeze(strokes) }));
  }
  return Object.freeze({ name: String(f.name), capHeight: Number(f.capHeight) || 1, glyphs });
}

/** The built-in font (font.json): capitals, digits and basic punctuation. */
export const DEFAULT_FONT: Font = parseFont(fontData);

/** Hershey Simplex Roman (hershey-simplex.json): all printable ASCII, lower case included. */
export const HERSHEY_SIMPLEX: Font = parseFont(hersheyData);

/** The fonts the Writing panel offers, by id; `arm3r` is the default. */
export const FONTS = Object.freeze({ arm3r: DEFAULT_FONT, hershey: HERSHEY_SIMPLEX });
export type FontId = keyof typeof FONTS;

function codePoint(ch: string): string {
  return 'U+' + ch.codePointAt(0)!.toString(16).toUpperCase().padStart(4, '0');
}

/**
 * "0-9, A-Z, . , - + ..." : what the font has, in ranges, for messages; "every printable ASCII
 * character (space to ~)" for a font that has them all.
 */
export function describeCharset(font: Font = DEFAULT_FONT): string {
  const chars = [...font.glyphs.keys()];
  const parts: string[] = [];
  const has = (a: string, b: string) => {
    for (let c = a.charCodeAt(0); c <= b.charCodeAt(0); c++)
      if (!font.glyphs.has(String.fromCharCode(c))) return false;
    return true;
  };
  if (has(' ', '~')) return 'every printable ASCII character (space to ~)';
  const ranged = new Set<string>();
  for (const [a, b] of [
    ['0', '9'],
    ['A', 'Z'],
    ['a', 'z'],
  ] as const) {
    if (has(a, b)) {
      parts.push(`${a}-${b}`);
      for (let c = a.charCodeAt(0); c <= b.charCodeAt(0); c++) ranged.add(String.fromCharCode(c));
    }
  }
  const rest = chars.filter((c) => !ranged.has(c) && c !== ' ');
  if (rest.length) parts.push(rest.join(' '));
  if (font.glyphs.has(' ')) parts.push('space');
  const capitalsOnly = has('A', 'Z') && !has('a', 'z');
  return parts.join(', ') + (capitalsOnly ? ' (lower-case letters are written as capitals)' : '');
}

/** How a character is looked up: itself, else its capital (a-z -> A-Z), else missing. */
export function glyphFor(font: Font, ch: string): Glyph | undefined {
  return font.glyphs.get(ch) ?? font.glyphs.get(ch.toUpperCase());
}

/**
 * Every character of `text` the font cannot write (newlines allowed), each once, in order of first
 * appearance.
 */
export function missingChars(text: string, font: Font = DEFAULT_FONT): string[] {
  const out: string[] = [];
  for (const ch of text) {
    if (ch === '\n' || ch === '\r') continue;
    if (!glyphFor(font, ch) && !out.includes(ch)) out.push(ch);
  }
  return out;
}

/** "no glyph for 'ä' (U+00E4); the font has 0-9, A-Z, ..." */
export function missingMessage(missing: readonly string[], font: Font = DEFAULT_FONT): string {
  const list = missing.map((c) => `'${c === "'" ? "\\'" : c}' (${codePoint(c)})`);
  return `no glyph for ${list.join(', ')}; the font has ${describeCharset(font)}`;
}
