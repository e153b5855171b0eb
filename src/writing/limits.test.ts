import { describe, expect, it } from 'vitest';
import { PAPER } from '../arm';
import { forward } from '../kinematics';
import type { JointVector } from '../arm/model';
import { distToPolyline, type Point, type Stroke } from './geometry';
import { WRITING_MAX_DURATION_S, WRITING_MAX_INK_CM, checkDrawing } from './limits';
import { parseSvg, fitStrokes } from './svg';
import { planWriting } from './toolpath';
import { DEFAULT_AREA } from './index';
import { densePathSvg } from '../../test-support/writing/hostile';

const timing = { settle: 0.25, dwell: 0.1, penSpeed: 4 };

/** A wave across the default area, `n` points: 16 cm long, 1.5 cm high, 3 periods. */
function wave(n: number): Stroke {
  return {
    points: Array.from({ length: n }, (_, i) => {
      const u = i / (n - 1);
      return [-8 + 16 * u, 17 + 0.75 * Math.sin(6 * Math.PI * u)] as Point;
    }),
  };
}

describe('writing bounds, checked before anything is sampled', () => {
  it('refuses a 10 km stroke by its ink length, naming the cap', () => {
    const r = planWriting(PAPER, [
      {
        points: [
          [0, 17],
          [1e6, 17],
        ],
      },
    ]);
    expect(r.ok).toBe(false);
    if (!r.ok)
      expect(r.message).toBe(
        `the drawing has 10 km of ink; at most 20 m (${WRITING_MAX_INK_CM} cm) can be written in one job`,
      );
  });

  it('refuses 100,000 random points in the area by their ink, not after planning them', () => {
    let seed = 1;
    const rnd = () => (seed = (seed * 16807) % 2147483647) / 2147483647;
    const pts = Array.from({ length: 100_000 }, () => [-8 + 16 * rnd(), 15 + 4 * rnd()] as Point);
    const r = planWriting(PAPER, [{ points: pts }]);
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.message).toMatch(/^the drawing has [\d.]+ km of ink; at most 20 m/);
  }, 60_000);

  it('refuses too many strokes or points, and a job whose lifts and drops alone pass 30 minutes', () => {
    const dots = (n: number) =>
      Array.from({ length: n }, (_, i) => ({ points: [[-8 + (16 * i) / n, 17] as Point] }));
    expect(checkDrawing(dots(20_001), timing)).toEqual({
      ok: false,
      message: 'the drawing has 20001 strokes; at most 20000 can be written in one job',
    });
    expect(checkDrawing([wave(100_001)], timing)).toMatchObject({
      ok: false,
      message: 'the drawing has 100001 points; at most 100000 can be written in one job (simplify it)',
    });
    const r = checkDrawing(dots(5000), timing);
    expect(r.ok).toBe(false);
    if (!r.ok)
      expect(r.message).toBe(
        'the job would take at least 3001 s (5000 pen lifts and drops, 0 cm of ink at 4 cm/s); at most 1800 s (30 minutes) is allowed',
      );
    expect(checkDrawing(dots(100), timing)).toEqual({ ok: true, inkCm: 0 });
  });

  it('stops making setpoints once the job passes 30 minutes', () => {
    // 2,500 dots at the two ends of the area: the lifts and drops take 1,500 s, the travel between
    // them the rest; the shortest-duration check passes, the setpoint cap does not.
    const strokes = Array.from({ length: 2500 }, (_, i) => ({ points: [[i % 2 ? 8 : -8, 17] as Point] }));
    expect(checkDrawing(strokes, timing).ok).toBe(true);
    const r = planWriting(PAPER, strokes);
    expect(r.ok).toBe(false);
    if (!r.ok)
      expect(r.message).toMatch(new RegExp(`more than ${WRITING_MAX_DURATION_S} s \\(30 minutes\\)`));
  }, 60_000);
});

describe('writing a densely sampled stroke', () => {
  it('simplifies it and keeps the pen within 0.2 mm of the stroke as given', () => {
    const dense = wave(5000);
    const p = planWriting(PAPER, [dense]);
    if (!p.ok) throw new Error(p.message);
    expect(p.strokes[0]!.points).toHaveLength(5000); // reported as given
    const draw = p.segments.find((s) => s.kind === 'draw')!;
    const sp = p.plan.setpoints;
    let worst = 0;
    for (let i = draw.first - 1; i < draw.last; i++) {
      const a = sp[i]!.q,
        b = sp[i + 1]!.q;
      const mid = [0, 1, 2].map((j) => (a[j]! + b[j]!) / 2) as unknown as JointVector;
      for (const q of [a, mid]) {
        const f = forward(PAPER, q as JointVector);
        worst = Math.max(worst, distToPolyline(f.x, f.y, dense.points));
      }
    }
    expect(worst).toBeLessThanOrEqual(0.02);
    expect(worst).toBeLessThanOrEqual(p.maxDeviationCm + 1e-9);
    // The same wave at 50 points plans to about the same job: simplification left few vertices.
    const coarse = planWriting(PAPER, [wave(50)]);
    if (!coarse.ok) throw new Error(coarse.message);
    expect(p.durationS).toBeLessThan(2 * coarse.durationS);
  }, 60_000);

  it('plans a 100,000-point SVG path (about 650 kB) into a job of seconds, not hours', () => {
    const n = 100_000;
    const svg = densePathSvg(n);
    expect(svg.length).toBeGreaterThan(500_000);
    const strokes = fitStrokes(parseSvg(svg), { ...DEFAULT_AREA, height: 4 });
    expect(strokes[0]!.points.length).toBe(n);
    const p = planWriting(PAPER, strokes);
    if (!p.ok) throw new Error(p.message);
    expect(p.durationS).toBeLessThan(60);
    expect(p.maxDeviationCm).toBeLessThanOrEqual(0.02);
  }, 60_000);
});
