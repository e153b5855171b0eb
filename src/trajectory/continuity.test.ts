/** The jump check of a Cartesian path looks between samples: it does not depend on the sampling. */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, deg, type ArmModel, type Pose } from '../arm';
import { ctraj, timeVector } from './index';

/** The paper's links, every joint free over a whole turn [-180, 180] deg. */
const FREE: ArmModel = {
  ...PAPER,
  name: 'free joints',
  limits: [
    [-Math.PI, Math.PI],
    [-Math.PI, Math.PI],
    [-Math.PI, Math.PI],
  ],
};
const FROM = { current: [0, -2, 0] as const };

describe('the jump check between samples', () => {
  const a: Pose = { x: 1, y: 2, phi: deg(180) };
  const b: Pose = { x: -1, y: -2, phi: deg(180) };

  it('three samples from (1, 2) to (-1, -2) follow the line: every pose right, no jump', () => {
    // Past the base the joints turn a long way between coarse samples (theta1 by 69 deg), yet the
    // solution is continuous along the line; the old check (one step against the joint rates)
    // refused it as a jump.
    const coarse = ctraj(FREE, a, b, timeVector(2, 3), FROM);
    const fine = ctraj(FREE, a, b, timeVector(2, 1001), FROM);
    expect(coarse.ok && fine.ok).toBe(true);
    if (!coarse.ok || !fine.ok) return;
    for (const [k, kf] of [
      [0, 0],
      [1, 500],
      [2, 1000],
    ] as const) {
      for (let j = 0; j < 3; j++) expect(coarse.q[k]![j]).toBeCloseTo(fine.q[kf]![j]!, 12);
    }
    expect(Math.abs(coarse.q[1]![0]! - coarse.q[0]![0]!)).toBeGreaterThan(deg(60));
  });

  it('a joint wrapping through its stops is a jump at every sampling, found at the same pen position', () => {
    // phi = 0: theta1 reaches 180 deg on the way and would have to come round to -180.
    const where = new Set<string>();
    for (const n of [3, 5, 101, 1001]) {
      const r = ctraj(FREE, { ...a, phi: 0 }, { ...b, phi: 0 }, timeVector(2, n), FROM);
      expect(r.ok).toBe(false);
      if (r.ok) continue;
      expect(r.kind).toBe('jump');
      expect(r.reason).toMatch(
        /would make the joints jump between samples \d+ and \d+ .*theta1 from 180 deg to -180 deg/,
      );
      where.add(/with the pen at (\([^)]*\) cm)/.exec(r.reason)![1]!);
    }
    expect([...where]).toEqual(['(0.28, 0.57) cm']);
  });

  it('a pose between two samples outside the workspace is found, not skipped', () => {
    // phi = -90 deg: the wrist passes through the inner hole (r < |a1 - a2| = 0.7 cm) between
    // samples that are themselves reachable.
    const r = ctraj(FREE, { ...a, phi: deg(-90) }, { ...b, phi: deg(-90) }, timeVector(2, 3), FROM);
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.kind).toBe('unreachable');
    expect(r.reason).toMatch(
      /leaves the workspace between samples 1 and 2 .*pen at \(-0.16, -0.32\) cm.*inside the inner hole/,
    );
  });

  it('property: a line that is followed at 201 samples is followed the same at fewer, or refused for a pose between them, never as a jump', () => {
    const coord = fc.double({ min: -20, max: 20, noNaN: true });
    const ang = fc.double({ min: -Math.PI, max: Math.PI, noNaN: true });
    const pose = fc.record({ x: coord, y: coord, phi: ang });
    fc.assert(
      fc.property(pose, pose, fc.constantFrom(3, 5, 11, 26, 51), (p0, p1, n) => {
        const fine = ctraj(FREE, p0, p1, timeVector(2, 201), FROM);
        if (!fine.ok) return true;
        const coarse = ctraj(FREE, p0, p1, timeVector(2, n), FROM);
        if (!coarse.ok) return coarse.kind !== 'jump';
        const stride = 200 / (n - 1);
        return coarse.q.every((row, k) => row.every((v, j) => Math.abs(v - fine.q[k * stride]![j]!) <= 1e-9));
      }),
      { numRuns: 300 },
    );
  });
});
