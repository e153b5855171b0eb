import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { InputError } from '../errors';
import { cubic, lspb, lspbProfile, quintic, time, timeVector, trapezoidal, type Trajectory1 } from './index';
import { centralDiff } from '../../test-support/trajectory/differences';

const T50 = timeVector(50, 101);

describe('time helpers', () => {
  it('time(tf, dt) starts at 0, steps by dt and ends exactly at tf', () => {
    const t = time(1, 0.02);
    expect(t).toHaveLength(51);
    expect(t[0]).toBe(0);
    expect(t[50]).toBe(1);
    expect(t[25]).toBeCloseTo(0.5, 15);
    const u = time(0.05, 0.02);
    expect(u).toEqual([0, 0.02, 0.04, 0.05]);
  });
  it('timeVector(tf, n) gives n samples from 0 to exactly tf', () => {
    const t = timeVector(3, 7);
    expect(t).toHaveLength(7);
    expect(t[0]).toBe(0);
    expect(t[6]).toBe(3);
    expect(t[2]).toBe(1);
  });
  it('rejects bad durations, periods and counts with the allowed range', () => {
    expect(() => time(0, 0.02)).toThrow(/tf must be a positive finite number in s, got 0/);
    expect(() => time(1, NaN)).toThrow(/dt must be a positive/);
    expect(() => timeVector(1, 1)).toThrow(/from 2 to 60001, got 1/);
    expect(() => timeVector(-1, 5)).toThrow(InputError);
  });
});

describe('time vector validation (every generator)', () => {
  const gens: [string, (t: number[]) => unknown][] = [
    ['cubic', (t) => cubic(0, 1, t)],
    ['quintic', (t) => quintic(0, 1, t)],
    ['lspb', (t) => lspb(0, 1, t)],
  ];
  for (const [name, g] of gens) {
    it(`${name}: says what is allowed`, () => {
      expect(() => g([0])).toThrow(/at least 2 samples/);
      expect(() => g([0.1, 0.5, 1])).toThrow(/must start at 0 s, got t\[0\] = 0.1/);
      expect(() => g([0, 0.5, 0.4, 1])).toThrow(/strictly increasing, got t\[2\] = 0.4 after t\[1\] = 0.5/);
      expect(() => g([0, 0])).toThrow(/strictly increasing/);
      expect(() => g([0, NaN, 1])).toThrow(/t\[1\] must be a finite time/);
      expect(() => g(5 as unknown as number[])).toThrow(/array of sample times/);
    });
  }
  it('rejects non-finite boundary values, naming the field', () => {
    expect(() => quintic(NaN, 1, T50)).toThrow(/q0 must be a finite number, got NaN/);
    expect(() => cubic(0, Infinity, T50)).toThrow(/qf must be/);
    expect(() => quintic(0, 1, T50, { qdd0: NaN })).toThrow(/qdd0/);
    expect(() => lspb(0, 1, T50, { V: NaN })).toThrow(/V must be a finite velocity/);
    try {
      cubic(0, 1, T50, { qd0: Number.NaN });
    } catch (e) {
      expect(e).toBeInstanceOf(InputError);
      expect((e as InputError).field).toBe('qd0');
    }
  });
});

function expectBoundary(tr: Trajectory1, q0: number, qf: number, v0 = 0, vf = 0) {
  const n = tr.t.length;
  expect(tr.q[0]).toBe(q0);
  expect(tr.q[n - 1]).toBe(qf);
  expect(tr.qd[0]).toBe(v0);
  expect(tr.qd[n - 1]).toBe(vf);
}

describe('cubic', () => {
  it('meets position and velocity at both ends; the midpoint of a rest-to-rest move is halfway', () => {
    const tr = cubic(0, 1, T50);
    expectBoundary(tr, 0, 1);
    expect(tr.q[50]).toBeCloseTo(0.5, 15);
    expect(Math.max(...tr.qd)).toBeCloseTo(1.5 / 50, 15); // peak 1.5 D / T at mid-time
    expect(tr.qdd[0]).toBeCloseTo(6 / 2500, 15); // 6 D / T^2 at the ends
    expect(tr.source).toBe('cubic');
  });
  it('with boundary velocities', () => {
    expectBoundary(cubic(0, 1, T50, { qd0: 0.5, qdf: -0.1 }), 0, 1, 0.5, -0.1);
  });
});

describe('quintic', () => {
  it('Fig 6: tf 50 s, 0 -> 1: zero velocity and acceleration at both ends, peak 15/8 D/T', () => {
    const tr = quintic(0, 1, T50);
    expectBoundary(tr, 0, 1);
    expect(tr.qdd[0]).toBe(0);
    expect(tr.qdd[100]).toBe(0);
    expect(tr.qd[50]).toBeCloseTo(15 / 8 / 50, 15);
  });
  it('Fig 7: v0 = 0.5 overshoots and comes back', () => {
    const tr = quintic(0, 1, T50, { qd0: 0.5 });
    expectBoundary(tr, 0, 1, 0.5, 0);
    expect(Math.max(...tr.q)).toBeGreaterThan(1);
  });
  it('with boundary accelerations', () => {
    const tr = quintic(1, -2, timeVector(2, 41), { qd0: 1, qdf: 0.5, qdd0: -3, qddf: 2 });
    expectBoundary(tr, 1, -2, 1, 0.5);
    expect(tr.qdd[0]).toBe(-3);
    expect(tr.qdd[40]).toBe(2);
  });
  it('stays accurate at the longest and shortest durations allowed (300 s and 5 ms)', () => {
    const long = quintic(1, 2, timeVector(300, 5));
    expect(long.q[2]).toBeCloseTo(1.5, 14);
    expect(long.qd[2]).toBeCloseTo(1.875 / 300, 14);
    const short = quintic(1, 2, timeVector(0.005, 5));
    expect(short.qd[2]).toBeCloseTo(1.875 / 0.005, 9);
  });
});

describe('lspb / trapezoidal', () => {
  it('is exported under both names', () => {
    expect(trapezoidal).toBe(lspb);
  });
  it('Fig 8: default V = 1.5 D/T gives tb = T/3 and the three phases', () => {
    const tr = lspb(0, 1, T50);
    expectBoundary(tr, 0, 1);
    expect(tr.V).toBeCloseTo(0.03, 15);
    expect(tr.blendTime).toBeCloseTo(50 / 3, 12);
    expect(tr.phases!.map((p) => p.name)).toEqual(['accel', 'cruise', 'decel']);
    expect(tr.phases![1]!.t0).toBeCloseTo(50 / 3, 12);
    expect(tr.phases![2]!.t1).toBe(50);
  });
  it('Fig 9: V = 0.025 and 0.035 both valid; a faster cruise needs longer, gentler blends', () => {
    const slow = lspb(0, 1, T50, { V: 0.025 });
    const fast = lspb(0, 1, T50, { V: 0.035 });
    expect(slow.blendTime).toBeCloseTo(10, 12);
    expect(fast.blendTime).toBeCloseTo(50 - 1 / 0.035, 12);
    expect(Math.max(...slow.qdd)).toBeCloseTo(0.025 / 10, 15);
    expect(Math.max(...fast.qdd)).toBeLessThan(Math.max(...slow.qdd));
    expectBoundary(slow, 0, 1);
    expectBoundary(fast, 0, 1);
  });
  it('V outside [|D|/T, 2|D|/T] throws an InputError that gives the range', () => {
    expect(() => lspb(0, 1, T50, { V: 0.01 })).toThrow(
      /V must lie in \[0.02, 0.04\] per second.*got 0.01: too slow/,
    );
    expect(() => lspb(0, 1, T50, { V: 0.05 })).toThrow(/\[0.02, 0.04\].*got 0.05: the blends would overlap/);
    expect(() => lspb(0, 1, T50, { V: 0.05 })).toThrow(InputError);
  });
  it('V at the lower bound: constant velocity, no division by zero (the toolbox gives NaN at t = 0)', () => {
    const tr = lspb(0, 1, T50, { V: 0.02 });
    expect(tr.blendTime).toBe(0);
    expectBoundary(tr, 0, 1);
    for (const x of [...tr.q, ...tr.qd, ...tr.qdd]) expect(Number.isFinite(x)).toBe(true);
    expect(tr.qd.slice(1, -1).every((v) => v === 0.02)).toBe(true);
    expect(tr.q[50]).toBeCloseTo(0.5, 15);
    expect(tr.phases!.map((p) => p.name)).toEqual(['cruise']);
  });
  it('V at the upper bound: a triangle, peak velocity 2D/T at mid-time, no cruise phase', () => {
    const tr = lspb(0, 1, T50, { V: 0.04 });
    expect(tr.blendTime).toBe(25);
    expect(tr.qd[50]).toBeCloseTo(0.04, 15);
    expect(tr.phases!.map((p) => p.name)).toEqual(['accel', 'decel']);
    expectBoundary(tr, 0, 1);
  });
  it('uses |V| sign(qf - q0), so the sign of V does not matter', () => {
    const a = lspb(2, -1, timeVector(1.5, 31), { V: -2.5 });
    const b = lspb(2, -1, timeVector(1.5, 31), { V: 2.5 });
    expect(a.q).toEqual(b.q);
    expect(a.V).toBe(-2.5);
  });
  it('q0 = qf is a valid motionless trajectory, whatever V', () => {
    for (const V of [undefined, 0, 3]) {
      const tr = lspb(0.7, 0.7, timeVector(2, 5), V === undefined ? {} : { V });
      expect(tr.q).toEqual([0.7, 0.7, 0.7, 0.7, 0.7]);
      expect(tr.qd.every((v) => v === 0) && tr.qdd.every((v) => v === 0)).toBe(true);
      expect(tr.phases).toEqual([]);
    }
  });
});

// ---------------------------------------------------------------------------------------------
// Properties

const value = fc.double({ min: -5, max: 5, noNaN: true });
const duration = fc.double({ min: 0.05, max: 100, noNaN: true });
const samples = fc.integer({ min: 2, max: 300 });

describe('properties', () => {
  it('boundary conditions are met exactly (cubic, quintic, lspb)', () => {
    fc.assert(
      fc.property(value, value, value, value, duration, samples, (q0, qf, v0, vf, tf, n) => {
        const t = timeVector(tf, n);
        expectBoundary(cubic(q0, qf, t, { qd0: v0, qdf: vf }), q0, qf, v0, vf);
        const qu = quintic(q0, qf, t, { qd0: v0, qdf: vf, qdd0: vf, qddf: v0 });
        expectBoundary(qu, q0, qf, v0, vf);
        expect(qu.qdd[0]).toBe(vf);
        expect(qu.qdd[n - 1]).toBe(v0);
        expectBoundary(lspb(q0, qf, t), q0, qf);
      }),
    );
  });

  it('lspb: any V in [|D|/T, 2|D|/T] works, bounds included, and reaches qf with finite values', () => {
    fc.assert(
      fc.property(value, value, duration, fc.double({ min: 0, max: 1, noNaN: true }), (q0, qf, tf, u) => {
        const D = Math.abs(qf - q0);
        const V = (D / tf) * (1 + u); // u = 0 and u = 1 are the bounds
        const tr = lspb(q0, qf, timeVector(tf, 51), { V });
        expectBoundary(tr, q0, qf);
        const p = lspbProfile(q0, qf, tf, V);
        expect(p.tb).toBeGreaterThanOrEqual(0);
        expect(p.tb).toBeLessThanOrEqual(tf / 2);
        expect([...tr.q, ...tr.qd, ...tr.qdd].every(Number.isFinite)).toBe(true);
        // The cruise speed never exceeds |V| and the position never overshoots.
        const lo = Math.min(q0, qf) - 1e-12 * (1 + D);
        const hi = Math.max(q0, qf) + 1e-12 * (1 + D);
        expect(tr.q.every((x) => x >= lo && x <= hi)).toBe(true);
        expect(Math.max(...tr.qd.map(Math.abs))).toBeLessThanOrEqual(V * (1 + 1e-12));
      }),
    );
  });

  it('qd and qdd agree with finite differences of q and qd (cubic, quintic, lspb)', () => {
    fc.assert(
      fc.property(
        value,
        value,
        value,
        value,
        fc.double({ min: 0.5, max: 20, noNaN: true }),
        (q0, qf, v0, vf, tf) => {
          const n = 2001;
          const t = timeVector(tf, n);
          const h = tf / (n - 1);
          const scale = 1 + Math.abs(qf - q0) + Math.abs(v0 * tf) + Math.abs(vf * tf);
          for (const tr of [
            cubic(q0, qf, t, { qd0: v0, qdf: vf }),
            quintic(q0, qf, t, { qd0: v0, qdf: vf }),
            lspb(q0, qf, t, { V: (1.3 * (qf - q0)) / tf }),
          ]) {
            const dq = centralDiff(t, tr.q);
            const dqd = centralDiff(t, tr.qd);
            let errV = 0;
            let errA = 0;
            for (let k = 1; k < n - 1; k++) {
              // Central differences are O(h^2) for smooth profiles; the lspb acceleration steps at the
              // blend boundaries, so the samples next to a phase change are left out there.
              const near = (tr.phases ?? []).some(
                (p) => Math.abs(t[k]! - p.t0) <= 1.01 * h || Math.abs(t[k]! - p.t1) <= 1.01 * h,
              );
              if (near) continue;
              errV = Math.max(errV, Math.abs(dq[k - 1]! - tr.qd[k]!));
              errA = Math.max(errA, Math.abs(dqd[k - 1]! - tr.qdd[k]!));
            }
            expect(errV).toBeLessThan((scale / tf) * 1e-5);
            expect(errA).toBeLessThan((scale / (tf * tf)) * 1e-4);
          }
        },
      ),
      { numRuns: 40 },
    );
  });
});
