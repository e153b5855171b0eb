import { describe, expect, it } from 'vitest';
import { boundsOf, distToPolyline, type Stroke } from './geometry';
import { layoutText } from './layout';
import { fitStrokes, parseSvg, toSvg } from './svg';
import { DEFAULT_AREA, DEFAULT_STYLE } from './index';

const shift = (strokes: readonly Stroke[]) => {
  const b = boundsOf(strokes)!;
  return strokes.map((s) => s.points.map(([x, y]) => [x - b.minX, y - b.minY]));
};

describe('SVG export and import', () => {
  it('round-trips what was drawn: export, import, the same strokes within 0.001 mm', () => {
    const strokes = [
      ...layoutText('A1?', DEFAULT_AREA, DEFAULT_STYLE).strokes,
      { points: [[3, 18]] as [number, number][] },
    ];
    const svg = toSvg(strokes, { title: 'Arm3R <test> & "quotes"', travel: true });
    expect(svg).toMatch(/^<svg xmlns="http:\/\/www.w3.org\/2000\/svg" width="[\d.]+cm" height="[\d.]+cm"/);
    expect(svg).toContain('&lt;test&gt; &amp; &quot;quotes&quot;');
    expect(svg).toContain('stroke-dasharray');
    const back = parseSvg(svg.replace(/<g fill="none" stroke="#888"[\s\S]*?<\/g>/, ''));
    expect(back).toHaveLength(strokes.length);
    const a = shift(strokes),
      b = shift(back);
    a.forEach((s, i) => {
      expect(b[i]).toHaveLength(s.length);
      s.forEach(([x, y], k) => {
        expect(b[i]![k]![0]).toBeCloseTo(x!, 4);
        expect(b[i]![k]![1]).toBeCloseTo(y!, 4);
      });
    });
  });

  it('reads lines, polylines, polygons, rects and paths (M L H V Z, relative too) in cm with y up', () => {
    const svg = `<?xml version="1.0"?><!-- a comment -->
      <svg width="10cm" height="10cm" viewBox="0 0 100 100"><title>t</title>
        <line x1="0" y1="0" x2="100" y2="0"/>
        <g transform="translate(10 20)"><polyline points="0,0 10,0 10,10"/></g>
        <polygon points="0,0 10,0 0,10"/>
        <rect x="0" y="0" width="20" height="10"/>
        <path d="M 0 0 h 10 v 10 H 0 z M50,50 l10-10"/>
      </svg>`;
    const s = parseSvg(svg);
    expect(s.map((x) => x.points.length)).toEqual([2, 3, 4, 5, 5, 2]);
    expect(s[0]!.points).toEqual([
      [0, -0],
      [10, -0],
    ]);
    expect(s[1]!.points[2]![0]).toBeCloseTo(2, 12);
    expect(s[1]!.points[2]![1]).toBeCloseTo(-3, 12);
    expect(s[4]!.points.at(-1)).toEqual(s[4]!.points[0]);
    expect(s[5]!.points[1]![0]).toBeCloseTo(6, 12);
    expect(s[5]!.points[1]![1]).toBeCloseTo(-4, 12);
  });

  it('flattens cubic and quadratic curves within the tolerance', () => {
    const tol = 0.002;
    const s = parseSvg(
      `<svg width="10cm" height="10cm" viewBox="0 0 10 10"><path d="M0 0 C 0 10 10 10 10 0 Q 5 -8 0 0 c 1 1 2 1 3 0 s 2 -1 3 0"/></svg>`,
      { toleranceCm: tol },
    );
    expect(s).toHaveLength(1);
    const pts = s[0]!.points;
    let worst = 0;
    for (let k = 0; k <= 1000; k++) {
      const u = k / 1000,
        v = 1 - u;
      // The cubic and the quadratic, y flipped.
      const cx = 3 * v * u * u * 10 + u * u * u * 10,
        cy = -(3 * v * v * u * 10 + 3 * v * u * u * 10);
      const qx = v * v * 10 + 2 * v * u * 5,
        qy = -(2 * v * u * -8);
      worst = Math.max(worst, distToPolyline(cx, cy, pts), distToPolyline(qx, qy, pts));
    }
    expect(worst).toBeLessThanOrEqual(tol);
    expect(pts.length).toBeLessThan(200);
  });

  it('refuses unsupported and hostile input with a message', () => {
    const wrap = (body: string) => `<svg viewBox="0 0 10 10">${body}</svg>`;
    expect(() => parseSvg('<!DOCTYPE svg [<!ENTITY a "aaaa">]><svg/>')).toThrow(
      /DOCTYPE and ENTITY declarations are not allowed/,
    );
    expect(() => parseSvg(wrap('<script>alert(1)</script>'))).toThrow(/<script> is not allowed/);
    expect(() => parseSvg(wrap('<line x1="0" onclick="x()"/>'))).toThrow(/event handler/);
    expect(() => parseSvg(wrap('<text>hi</text>'))).toThrow(
      /<text> is not supported \(allowed: svg, g, line/,
    );
    expect(() => parseSvg(wrap('<path d="M0 0 A 5 5 0 0 1 10 0"/>'))).toThrow(
      /path command 'A' is not supported.*convert arcs/,
    );
    expect(() => parseSvg(wrap('<path d="M0 0 L 1e400 0"/>'))).toThrow(/out of range/);
    expect(() => parseSvg(wrap('<polyline points="0,0 1"/>'))).toThrow(/x,y pairs/);
    expect(() => parseSvg(wrap('<line x1="0" y1="0" x2="1" y2="1">'))).toThrow(
      /<\/svg> does not match the open element <line>/,
    );
    expect(() => parseSvg('<svg viewBox="0 0 1 1"><g><line x2="1"/>')).toThrow(/<g> is not closed/);
    expect(() => parseSvg('<html><body/></html>')).toThrow(/must start with <svg>/);
    expect(() => parseSvg(wrap(''))).toThrow(/nothing to draw/);
    expect(() => parseSvg('x'.repeat(1_000_001))).toThrow(/at most 1000000/);
    const many = `<polyline points="${'1,2 '.repeat(100_001)}"/>`;
    expect(() => parseSvg(wrap(many))).toThrow(/more than 100000 points/);
    expect(() => parseSvg(wrap('<g transform="explode(2)"><line x2="1"/></g>'))).toThrow(
      /transform .* is not understood/,
    );
  });

  it('fits imported strokes into a writing area, keeping the aspect ratio', () => {
    const s = parseSvg('<svg viewBox="0 0 100 50"><rect x="0" y="0" width="100" height="50"/></svg>');
    const f = fitStrokes(s, DEFAULT_AREA);
    const b = boundsOf(f)!;
    expect(b.maxY - b.minY).toBeCloseTo(DEFAULT_AREA.height, 9);
    expect(b.maxX - b.minX).toBeCloseTo(2 * DEFAULT_AREA.height, 9);
    expect((b.minX + b.maxX) / 2).toBeCloseTo(DEFAULT_AREA.x, 9);
    expect((b.minY + b.maxY) / 2).toBeCloseTo(DEFAULT_AREA.y, 9);
  });
});
