import { describe, expect, it } from 'vitest';
import { PAPER, PAPER_PEN_HOLDER, deg } from '../arm';
import { IkBranches } from '../kinematics';
import { densify } from './geometry';
import { layoutText } from './layout';
import { reachSentence } from './messages';
import { bestPhi, checkReach, minMargin } from './reach';
import { DEFAULT_AREA, DEFAULT_MARGIN_RAD, DEFAULT_STYLE } from './index';

describe('reach', () => {
  it('"0123456789" fits the default writing area of the paper arm, every joint 30 deg inside its limits', () => {
    const L = layoutText('0123456789', DEFAULT_AREA, DEFAULT_STYLE);
    expect(L.overflows).toBe(false);
    const r = checkReach(PAPER, L.strokes);
    expect(r.ok).toBe(true);
    expect(r.problems).toEqual([]);
    expect(r.marginRad).toBeGreaterThanOrEqual(DEFAULT_MARGIN_RAD);
  });

  it('bestPhi is at least as good as every phi on a 1 deg grid (within 0.25 deg of search step)', () => {
    const pts = densify(layoutText('0123456789', DEFAULT_AREA, DEFAULT_STYLE).strokes, 0.5);
    const best = bestPhi(PAPER, pts);
    const s = new IkBranches();
    const xs = pts.map((p) => p.x),
      ys = pts.map((p) => p.y);
    let gridBest = -Infinity;
    for (let d = -180; d < 180; d++) gridBest = Math.max(gridBest, minMargin(PAPER, xs, ys, deg(d), s));
    expect(best.marginRad).toBeGreaterThanOrEqual(gridBest - deg(0.25));
  });

  it('marks every stroke that leaves the reach before anything moves, naming characters and the reason', () => {
    const L = layoutText('0123456789', { ...DEFAULT_AREA, y: 19.5 }, DEFAULT_STYLE);
    const r = checkReach(PAPER, L.strokes);
    expect(r.ok).toBe(false);
    expect(r.problems.length).toBeGreaterThan(0);
    expect(r.badStrokes.length).toBeGreaterThan(0);
    expect(r.badStrokes.length).toBeLessThan(L.strokes.length);
    for (const p of r.problems) expect(r.badStrokes).toContain(p.stroke);
    expect(r.message).toBe(
      "the arm cannot reach '0', '1', '8' and '9' (4 of the 10 characters) where they are; move the text or make the letters smaller",
    );
    expect(r.chars.map((c) => c.text).join('')).toBe('0189');
    expect(r.problems[0]!.reason).toMatch(/beyond reach|outside the joint limits/);
  });

  it('with a fixed phi reports the joint that leaves its limits', () => {
    const L = layoutText('1', DEFAULT_AREA, DEFAULT_STYLE);
    const r = checkReach(PAPER, L.strokes, { phi: deg(-90) });
    expect(r.ok).toBe(false);
    expect(r.message).toBe("the arm cannot reach '1' where it is; move the text or make the letters smaller");
    expect(r.problems[0]!.reason).toMatch(
      /outside the joint limits: .*θ\d = -?[\d.]+° \((min|max) -?[\d.]+°\)/,
    );
    expect(checkReach(PAPER_PEN_HOLDER, L.strokes).phi).toBeTypeOf('number');
  });

  it('refuses malformed strokes', () => {
    expect(() => checkReach(PAPER, [{ points: [[1, NaN]] }])).toThrow(/stroke 0 point 0 must be \[x, y\]/);
    expect(() => checkReach(PAPER, [{ points: [] }])).toThrow(/stroke 0 must have at least one point/);
    expect(() => checkReach(PAPER, [{ points: [[0, 15]] }], { phi: NaN })).toThrow(/phi must be/);
  });
});

describe('reach messages', () => {
  it('names each character once, however many of its strokes are out', () => {
    const L = layoutText('HHHHHH', { ...DEFAULT_AREA, x: -6, y: 19 }, DEFAULT_STYLE);
    const r = checkReach(PAPER, L.strokes);
    expect(r.ok).toBe(false);
    expect(r.badStrokes.length).toBeGreaterThan(2);
    expect(r.message!.match(/'H'/g)).toHaveLength(1);
  });

  it("says it in one sentence of the page's words: no pen angle, stroke numbers, wrist or link lengths", () => {
    const long = 'JOHANNES SEBASTIAN BACH';
    const L = layoutText(long, DEFAULT_AREA, DEFAULT_STYLE);
    const r = checkReach(PAPER, L.strokes);
    expect(r.ok).toBe(false);
    const m = r.message!;
    expect(m).toMatch(
      /^the arm cannot reach 'J', 'O', 'H', 'A', 'N' and \d+ more \(\d+ of the 21 characters\) where they are; /,
    );
    expect(m).not.toMatch(/phi|φ|stroke|wrist|a1|a2|θ|theta|deg|position|[.;:].*[.;:].*[.;:]/);
    expect(m.length).toBeLessThan(160);
    // The page names its own controls.
    expect(
      reachSentence(r, 'move it with Area centre x and y, or make it smaller with Letter height'),
    ).toMatch(/where they are; move it with Area centre x and y, or make it smaller with Letter height$/);
    // A drawing (strokes without characters): how many of its lines.
    const lines = checkReach(PAPER, [
      {
        points: [
          [0, 15],
          [1, 15],
        ],
      },
      {
        points: [
          [0, 40],
          [1, 40],
        ],
      },
    ]);
    expect(lines.message).toBe(
      "the arm cannot reach 1 of the drawing's 2 lines where they are; move the text or make the letters smaller",
    );
  });
});
