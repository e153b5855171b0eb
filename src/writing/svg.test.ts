import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { InputError } from '../errors';
import { hostileSvgs } from '../../test-support/writing/hostile';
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
      [0, 0],
      [10, 0],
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
    expect(() => parseSvg(wrap(many))).toThrow(
      /points has more than 200000 numbers; that is more than the 100000 points left of the 100000 allowed in all/,
    );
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

describe('SVG import: elliptical arcs', () => {
  const doc = (d: string) => `<svg width="10cm" height="10cm" viewBox="0 0 10 10"><path d="${d}"/></svg>`;

  it('imports a circle drawn as two arcs, every point on it within the tolerance', () => {
    const tol = 0.002;
    const s = parseSvg(doc('M0 5 A5 5 0 0 1 10 5 a5 5 0 0 1 -10 0'), { toleranceCm: tol });
    expect(s).toHaveLength(1);
    const pts = s[0]!.points;
    // Centre (5, 5) in SVG, (5, -5) with y up; radius 5 cm. Chords lie inside the circle by at most tol.
    for (const [x, y] of pts) expect(Math.abs(Math.hypot(x - 5, y + 5) - 5)).toBeLessThanOrEqual(1e-9 + 0);
    for (let i = 1; i < pts.length; i++) {
      const mx = (pts[i - 1]![0] + pts[i]![0]) / 2,
        my = (pts[i - 1]![1] + pts[i]![1]) / 2;
      expect(5 - Math.hypot(mx - 5, my + 5)).toBeLessThanOrEqual(tol);
    }
    const ys = pts.map((p) => p[1]);
    expect(Math.max(...ys)).toBeCloseTo(0, 3); // through the top (SVG y = 0) ...
    expect(Math.min(...ys)).toBeCloseTo(-10, 3); // ... and the bottom (SVG y = 10)
  });

  it('follows a rotated ellipse with the large-arc and sweep flags as written', () => {
    // Ellipse rx 4, ry 2, rotated 30 deg, centre (5, 5): the points at parameter 0 and 90 deg.
    const r = Math.PI / 6,
      c = Math.cos(r),
      sn = Math.sin(r);
    const at = (t: number) => [
      5 + 4 * Math.cos(t) * c - 2 * Math.sin(t) * sn,
      5 + 4 * Math.cos(t) * sn + 2 * Math.sin(t) * c,
    ];
    const [x0, y0] = at(0),
      [x1, y1] = at(Math.PI / 2);
    const tol = 0.001;
    for (const [large, sweep, span] of [
      [0, 1, Math.PI / 2],
      [1, 0, (3 * Math.PI) / 2],
    ] as const) {
      const s = parseSvg(doc(`M${x0} ${y0} A4 2 30 ${large} ${sweep} ${x1} ${y1}`), { toleranceCm: tol });
      let len = 0;
      const pts = s[0]!.points;
      for (const [x, y] of pts) {
        // Back to the ellipse's own frame (SVG y down, so y = -y).
        const dx = x - 5,
          dy = -y - 5;
        const u = dx * c + dy * sn,
          v = -dx * sn + dy * c;
        expect(Math.abs(Math.hypot(u / 4, v / 2) - 1)).toBeLessThan(1e-6);
      }
      for (let i = 1; i < pts.length; i++)
        len += Math.hypot(pts[i]![0] - pts[i - 1]![0], pts[i]![1] - pts[i - 1]![1]);
      // The arc length of the quarter is about 4.84 cm; the three-quarter arc is far longer.
      expect(len).toBeGreaterThan(span === Math.PI / 2 ? 4.5 : 14);
      expect(len).toBeLessThan(span === Math.PI / 2 ? 5.2 : 15.5);
    }
  });

  it('draws a zero-radius arc as a straight line, as the SVG spec says', () => {
    const s = parseSvg(doc('M0 0 A0 3 0 0 1 10 0'));
    const xs = s[0]!.points.map((p) => p[0]);
    expect(Math.min(...xs)).toBeCloseTo(0, 9);
    expect(Math.max(...xs)).toBeCloseTo(10, 9);
    for (const p of s[0]!.points) expect(p[1]).toBeCloseTo(0, 9);
  });
});

describe('SVG import: hostile input is refused at the first item past a limit, with a message', () => {
  const wrap = (body: string) => `<svg viewBox="0 0 10 10">${body}</svg>`;

  it('refuses a run of unclosed tags, comments and processing instructions at the first one', () => {
    expect(() => parseSvg('<svg>' + '<a'.repeat(499_990))).toThrow(/a tag is malformed near "<a<a<a/);
    expect(() => parseSvg('<svg>' + '<?'.repeat(50_000))).toThrow(/processing instruction .* is not closed/);
    expect(() => parseSvg('<svg>' + '<!--'.repeat(25_000))).toThrow(/a comment is not closed/);
    expect(() => parseSvg('<svg><line x1="0' + '"'.repeat(10))).toThrow(/malformed|not closed/);
    expect(() => parseSvg('<svg><line x1="0')).toThrow(/attribute x1 has no closing quote/);
    expect(() => parseSvg('<svg><line x1=0 />')).toThrow(/attribute x1 must be quoted/);
    expect(() => parseSvg('<svg><line x1="0" x1="1"/></svg>')).toThrow(/has the attribute x1 twice/);
  }, 60_000);

  it('skips many well-formed comments and processing instructions in a 1 MB file', () => {
    const filler = '<!-- a comment --><?pi x?>'.repeat(35_000);
    const svg = `<?xml version="1.0"?><svg viewBox="0 0 10 10">${filler}<line x2="10"/></svg>`;
    expect(svg.length).toBeLessThanOrEqual(1_000_000);
    expect(parseSvg(svg)).toHaveLength(1);
  }, 60_000);

  it('refuses DOCTYPE, ENTITY, CDATA, unknown entities, scripts, handlers and references', () => {
    expect(() => parseSvg('<!DOCTYPE svg [<!ENTITY a "aaaa">]><svg/>')).toThrow(/DOCTYPE and ENTITY/);
    expect(() => parseSvg('<!ENTITY a "x"><svg/>')).toThrow(/DOCTYPE and ENTITY/);
    expect(() => parseSvg(wrap('<![CDATA[ x ]]>'))).toThrow(/CDATA sections are not allowed/);
    expect(() => parseSvg(wrap('<!ELEMENT x ANY>'))).toThrow(/markup declarations/);
    expect(() => parseSvg(wrap('<line x2="&a;"/>'))).toThrow(/the entity &a; is not allowed/);
    expect(() => parseSvg(wrap('<line x2="a & b"/>'))).toThrow(/is not an entity/);
    expect(() => parseSvg(wrap('<script>alert(1)</script>'))).toThrow(/<script> is not allowed/);
    expect(() => parseSvg(wrap('<g ONLOAD="x()"><line x2="1"/></g>'))).toThrow(/event handler/);
    expect(() => parseSvg(wrap('<path xlink:href="http://example/x.svg" d="M0 0 1 1"/>'))).toThrow(
      /reference \(xlink:href\)/,
    );
    expect(() => parseSvg(wrap('<use href="#a"/>'))).toThrow(/reference \(href\)/);
    expect(() => parseSvg(wrap('<image/>'))).toThrow(/<image> is not supported/);
    expect(() => parseSvg(wrap('</svg><line x2="1"/>'))).toThrow(/after the end of the <svg>/);
  });

  it('decodes the predefined entities and character references in attributes', () => {
    const s = parseSvg(wrap('<g transform="translate(&#49;0,&#x30;)"><line x2="1"/></g>'));
    expect(s[0]!.points[0]![0]).toBeCloseTo((10 * 2.54) / 96, 12);
  });

  it('refuses transforms that multiply to non-finite or far-away coordinates', () => {
    const nested = '<g transform="scale(1e7)">'.repeat(50) + '<line x2="1"/>' + '</g>'.repeat(50);
    expect(() => parseSvg(wrap(nested))).toThrow(/multiply to a non-finite matrix|within 10000 cm/);
    const two = '<g transform="scale(1e7) scale(1e7)"><line x2="1"/></g>';
    expect(() => parseSvg(wrap(two))).toThrow(
      /has a point at .* cm after its transforms; .* within 10000 cm/,
    );
    expect(() =>
      parseSvg(wrap('<g transform="matrix(1e7 0 0 1e7 0 0) rotate(1e7)"><line x2="1e7"/></g>')),
    ).toThrow(/within 10000 cm|non-finite/);
    expect(() => parseSvg(wrap('<g transform="scale(1 2 3)"><line x2="1"/></g>'))).toThrow(
      /scale\(1 2 3\) of <g> has 3 values; scale takes 1 or 2/,
    );
    expect(() => parseSvg(wrap('<g transform="scale(1e400)"><line x2="1"/></g>'))).toThrow(/out of range/);
  });

  it('refuses a document size out of range instead of giving Infinity', () => {
    expect(() => parseSvg('<svg width="1e300cm" viewBox="0 0 10 10"><line x2="10"/></svg>')).toThrow(
      /the document's width "1e300cm" is out of range: it must be from 0.001 to 10000 cm/,
    );
    expect(() => parseSvg('<svg height="0mm" viewBox="0 0 10 10"><line x2="10"/></svg>')).toThrow(
      /height "0mm" is out of range/,
    );
    expect(() =>
      parseSvg('<svg viewBox="0 0 1e-7 1e-7" width="10000cm"><line x2="1e-7"/></svg>'),
    ).not.toThrow();
    expect(() => parseSvg('<svg viewBox="0 0 1e-7 1e-7" width="10000cm"><line x2="1"/></svg>')).toThrow(
      /within 10000 cm/,
    );
  });

  it('refuses numbers that are too long or too large, in attributes and path data', () => {
    expect(() => parseSvg(wrap(`<path d="M0 0 L${'1'.repeat(400)} 0"/>`))).toThrow(
      /longer than 40 characters/,
    );
    expect(() => parseSvg(wrap(`<polyline points="0,0 ${'9'.repeat(400)},0"/>`))).toThrow(
      /longer than 40 characters/,
    );
    expect(() => parseSvg(wrap('<path d="M0 0 L 1e400 0"/>'))).toThrow(/out of range/);
    expect(() => parseSvg(wrap('<path d="M0 0 A 1e300 1 0 0 1 1 0"/>'))).toThrow(/out of range/);
    expect(() => parseSvg(wrap(`<path d="M0 0 L1${'e'.repeat(1000)}"/>`))).toThrow(
      /not a command or a number/,
    );
    expect(() => parseSvg(wrap(`<path d="M0 0 L${'.'.repeat(1000)}"/>`))).toThrow(
      /not a command or a number/,
    );
    expect(() => parseSvg(wrap('<path d="L 1 1"/>'))).toThrow(/must start with a moveto/);
    expect(() => parseSvg(wrap('<path d="M 1 1 L 2"/>'))).toThrow(/path data is malformed/);
  });

  it('refuses a path past the point cap before parsing it, and too many elements', () => {
    expect(() => parseSvg(wrap(`<path d="M0 0 L${' 1 1'.repeat(150_000)}"/>`))).toThrow(
      /<path> d would take at least \d+ points in all; at most 100000 are allowed/,
    );
    expect(() => parseSvg(wrap(`<path d="M0 0${'z'.repeat(200_000)}"/>`))).toThrow(
      /at most 100000 are allowed/,
    );
    expect(() => parseSvg(wrap('<g/>'.repeat(20_001)))).toThrow(/more than 20000 elements/);
    expect(() => parseSvg(wrap('<g>'.repeat(70) + '</g>'.repeat(70)))).toThrow(/nested more than 64 deep/);
  }, 60_000);

  it('returns only finite points or refuses with a message, for any nesting of large transforms', () => {
    const num = fc.oneof(
      fc.constantFrom(0, 1e-300, 1e-7, 1, 89.999999, 90, 1e7, -1e7, 1e300),
      fc.double({ min: -1e7, max: 1e7, noNaN: true }),
    );
    const transform = fc.oneof(
      num.map((v) => `scale(${v})`),
      fc.tuple(num, num).map(([a, b]) => `translate(${a} ${b})`),
      num.map((v) => `rotate(${v} 1e7 -1e7)`),
      num.map((v) => `skewX(${v})`),
      fc.array(num, { minLength: 6, maxLength: 6 }).map((m) => `matrix(${m.join(' ')})`),
    );
    const shape = fc.constantFrom(
      '<line x2="1e7" y2="1"/>',
      '<circle r="1e7"/>',
      '<path d="M0 0 A1e7 1 45 1 1 1e7 1e7 C 1e7 -1e7 -1e7 1e7 1 1"/>',
      '<polygon points="0,0 1e-7,1e7 -1e7,0"/>',
    );
    const doc = fc
      .tuple(
        fc.array(transform, { maxLength: 60 }),
        shape,
        fc.constantFrom('1e-3cm', '10000cm', '1e300cm', '100%'),
      )
      .map(
        ([ts, sh, w]) =>
          `<svg width="${w}" viewBox="0 0 1e-7 1e7">${ts.map((t) => `<g transform="${t}">`).join('')}${sh}${'</g>'.repeat(ts.length)}</svg>`,
      );
    fc.assert(
      fc.property(doc, (svg) => {
        let strokes: Stroke[];
        try {
          strokes = parseSvg(svg, { toleranceCm: 0.1 });
        } catch (e) {
          return e instanceof InputError && /^SVG import: /.test(e.message);
        }
        return strokes.every((st) => st.points.every((p) => Number.isFinite(p[0]) && Number.isFinite(p[1])));
      }),
      { numRuns: 300 },
    );
  }, 60_000);
});

describe("SVG import follows SVG's rules for a shape's size", () => {
  const svg = (shape: string) => `<svg viewBox="0 0 100 100"><line x2="10"/>${shape}</svg>`;
  it('refuses a <rect> with a negative width or height (an error in SVG: browsers draw nothing)', () => {
    expect(() => parseSvg(svg('<rect x="50" width="-10" height="5"/>'))).toThrow(
      'SVG import: <rect> width must not be negative, got -10 (SVG draws nothing for it)',
    );
    expect(() => parseSvg(svg('<rect width="10" height="-0.5"/>'))).toThrow(
      'SVG import: <rect> height must not be negative, got -0.5 (SVG draws nothing for it)',
    );
  });

  it('draws nothing for a <rect> of zero width or height, nor an ellipse or circle of zero radius', () => {
    for (const zero of [
      '<rect width="0" height="5"/>',
      '<rect width="5" height="0"/>',
      '<circle cx="5" r="0"/>',
      '<ellipse rx="0" ry="4"/>',
      '<ellipse rx="4" ry="0"/>',
    ]) {
      expect(parseSvg(svg(zero)), zero).toHaveLength(1); // the line only
      expect(() => parseSvg(`<svg>${zero}</svg>`), zero).toThrow(/nothing to draw/);
    }
    expect(parseSvg(svg('<rect width="5" height="5"/>'))).toHaveLength(2);
  });
});

describe('SVG import: the benchmark inputs (1 MB each)', () => {
  it.each(hostileSvgs().map((c) => [c.name, c] as const))(
    '%s',
    (_name, c) => {
      expect(c.svg.length).toBeLessThanOrEqual(1_000_000);
      if (c.refused) expect(() => parseSvg(c.svg)).toThrow(c.refused);
      else expect(parseSvg(c.svg).length).toBeGreaterThan(0);
    },
    60_000,
  );
});
