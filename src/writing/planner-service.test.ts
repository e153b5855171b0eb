import { describe, expect, it } from 'vitest';
import { PAPER } from '../arm';
import { servePlanner, type FromPlanner, type PlannerRequest, type ToPlanner } from './planner-service';
import { SVG_MAX_BYTES } from './svg';

/** A worker scope in memory: messages posted to it are answered into `out`. */
function scope() {
  const out: FromPlanner[] = [];
  const waiting = new Map<number, (m: Extract<FromPlanner, { type: 'result' }>) => void>();
  let listener: ((ev: { data: ToPlanner }) => void) | null = null;
  servePlanner({
    postMessage: (m) => {
      out.push(m);
      if (m.type === 'result') waiting.get(m.id)?.(m);
    },
    addEventListener: (_t, l) => (listener = l),
  });
  /** Sends a request; resolves with its result message. */
  const send = (m: ToPlanner) =>
    new Promise<Extract<FromPlanner, { type: 'result' }>>((resolve) => {
      waiting.set(m.id, resolve);
      listener!({ data: m });
    });
  return { out, send };
}

const request = (source: PlannerRequest['source']): PlannerRequest => ({
  source,
  area: { x: 0, y: 17, angle: 0, letterHeight: 2 },
  phi: 'auto',
  corners: 'blend',
  start: PAPER.home,
});

describe('the planning worker’s service', () => {
  it('answers a request with progress after each stroke, then the build', async () => {
    const s = scope();
    const r = await s.send({
      type: 'writing',
      id: 3,
      arm: PAPER,
      request: request({ kind: 'text', text: '408' }),
    });
    expect(r.build.ok).toBe(true);
    const progress = s.out.filter((m) => m.type === 'progress');
    expect(progress.length).toBeGreaterThan(0);
    expect(progress.at(-1)).toMatchObject({
      id: 3,
      done: r.build.strokes.length,
      total: r.build.strokes.length,
    });
    expect(s.out.at(-1)).toBe(r); // the result comes last
  });

  it('reads an SVG file itself, and refuses one too big before reading it', async () => {
    const s = scope();
    const svg = '<svg xmlns="http://www.w3.org/2000/svg"><line x1="0" y1="0" x2="10" y2="5"/></svg>';
    const one = await s.send({
      type: 'writing',
      id: 1,
      arm: PAPER,
      request: request({ kind: 'svg-file', file: new Blob([svg]) }),
    });
    expect(one.build).toMatchObject({ ok: true, strokes: [{}] });
    const big = new Blob([new Uint8Array(SVG_MAX_BYTES + 1)]);
    const two = await s.send({
      type: 'writing',
      id: 2,
      arm: PAPER,
      request: request({ kind: 'svg-file', file: big }),
    });
    expect(two.build).toEqual({
      ok: false,
      message: `the SVG file is ${SVG_MAX_BYTES + 1} bytes; at most ${SVG_MAX_BYTES} are allowed`,
      strokes: [],
      area: null,
      reach: null,
    });
  });

  it('a bad request is a failed build, not an exception', async () => {
    const s = scope();
    const r = await s.send({
      type: 'writing',
      id: 9,
      arm: PAPER,
      request: request({ kind: 'text', text: '€' }),
    });
    expect(r.build).toMatchObject({
      ok: false,
      message: expect.stringMatching(/no glyph/),
    });
  });
});
