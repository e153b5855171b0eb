import { describe, expect, it } from 'vitest';
import { boundsOf } from './geometry';
import { HERSHEY_SIMPLEX } from './font';
import { layoutText } from './layout';
import { WRITING_MAX_TEXT_CHARS } from './limits';
import { InputError } from '../errors';

const area = { x: 2, y: 15, angle: 0, width: 20, height: 5 };

describe('layoutText', () => {
  it('centres the text block in the area at the letter height asked for', () => {
    const L = layoutText('0123456789', area, { charHeight: 2 });
    const b = boundsOf(L.strokes)!;
    expect(b.maxY - b.minY).toBeCloseTo(2, 6);
    expect((b.minX + b.maxX) / 2).toBeCloseTo(2, 2);
    expect((b.minY + b.maxY) / 2).toBeCloseTo(15, 6);
    expect(L.overflows).toBe(false);
    expect(L.strokes.every((s) => s.char && '0123456789'.includes(s.char.text))).toBe(true);
  });

  it('centres on the ink, not the pen origins, for a font with side bearings (Hershey)', () => {
    const L = layoutText('Hello, world! 42', area, { charHeight: 1 }, HERSHEY_SIMPLEX);
    const b = boundsOf(L.strokes)!;
    expect((b.minX + b.maxX) / 2).toBeCloseTo(2, 9);
    expect(b.maxX - b.minX).toBeCloseTo(L.blockWidth, 9);
    // Cap height 1 cm: 'H', 'l', 'd' span the baseline to the cap line, nothing here goes below it
    // (Simplex's comma ends on the baseline), and that line is centred in the area.
    expect(b.maxY - b.minY).toBeCloseTo(1, 9);
    expect((b.minY + b.maxY) / 2).toBeCloseTo(15, 9);
  });

  it('rotates with the area angle about its centre', () => {
    const a = layoutText('17', area, { charHeight: 1 }).strokes;
    const r = layoutText('17', { ...area, angle: Math.PI / 2 }, { charHeight: 1 }).strokes;
    a.forEach((s, i) =>
      s.points.forEach(([x, y], k) => {
        const [rx, ry] = r[i]!.points[k]!;
        expect(rx).toBeCloseTo(2 - (y - 15), 9);
        expect(ry).toBeCloseTo(15 + (x - 2), 9);
      }),
    );
  });

  it('spaces letters and lines as asked and flags a block bigger than the area', () => {
    const w0 = layoutText('88', area, { charHeight: 1 }).blockWidth;
    const w1 = layoutText('88', area, { charHeight: 1, letterSpacing: 0.5 }).blockWidth;
    expect(w1 - w0).toBeCloseTo(0.5, 9);
    const two = layoutText('1\n2', area, { charHeight: 1, lineSpacing: 2 });
    expect(two.blockHeight).toBeCloseTo(3, 9);
    expect(layoutText('0123456789', { ...area, width: 5 }, { charHeight: 2 }).overflows).toBe(true);
  });

  it('refuses bad input with the field and what is allowed', () => {
    expect(() => layoutText('1', area, { charHeight: NaN })).toThrow(
      /charHeight must be a letter height in cm from 0.1 to 20, got NaN/,
    );
    expect(() => layoutText('1', { ...area, width: -1 }, { charHeight: 1 })).toThrow(/area.width/);
    expect(() => layoutText('1', { ...area, x: Infinity }, { charHeight: 1 })).toThrow(
      /area.x must be a finite position in cm/,
    );
  });
});

describe('the text is capped before layout (WRITING_MAX_TEXT_CHARS)', () => {
  it('lays out the largest text accepted and refuses one character more, naming the field and the cap', () => {
    expect(WRITING_MAX_TEXT_CHARS).toBe(200);
    const most = '1'.repeat(WRITING_MAX_TEXT_CHARS);
    expect(layoutText(most, area, { charHeight: 0.1 }).strokes.length).toBeGreaterThan(0);
    const e = (() => {
      try {
        layoutText(most + '1', area, { charHeight: 1 });
      } catch (err) {
        return err;
      }
    })();
    expect(e).toBeInstanceOf(InputError);
    expect((e as InputError).field).toBe('text');
    expect((e as InputError).message).toBe('the text is 201 characters long; at most 200 can be written');
  });

  it('refuses 300,000 digits and 10^6 newlines by their length, without laying them out', () => {
    expect(() => layoutText('7'.repeat(300_000), area, { charHeight: 1 })).toThrow(
      'the text is 300000 characters long; at most 200 can be written',
    );
    expect(() => layoutText('\n'.repeat(1_000_000), area, { charHeight: 1 })).toThrow(InputError);
  });
});
