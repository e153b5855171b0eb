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
 */
import fontData from './font.json';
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
  glyphs: Record<string, { advance: number; strokes: string[] }>;
}

/** Parses and checks a font file (the format of font.json). @throws InputError naming the glyph. */
export function parseFont(file: unknown): Font {
  const f = file as FontFile;
  if (!f || typeof f !== 'object' || typeof f.glyphs !== 'object' || f.glyphs === null)
    throw new InputError('a font must be {name, capHeight, glyphs: {char: {advance, strokes}}}', 'font');
  const glyphs = new Map<string, Glyph>();
  for (const [ch, g] of Object.entries(f.glyphs)) {
    const where = `font glyph '${ch}'`;
    if ([...ch].length !== 1) throw new InputError(`${where}: a glyph key must be one character`, 'font');
    if (!(typeof g.advance === 'number' && g.advance > 0 && g.advance < 10))
      throw new InputError(`${where}: advance must be a number of em in (0, 10), got ${g.advance}`, 'font');
    if (!Array.isArray(g.strokes))
      throw new InputError(`${where}: strokes must be a list of "x,y x,y" strings`, 'font');
    const strokes = g.strokes.map((s, si) => {
      const pts = String(s)
        .trim()
        .split(/\s+/)
        .map((pair) => pair.split(',').map(Number));
      for (const p of pts) {
        if (p.length !== 2 || !p.every((v) => Number.isFinite(v) && Math.abs(v) <= 10))
          throw new InputError(
            `${where}: stroke ${si} has a point that is not "x,y" in em: ${s.slice(0, 40)}`,
            'font',
          );
      }
      return Object.freeze(pts.map(([x, y]) => Object.freeze([x!, y!] as const))) as readonly Point[];
    });
    glyphs.set(ch, Object.freeze({ advance: g.advance, strokes: Object.freeze(strokes) }));
  }
  return Object.freeze({ name: String(f.name), capHeight: Number(f.capHeight) || 1, glyphs });
}

/** The built-in font (font.json). */
export const DEFAULT_FONT: Font = parseFont(fontData);

function codePoint(ch: string): string {
  return 'U+' + ch.codePointAt(0)!.toString(16).toUpperCase().padStart(4, '0');
}

/** "0-9, A-Z, . , - + ..." : what the font has, in ranges, for messages. */
export function describeCharset(font: Font = DEFAULT_FONT): string {
  const chars = [...font.glyphs.keys()];
  const parts: string[] = [];
  const has = (a: string, b: string) => {
    for (let c = a.charCodeAt(0); c <= b.charCodeAt(0); c++)
      if (!font.glyphs.has(String.fromCharCode(c))) return false;
    return true;
  };
  const ranged = new Set<string>();
  for (const [a, b] of [
    ['0', '9'],
    ['A', 'Z'],
  ] as const) {
    if (has(a, b)) {
      parts.push(`${a}-${b}`);
      for (let c = a.charCodeAt(0); c <= b.charCodeAt(0); c++) ranged.add(String.fromCharCode(c));
    }
  }
  const rest = chars.filter((c) => !ranged.has(c) && c !== ' ');
  if (rest.length) parts.push(rest.join(' '));
  if (font.glyphs.has(' ')) parts.push('space');
  return parts.join(', ') + (has('A', 'Z') ? ' (lower-case letters are written as capitals)' : '');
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
