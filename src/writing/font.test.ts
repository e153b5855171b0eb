import { describe, expect, it } from 'vitest';
import { InputError } from '../errors';
import {
  DEFAULT_FONT,
  FONTS,
  HERSHEY_SIMPLEX,
  describeCharset,
  missingChars,
  missingMessage,
  parseFont,
} from './font';
import hersheyFile from './hershey-simplex.json';
import { layoutText } from './layout';
import { DEFAULT_AREA, DEFAULT_STYLE } from './index';

const REQUIRED = '0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ.,-+:/?!()\'"= ';

describe('the single-stroke font', () => {
  it('has every digit, capital and the basic punctuation, and nothing unplanned', () => {
    for (const ch of REQUIRED) expect(DEFAULT_FONT.glyphs.has(ch), `glyph '${ch}'`).toBe(true);
    expect(DEFAULT_FONT.glyphs.size).toBe(REQUIRED.length);
  });

  it('keeps every glyph in its em box: baseline 0, cap height 1, ink inside the advance', () => {
    for (const [ch, g] of DEFAULT_FONT.glyphs) {
      for (const s of g.strokes) {
        expect(s.length).toBeGreaterThan(0);
        for (const [x, y] of s) {
          expect(x, `'${ch}' x`).toBeGreaterThanOrEqual(0);
          expect(x, `'${ch}' x`).toBeLessThan(g.advance);
          expect(y, `'${ch}' y`).toBeGreaterThanOrEqual(-0.2);
          expect(y, `'${ch}' y`).toBeLessThanOrEqual(1.05);
        }
      }
    }
    // Digits and capitals span the full cap height.
    for (const ch of '0123456789ABEHZ') {
      const ys = DEFAULT_FONT.glyphs
        .get(ch)!
        .strokes.flat()
        .map((p) => p[1]);
      expect(Math.min(...ys), ch).toBeCloseTo(0, 2);
      expect(Math.max(...ys), ch).toBeCloseTo(1, 2);
    }
    expect(DEFAULT_FONT.glyphs.get(' ')!.strokes).toHaveLength(0);
  });

  it('names the characters it does not have, with code points and what it has', () => {
    expect(missingChars('Größe 1€ä')).toEqual(['ß', '€']);
    const msg = missingMessage(['ß']);
    expect(msg).toMatch(/^no glyph for 'ß' \(U\+00DF\); the font has 0-9, A-Z, /);
    expect(msg).toContain('lower-case letters are written as capitals');
    expect(msg).toContain('letters with accents');
    expect(() => layoutText('12ß3', DEFAULT_AREA, DEFAULT_STYLE)).toThrow(InputError);
    expect(() => layoutText('12ß3€', DEFAULT_AREA, DEFAULT_STYLE)).toThrow(
      /no glyph for 'ß' \(U\+00DF\), '€' \(U\+20AC\); the font has 0-9, A-Z/,
    );
    expect(describeCharset()).toContain('space');
  });

  it('writes lower-case letters as capitals', () => {
    const a = layoutText('hello', DEFAULT_AREA, DEFAULT_STYLE).strokes.map((s) => s.points);
    const b = layoutText('HELLO', DEFAULT_AREA, DEFAULT_STYLE).strokes.map((s) => s.points);
    expect(a).toEqual(b);
  });

  it('refuses a malformed font file with the glyph named', () => {
    expect(() =>
      parseFont({ name: 'x', capHeight: 1, glyphs: { A: { advance: 0.8, strokes: ['0,0 1,x'] } } }),
    ).toThrow(/glyph 'A': stroke 0/);
    expect(() => parseFont({ name: 'x', capHeight: 1, glyphs: { B: { advance: -1, strokes: [] } } })).toThrow(
      /advance/,
    );
  });
});

/**
 * Advance widths of Simplex Roman, characters 0x20-0x7E in order, in Hershey units (right - left
 * bound of each glyph in futural.jhf, the Hershey distribution's file for this face, as an
 * independent conversion of it lists them; not read from the package ours was taken from).
 */
const HERSHEY_WIDTHS = [
  16, 10, 16, 21, 20, 24, 26, 10, 14, 14, 16, 26, 8, 26, 8, 22, 20, 20, 20, 20, 20, 20, 20, 20, 20, 20, 8, 8,
  24, 26, 24, 18, 27, 18, 21, 21, 21, 19, 18, 21, 22, 8, 16, 21, 17, 24, 22, 22, 21, 22, 21, 20, 16, 22, 18,
  24, 20, 18, 20, 14, 14, 14, 16, 18, 8, 19, 19, 18, 19, 18, 12, 19, 19, 8, 10, 17, 8, 30, 19, 19, 19, 19, 13,
  17, 12, 19, 16, 22, 17, 16, 17, 14, 8, 14, 24,
];
const ASCII = Array.from({ length: 0x7f - 0x20 }, (_, i) => String.fromCharCode(0x20 + i));

describe('the Hershey Simplex font', () => {
  const F = HERSHEY_SIMPLEX;
  const xs = (ch: string) =>
    F.glyphs
      .get(ch)!
      .strokes.flat()
      .map((p) => p[0]);
  const ys = (ch: string) =>
    F.glyphs
      .get(ch)!
      .strokes.flat()
      .map((p) => p[1]);

  it('has a glyph for every printable ASCII character 0x20-0x7E, and nothing else', () => {
    for (const ch of ASCII) expect(F.glyphs.has(ch), `glyph '${ch}'`).toBe(true);
    expect(F.glyphs.size).toBe(95);
    expect(missingChars(ASCII.join(''), F)).toEqual([]);
    for (const ch of ASCII.slice(1)) expect(F.glyphs.get(ch)!.strokes.length, ch).toBeGreaterThan(0);
    expect(F.glyphs.get(' ')!.strokes).toHaveLength(0);
    expect(FONTS.hershey).toBe(F);
    expect(FONTS.arm3r).toBe(DEFAULT_FONT);
  });

  it("spaces letters by Hershey's left and right bounds, scaled to the cap height (21 units)", () => {
    ASCII.forEach((ch, i) => {
      const g = F.glyphs.get(ch)!;
      expect(g.advance * 21, `advance of '${ch}'`).toBeCloseTo(HERSHEY_WIDTHS[i]!, 9);
      // The ink lies between the bounds: left bound at the pen origin, right bound at the advance.
      if (g.strokes.length) {
        expect(Math.min(...xs(ch)), ch).toBeGreaterThanOrEqual(0);
        expect(Math.max(...xs(ch)), ch).toBeLessThanOrEqual(g.advance + 1e-12);
      }
    });
    // Neighbouring letters and digits never touch: at least 2 Hershey units (0.95 mm at 1 cm) of
    // paper between one's ink and the next's.
    const alnum = ASCII.filter((c) => /[0-9A-Za-z]/.test(c));
    let minGap = Infinity;
    for (const a of alnum)
      for (const b of alnum)
        minGap = Math.min(minGap, F.glyphs.get(a)!.advance - Math.max(...xs(a)) + Math.min(...xs(b)));
    expect(minGap * 21).toBeCloseTo(2, 9);
  });

  it('keeps the baseline at 0 and the cap height at 1, with x-height and descenders as drawn', () => {
    for (const ch of '0123456789BEHZbdhkl') expect(Math.max(...ys(ch)), ch).toBeCloseTo(1, 9);
    for (const ch of '0123456789ABEHZabcdehkmnorsuvwxz') expect(Math.min(...ys(ch)), ch).toBeCloseTo(0, 9);
    for (const ch of 'acemnorsuvwxz') expect(Math.max(...ys(ch)) * 21, ch).toBeCloseTo(14, 9);
    for (const ch of 'gpqy') expect(Math.min(...ys(ch)) * 21, ch).toBeCloseTo(-7, 9);
    for (const ch of ASCII) for (const y of ys(ch)) expect(Math.abs(y), ch).toBeLessThan(1.6);
  });

  it('writes lower case as lower case, and says what it has when a character is missing', () => {
    const lower = layoutText('hello', DEFAULT_AREA, DEFAULT_STYLE, F).strokes.map((s) => s.points);
    const upper = layoutText('HELLO', DEFAULT_AREA, DEFAULT_STYLE, F).strokes.map((s) => s.points);
    expect(lower).not.toEqual(upper);
    expect(lower).toHaveLength(6); // h 2, e 1, l 1, l 1, o 1
    expect(describeCharset(F)).toMatch(
      /^every printable ASCII character \(space to ~\), and letters with accents/,
    );
    expect(() => layoutText('Größe €', DEFAULT_AREA, DEFAULT_STYLE, F)).toThrow(
      /^no glyph for 'ß' \(U\+00DF\), '€' \(U\+20AC\); the font has every printable ASCII character \(space to ~\)/,
    );
  });

  it('reads its provenance from the data file: Hershey, public domain', () => {
    expect(hersheyFile.source).toMatch(/Hershey Simplex Roman .* hersheytext 2\.0\.0/);
    expect(hersheyFile.license).toMatch(/public domain .* Dr\. A\. V\. Hershey/);
  });
});

describe('parseFont with file units', () => {
  it('divides coordinates and advances by unitsPerEm, and refuses a bad one', () => {
    const f = parseFont({
      name: 'u',
      unitsPerEm: 20,
      capHeight: 1,
      glyphs: { I: { advance: 8, strokes: ['4,0 4,20'] } },
    });
    expect(f.glyphs.get('I')!.advance).toBe(0.4);
    expect(f.glyphs.get('I')!.strokes[0]).toEqual([
      [0.2, 0],
      [0.2, 1],
    ]);
    expect(() => parseFont({ name: 'u', unitsPerEm: 0, capHeight: 1, glyphs: {} })).toThrow(
      /unitsPerEm must be a number from 1 to 10000, got 0/,
    );
  });
});

describe('missing characters: found in one pass, a few named', () => {
  it('names at most five missing characters and counts the rest', () => {
    // 150 distinct CJK characters: none is in either font.
    const text = Array.from({ length: 150 }, (_, i) => String.fromCodePoint(0x4e00 + i)).join('');
    for (const font of [DEFAULT_FONT, HERSHEY_SIMPLEX]) {
      const missing = missingChars(text, font);
      expect(missing).toHaveLength(150);
      expect(new Set(missing).size).toBe(150);
      const msg = missingMessage(missing, font);
      expect(msg).toMatch(/^no glyph for '一' \(U\+4E00\), '丁' \(U\+4E01\), .* and 145 more; the font has /);
      expect(msg.match(/U\+/g)).toHaveLength(5);
      expect(msg.length).toBeLessThan(300);
    }
  });

  it('a text of many repeats of a few missing characters names each once', () => {
    expect(missingChars('€ß'.repeat(100))).toEqual(['€', 'ß']);
  });
});
