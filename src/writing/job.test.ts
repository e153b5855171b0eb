import { describe, expect, it } from 'vitest';
import { PAPER } from '../arm';
import { buildWriting, writingArea, writingJob, type WritingRequest } from './job';

const request = (over: Partial<WritingRequest> = {}): WritingRequest => ({
  source: { kind: 'text', text: '42' },
  area: { x: 0, y: 17, angle: 0, letterHeight: 2 },
  phi: 'auto',
  corners: 'blend',
  start: PAPER.home,
  ...over,
});

describe('buildWriting: a request in, the strokes, area and plan out (plain data)', () => {
  it('text: one stroke per glyph stroke, planned from the start pose, with pen segments', () => {
    const b = buildWriting(PAPER, request());
    if (!b.ok) throw new Error(b.message);
    expect(b.strokes).toHaveLength(2);
    expect(b.area).toEqual({ x: 0, y: 17, angle: 0, width: 18, height: 4 });
    expect(b.plan.plan.setpoints[0]!.q).toEqual(PAPER.home);
    expect(b.plan.segments.filter((s) => s.kind === 'draw').map((s) => s.stroke)).toEqual([0, 1]);
    // Plain data: it survives a structured clone (the planning worker posts it) unchanged.
    expect(structuredClone(b)).toEqual(b);
  });

  it('reports progress after each stroke', () => {
    const seen: [number, number][] = [];
    buildWriting(PAPER, request({ source: { kind: 'text', text: '408' } }), (d, n) => seen.push([d, n]));
    expect(seen.at(-1)).toEqual([seen.length, seen.length]);
    expect(seen.map((s) => s[0])).toEqual(seen.map((_, i) => i + 1));
  });

  it('an SVG is parsed and fitted into the area, keeping its aspect ratio', () => {
    const svg = '<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 L 10 0 L 10 5"/></svg>';
    const b = buildWriting(PAPER, request({ source: { kind: 'svg', svg } }));
    if (!b.ok) throw new Error(b.message);
    const xs = b.strokes.flatMap((s) => s.points.map((p) => p[0]));
    const ys = b.strokes.flatMap((s) => s.points.map((p) => p[1]));
    expect(Math.max(...xs) - Math.min(...xs)).toBeCloseTo(8, 9); // 2:1, two letter heights high
    expect(Math.max(...ys) - Math.min(...ys)).toBeCloseTo(4, 9);
  });

  it('refuses with the reason, never throwing: nothing to write, a missing glyph, out of reach, a bad SVG', () => {
    expect(buildWriting(PAPER, request({ source: { kind: 'text', text: '  ' } }))).toMatchObject({
      ok: false,
      message: 'Nothing to write: type some text.',
    });
    expect(buildWriting(PAPER, request({ source: { kind: 'text', text: '1€' } }))).toMatchObject({
      ok: false,
      message: expect.stringMatching(/no glyph for '€'/),
    });
    const far = buildWriting(
      PAPER,
      request({
        source: { kind: 'text', text: '0123456789' },
        area: { x: 0, y: 19.5, angle: 0, letterHeight: 2 },
      }),
    );
    expect(far.ok).toBe(false);
    if (!far.ok) {
      expect(far.message).toMatch(
        /^the arm cannot reach '0', '1', '8' and '9' \(4 of the 10 characters\) where they are; /,
      );
      expect(far.reach?.badStrokes.length).toBeGreaterThan(0);
      expect(far.strokes.length).toBeGreaterThan(10); // still shown, in red where out
    }
    const bad = buildWriting(
      PAPER,
      request({ source: { kind: 'svg', svg: '<svg><path d="M 0 0 L x 1"/></svg>' } }),
    );
    expect(bad).toMatchObject({ ok: false, message: expect.stringMatching(/^SVG import: /) });
    expect(buildWriting(PAPER, request({ phi: Number.NaN }))).toMatchObject({ ok: false });
  });

  it('never throws: an unknown source kind, a missing request or source, 10^6 newlines', () => {
    const odd = buildWriting(
      PAPER,
      request({ source: { kind: 'png' } as unknown as WritingRequest['source'] }),
    );
    expect(odd).toMatchObject({
      ok: false,
      message: 'the source must be text, an SVG drawing or strokes, got kind "png"',
    });
    for (const req of [null, undefined, 42, {}, { ...request(), source: null }, { ...request(), area: null }])
      expect(buildWriting(PAPER, req as unknown as WritingRequest)).toMatchObject({ ok: false });
    const lines = buildWriting(PAPER, request({ source: { kind: 'text', text: '\n'.repeat(1_000_000) } }));
    expect(lines).toMatchObject({
      ok: false,
      message: 'the text is 1000000 characters long; at most 200 can be written',
    });
  });

  it('the area is two letter heights across (at least 1 cm) and 18 cm along by default', () => {
    expect(writingArea({ x: 1, y: 2, angle: 0.5, letterHeight: 0.2 })).toEqual({
      x: 1,
      y: 2,
      angle: 0.5,
      width: 18,
      height: 1,
    });
  });

  it('writingJob: a stream that lifts the pen when aborted and starts a fresh ink trace', () => {
    const b = buildWriting(PAPER, request());
    if (!b.ok) throw new Error(b.message);
    expect(writingJob(b.plan, 'Writing “42”')).toEqual({
      kind: 'writing',
      label: 'Writing “42”',
      action: { type: 'stream', plan: b.plan.plan },
      liftOnAbort: true,
      freshInk: true,
    });
  });
});
