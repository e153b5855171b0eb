import { describe, expect, it } from 'vitest';
import { DEFAULT_FONT, FONTS, HERSHEY_SIMPLEX, glyphFor, missingChars, type Font, type Glyph } from './font';
import { boundsOf } from './geometry';
import { layoutText } from './layout';
import { DEFAULT_AREA, DEFAULT_STYLE } from './defaults';

const NAMES = ['Müller', 'José', 'Peña', 'Zoë', 'Ångström', 'François'];
/** Every mark asked for (acute, grave, circumflex, diaeresis, tilde, ring, cedilla, caron), on capitals and lower case. */
const ACCENTED = 'ÁÀÂÄÃÅÇČáàâäãåçčÉÈÊËĚéèêëěÍÌÎÏíìîïÑñÓÒÔÖÕóòôöõÚÙÛÜůúùûüÝýÿŠšŽžŘřĆćŃńŚśŹźŻżŐőŰűĀāĂăĄąȘșȚț';

/** The glyph's box: ink from its pen origin to its advance, from below the descenders to above an accent on a capital. */
function expectInBox(g: Glyph, what: string, font: Font): void {
  expect(g.strokes.length, what).toBeGreaterThan(0);
  for (const s of g.strokes)
    for (const [x, y] of s) {
      expect(x, `${what} x`).toBeGreaterThanOrEqual(0);
      expect(x, `${what} x`).toBeLessThanOrEqual(g.advance);
      expect(y, `${what} y`).toBeGreaterThanOrEqual(-0.4 * font.capHeight);
      expect(y, `${what} y`).toBeLessThanOrEqual(1.4 * font.capHeight);
    }
}

describe('accented letters are composed from the base letter and a mark', () => {
  for (const [id, font] of Object.entries(FONTS)) {
    it(`${id}: the names lay out, each accented letter with its base's strokes and a mark, in the glyph box`, () => {
      for (const name of NAMES) {
        expect(missingChars(name, font), name).toEqual([]);
        const L = layoutText(name, DEFAULT_AREA, DEFAULT_STYLE, font);
        expect(L.strokes.length, name).toBeGreaterThan(name.length - 1);
        // Every character, accented ones included, is one character of the layout.
        expect(new Set(L.strokes.map((s) => s.char!.index)).size, name).toBe([...name].length);
      }
      for (const ch of ACCENTED) {
        const g = glyphFor(font, ch);
        expect(g, `${id} '${ch}'`).toBeDefined();
        expectInBox(g!, `${id} '${ch}'`, font);
        const base = glyphFor(font, ch.normalize('NFD')[0]!)!;
        expect(g!.advance, ch).toBe(base.advance);
        expect(g!.strokes.length, ch).toBeGreaterThanOrEqual(base.strokes.length);
      }
    });
  }

  it('puts marks above the letter (below for a cedilla), centred on its ink', () => {
    for (const font of [DEFAULT_FONT, HERSHEY_SIMPLEX]) {
      const top = (ch: string) => boundsOf(glyphFor(font, ch)!.strokes.map((points) => ({ points })))!;
      for (const [plain, marked] of [
        ['E', 'É'],
        ['U', 'Ü'],
        ['A', 'Å'],
        ['N', 'Ñ'],
        ['S', 'Š'],
        ['o', 'ö'],
      ] as const) {
        const a = top(plain),
          b = top(marked);
        expect(b.maxY, marked).toBeGreaterThan(a.maxY + 0.05);
        expect(b.minY, marked).toBeCloseTo(a.minY, 9);
      }
      const c = top('C'),
        cc = top('Ç');
      expect(cc.minY).toBeLessThan(c.minY - 0.05);
      expect(cc.maxY).toBeCloseTo(c.maxY, 9);
    }
  });

  it('the same letter typed decomposed (e + U+0301) is written as the precomposed one', () => {
    for (const font of [DEFAULT_FONT, HERSHEY_SIMPLEX]) {
      const a = layoutText('José', DEFAULT_AREA, DEFAULT_STYLE, font);
      const b = layoutText('Jose\u0301', DEFAULT_AREA, DEFAULT_STYLE, font);
      expect(b.strokes.map((s) => s.points)).toEqual(a.strokes.map((s) => s.points));
      expect(b.strokes.at(-1)!.char).toEqual({ index: 3, text: 'é' });
    }
  });

  it('the Hershey i and j lose their dot under an accent', () => {
    const i = glyphFor(HERSHEY_SIMPLEX, 'i')!;
    const ii = glyphFor(HERSHEY_SIMPLEX, 'í')!;
    expect(ii.strokes).toHaveLength(i.strokes.length); // stem + acute, not stem + dot + acute
  });

  it('still refuses what cannot be composed: a mark we do not draw, a mark alone, too many marks', () => {
    expect(missingChars('a\u20dd')).toEqual(['a\u20dd']); // combining enclosing circle: not a Latin accent
    expect(missingChars('\u0301')).toEqual(['\u0301']);
    expect(missingChars('e\u0301\u0301\u0301')).toEqual(['e\u0301\u0301\u0301']);
    expect(missingChars('€ß', HERSHEY_SIMPLEX)).toEqual(['€', 'ß']);
  });
});
