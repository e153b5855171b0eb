/** The stream's own bound: how long one plan may stream, checked before any line is built. */
import { describe, expect, it } from 'vitest';
import type { MotionPlan } from '../connection/types';
import { MAX_STREAM_S, planLines } from './streamer';

const LIMITS = [0, 1, 2].map(() => ({ min: -18000, max: 18000, vmax: 60000 }));
const still = (n: number, periodS: number): MotionPlan => ({
  periodS,
  setpoints: Array.from({ length: n }, () => ({ q: [0, 0, 0] as const, pen: 'up' as const })),
});

describe('planLines: a stream lasts at most an hour', () => {
  it('an hour of setpoints is sent; a period more is refused with the figures', () => {
    expect(MAX_STREAM_S).toBe(3600);
    const hour = planLines(still(3601, 1), LIMITS);
    expect(typeof hour === 'string' ? hour : hour.lines.length).toBe(3601);
    expect(planLines(still(3602, 1), LIMITS)).toBe(
      'the plan would stream for 3601 s (3602 setpoints at 1000 ms); a stream may last at most 3600 s (one hour)',
    );
  });
  it('a plan of a billion setpoints is refused before any is read', () => {
    const huge = { periodS: 0.005, setpoints: new Array(1e9) } as unknown as MotionPlan;
    expect(planLines(huge, LIMITS)).toMatch(
      /^the plan would stream for 5000000 s \(1000000000 setpoints at 5 ms\)/,
    );
  });
});
