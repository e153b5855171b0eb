import { describe, expect, it } from 'vitest';
import { labelStep, placeAxisLabels, type ViewFrame } from './axis-labels';

/** The top view of the paper arm on a phone before this change: 181 px wide, 2.8 px per cm. */
const PHONE: ViewFrame = { width: 181, height: 330, cx: 90.5, cy: 200, scale: 2.8 };
const DESKTOP: ViewFrame = { width: 456, height: 326, cx: 228, cy: 220, scale: 8.4 };

describe('the top view’s axis labels', () => {
  it('steps 5 cm where it fits, and 10, 20, 50 or 100 cm where a label is wider', () => {
    expect(labelStep(8.4, 30)).toBe(5);
    expect(labelStep(2.8, 30)).toBe(20);
    expect(labelStep(0.5, 30)).toBe(100);
  });

  for (const [name, frame] of [
    ['phone', PHONE],
    ['desktop', DESKTOP],
  ] as const) {
    it(`never puts two x labels closer than the widest label plus a gap (${name})`, () => {
      const font = 12,
        widest = 20;
      const xs = placeAxisLabels(frame, font, widest).filter((l) => l.axis === 'x');
      expect(xs.length).toBeGreaterThanOrEqual(2);
      for (let i = 1; i < xs.length; i++)
        expect(xs[i]!.px - xs[i - 1]!.px).toBeGreaterThanOrEqual(widest + 4);
      for (const l of xs) {
        expect(l.px - widest / 2).toBeGreaterThan(widest); // clear of the y labels' column
        expect(l.px + widest / 2).toBeLessThan(frame.width);
      }
      const ys = placeAxisLabels(frame, font, widest).filter((l) => l.axis === 'y');
      for (let i = 1; i < ys.length; i++)
        expect(ys[i - 1]!.py - ys[i]!.py).toBeGreaterThanOrEqual(font * 1.5);
      for (const l of ys) expect(l.py + font).toBeLessThan(frame.height - font); // above the x row
    });
  }

  it('labels the values under the grid lines they name (0 at the base)', () => {
    const zero = placeAxisLabels(DESKTOP, 12, 20).find((l) => l.axis === 'x' && l.value === 0)!;
    expect(zero.px).toBe(DESKTOP.cx);
  });

  it('gives nothing for a view with no size or a non-finite mapping', () => {
    expect(placeAxisLabels({ ...DESKTOP, scale: 0 }, 12, 20)).toEqual([]);
    expect(placeAxisLabels({ ...DESKTOP, cx: NaN }, 12, 20)).toEqual([]);
  });
});
