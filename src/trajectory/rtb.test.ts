/**
 * Cross-check against Peter Corke's Robotics Toolbox for Python: test-support/trajectory/rtb.json
 * holds its outputs for the same inputs (regenerate with scripts/rtb/make_fixture.py; this test needs no Python).
 * The issue asks for agreement to 1e-9; the measured agreement is far tighter and asserted here.
 */
import { describe, expect, it } from 'vitest';
import { InputError } from '../errors';
import fixture from '../../test-support/trajectory/rtb.json';
import { MIN_PERIOD_S, jtraj, lspb, quintic } from './index';

/** Asserted agreement with the toolbox, absolute (values are O(1) rad or rad/s here). */
const TOL = 1e-12;

type Scalar = {
  name: string;
  q0: number;
  qf: number;
  t: number[];
  qd0?: number;
  qdf?: number;
  V?: number;
  q?: (number | null)[];
  qd?: (number | null)[];
  qdd?: (number | null)[];
  tblend?: number | null;
  error?: string;
};

function maxDiff(a: readonly number[], b: readonly (number | null)[]): number {
  expect(a).toHaveLength(b.length);
  let m = 0;
  a.forEach((x, i) => {
    const y = b[i];
    if (y !== null && y !== undefined) m = Math.max(m, Math.abs(x - y));
  });
  return m;
}

describe('Robotics Toolbox fixture', () => {
  it('was made by the toolbox', () => {
    expect(fixture.toolbox).toMatch(/roboticstoolbox-python \d/);
  });

  describe('quintic', () => {
    for (const c of fixture.quintic as Scalar[]) {
      const tf = c.t[c.t.length - 1]!;
      if (tf < MIN_PERIOD_S) {
        // A documented difference: Arm3R plans nothing shorter than the firmware's shortest stream
        // period (src/trajectory/bounds.ts), so the toolbox's 1 ms case is refused with the bound.
        // Its 1000 s case is computed: the library bounds samples, not durations.
        it(`${c.name}: refused with the shortest duration (${MIN_PERIOD_S} s)`, () => {
          expect(() => quintic(c.q0, c.qf, c.t)).toThrow(/t must last at least 0.005 s/);
        });
        continue;
      }
      it(`${c.name}: q, qd, qdd within ${TOL}`, () => {
        const tr = quintic(c.q0, c.qf, c.t, { qd0: c.qd0 ?? 0, qdf: c.qdf ?? 0 });
        // Velocities of the 1 ms case are ~1e3 per second: compare relative to their size.
        const s = Math.max(1, ...c.qd!.map((v) => Math.abs(v!)));
        const s2 = Math.max(1, ...c.qdd!.map((v) => Math.abs(v!)));
        expect(maxDiff(tr.q, c.q!)).toBeLessThan(TOL);
        expect(maxDiff(tr.qd, c.qd!) / s).toBeLessThan(TOL);
        expect(maxDiff(tr.qdd, c.qdd!) / s2).toBeLessThan(TOL);
      });
    }
  });

  describe('trapezoidal', () => {
    for (const c of fixture.trapezoidal as Scalar[]) {
      const opts = c.V === undefined ? {} : { V: c.V };
      if (c.error) {
        it(`${c.name}: the toolbox says "${c.error}"; Arm3R says which range is allowed`, () => {
          expect(() => lspb(c.q0, c.qf, c.t, opts)).toThrow(InputError);
          expect(() => lspb(c.q0, c.qf, c.t, opts)).toThrow(/V must lie in \[0.02, 0.04\]/);
        });
        continue;
      }
      it(`${c.name}: q, qd, qdd and blend time within ${TOL}`, () => {
        const tr = lspb(c.q0, c.qf, c.t, opts);
        const hasNaN = [...c.q!, ...c.qd!, ...c.qdd!].some((v) => v === null);
        const n = c.t.length;
        if (hasNaN) {
          // The toolbox divides by zero at the lower bound V = D/T (tb = 0): NaN at t = 0, and at
          // t = tf it reports the cruise velocity. Arm3R keeps rest-to-rest: qd = 0 at both ends.
          expect(c.q![0]).toBeNull();
          expect(tr.q[0]).toBe(c.q0);
          expect(tr.qd[0]).toBe(0);
          expect(c.qd![n - 1]).toBe(c.V);
          expect(tr.qd[n - 1]).toBe(0);
        }
        const inner = (a: readonly (number | null)[]) => (hasNaN ? a.slice(1, -1) : a);
        expect(maxDiff(inner(tr.q) as number[], inner(c.q!))).toBeLessThan(TOL);
        expect(maxDiff(inner(tr.qd) as number[], inner(c.qd!))).toBeLessThan(TOL);
        // At tb = 0 the toolbox's acceleration is +-inf/NaN where Arm3R reports 0 (see evalLspb).
        if (!hasNaN) expect(maxDiff(tr.qdd, c.qdd!)).toBeLessThan(TOL);
        if (c.tblend !== undefined && c.tblend !== null) expect(tr.blendTime).toBeCloseTo(c.tblend, 12);
      });
    }
  });

  describe('jtraj', () => {
    for (const c of fixture.jtraj as {
      name: string;
      q0: number[];
      qf: number[];
      t: number[];
      qd0?: number[];
      qd1?: number[];
      q: number[][];
      qd: number[][];
      qdd: number[][];
    }[]) {
      it(`${c.name}: q, qd, qdd within ${TOL}`, () => {
        const tr = jtraj(c.q0, c.qf, c.t, {
          ...(c.qd0 ? { qd0: c.qd0 } : {}),
          ...(c.qd1 ? { qdf: c.qd1 } : {}),
        });
        expect(maxDiff(tr.q.flat(), c.q.flat())).toBeLessThan(TOL);
        expect(maxDiff(tr.qd.flat(), c.qd.flat())).toBeLessThan(TOL);
        expect(maxDiff(tr.qdd.flat(), c.qdd.flat())).toBeLessThan(TOL);
      });
    }
  });
});
