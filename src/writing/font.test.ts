import { describe, expect, it } from 'vitest';
import { InputError } from '../errors';
import { DEFAULT_FONT, describeCharset, missingChars, missingMessage, parseFont } from './font';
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
    expect(missingChars('Größe 1ä')).toEqual(['ö', 'ß', 'ä']);
    const msg = missingMessage(['ä']);
    expect(msg).toMatch(/^no glyph for 'ä' \(U\+00E4\); the font has 0-9, A-Z, /);
    expect(msg).toContain('lower-case letters are written as capitals');
    expect(() => layoutText('12ä3', DEFAULT_AREA, DEFAULT_STYLE)).toThrow(InputError);
    expect(() => layoutText('12ä3€', DEFAULT_AREA, DEFAULT_STYLE)).toThrow(
      /no glyph for 'ä' \(U\+00E4\), '€' \(U\+20AC\); the font has 0-9, A-Z/,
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
