import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, PAPER_PEN_HOLDER, deg } from '../arm/index';
import { sampleWorkspace, solve } from './index';

describe('sampleWorkspace', () => {
  it('lays a symmetric grid over the full reach with 0 on it', () => {
    const g = sampleWorkspace(PAPER, 0);
    expect(g.nx).toBe(87); // ceil(21.3 / 0.5) = 43 on each side of 0
    expect(g.ny).toBe(87);
    expect(g.xs[43]).toBe(0);
    expect(g.xs[0]).toBe(-21.5);
    expect(g.xs[86]).toBe(21.5);
    expect(g.reachable).toHaveLength(87 * 87);
    expect(g.count).toBe(g.reachable.reduce((a, b) => a + b, 0));
  });
  it('marks exactly the cells where solve() finds a solution within limits', () => {
    fc.assert(
      fc.property(
        fc.constantFrom(PAPER, PAPER_PEN_HOLDER),
        fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }),
        (arm, phi) => {
          const g = sampleWorkspace(arm, phi, { resolutionCm: 1 });
          for (let j = 0; j < g.ny; j++) {
            for (let i = 0; i < g.nx; i++) {
              const s = solve(arm, { x: g.xs[i]!, y: g.ys[j]!, phi });
              const k = j * g.nx + i;
              if ((g.reachable[k] === 1) !== s.ok) return false;
              if (g.reachable[k] === 1 && g.geometric[k] !== 1) return false;
              if ((g.geometric[k] === 1) !== s.result.reachable) return false;
            }
          }
          return true;
        },
      ),
      { numRuns: 10 },
    );
  });
  it('contains the paper goal poses at their phi', () => {
    for (const [x, y, phiDeg] of [
      [12, 10, 90],
      [16, 10, 45],
      [10, 10, 45],
    ] as const) {
      const g = sampleWorkspace(PAPER, deg(phiDeg));
      const i = g.xs.indexOf(x),
        j = g.ys.indexOf(y);
      expect(g.reachable[j * g.nx + i]).toBe(1);
    }
  });
  it('validates phi and the resolution', () => {
    expect(() => sampleWorkspace(PAPER, NaN)).toThrow(/phi must be a finite angle in radians, got NaN/);
    expect(() => sampleWorkspace(PAPER, 0, { resolutionCm: 0 })).toThrow(
      /resolutionCm must be a grid spacing in cm from 0.05 to 10, got 0/,
    );
  });
});
