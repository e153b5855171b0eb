import { describe, expect, it } from 'vitest';
import ref from '../../test-support/trajectory/ruckig.json';
import { centralDiff } from '../../test-support/trajectory/differences';
import { PAPER, armJerk, deg } from '../arm';
import { pathParameter } from './ctraj';
import { PROFILES, PROFILE_TABLE, checkProfile } from './profiles';
import { scurveFixed, scurveOptimal, evalScurve, type ScurveProfile } from './scurve';
import { jtraj, minDuration, scaledJtraj, timeVector, timing, type TrajectoryN } from './index';

/** p, v, a, jerk of a profile at n + 1 evenly spaced times over [0, tf]. */
function sampled(p: ScurveProfile, n: number) {
  const t: number[] = [],
    q: number[] = [],
    v: number[] = [],
    a: number[] = [];
  const out = [0, 0, 0, 0];
  for (let k = 0; k <= n; k++) {
    const tk = (p.tf * k) / n;
    evalScurve(p, k === n ? p.tf : tk, out);
    t.push(tk);
    q.push(out[0]!);
    v.push(out[1]!);
    a.push(out[2]!);
  }
  return { t, q, v, a };
}

function expectWithin(p: ScurveProfile, V: number, A: number, J: number, D: number) {
  const s = sampled(p, 1000);
  const tol = 1e-9;
  expect(Math.max(...s.v.map(Math.abs))).toBeLessThanOrEqual(V * (1 + tol));
  expect(Math.max(...s.a.map(Math.abs))).toBeLessThanOrEqual(A * (1 + tol));
  // Finite differences: of the acceleration (the jerk) within J, of p and v matching v and a.
  const h = p.tf / 1000;
  const jerk = centralDiff(s.t, s.a);
  expect(Math.max(...jerk.map(Math.abs))).toBeLessThanOrEqual(J * (1 + 1e-6));
  const dv = centralDiff(s.t, s.q);
  const dvErr = dv.reduce((m, x, i) => Math.max(m, Math.abs(x - s.v[i + 1]!)), 0);
  expect(dvErr).toBeLessThanOrEqual(J * h * h + 1e-9 * V);
  const da = centralDiff(s.t, s.v);
  const daErr = da.reduce((m, x, i) => Math.max(m, Math.abs(x - s.a[i + 1]!)), 0);
  expect(daErr).toBeLessThanOrEqual(J * h + 1e-9 * A);
  // Arrives where it should, from where it started.
  expect(s.q[s.q.length - 1]!).toBe(p.pf);
  expect(Math.abs(p.pf - p.p0 - D)).toBeLessThanOrEqual(1e-12 * Math.max(1, Math.abs(D)));
  // The integrated phases land on the target too (not only the snapped last sample).
  const end = p.phases.length;
  if (end > 0) {
    const i = end - 1;
    const ph = p.phases[i]!,
      st = p.starts;
    const h2 = ph.dt,
      p1 = st[4 * i + 1]! + h2 * (st[4 * i + 2]! + h2 * (st[4 * i + 3]! / 2 + (h2 * ph.j) / 6));
    expect(Math.abs(p1 - p.pf)).toBeLessThanOrEqual(1e-9 * Math.max(1, Math.abs(D)));
  }
}

describe('the jerk-limited profile', () => {
  it("minimum durations equal Ruckig's (test-support/trajectory/ruckig.json) to 1e-6 s, one axis", () => {
    expect(ref.one.length).toBeGreaterThanOrEqual(20);
    for (const c of ref.one) {
      const p = scurveOptimal(c.p0, c.pf - c.p0, c.v0, c.vf, { V: c.V, A: c.A, J: c.J });
      expect(Math.abs(p.tf - c.duration), c.name).toBeLessThanOrEqual(1e-6);
      // The same through time scaling, with the start and end velocities.
      const r = timing([c.p0], [c.pf], {
        maxSpeed: [c.V],
        maxAccel: [c.A],
        maxJerk: [c.J],
        profile: 'jerk',
        qd0: [c.v0],
        qdf: [c.vf],
      });
      expect(Math.abs(r.tf - c.duration), c.name).toBeLessThanOrEqual(1e-6);
    }
  });

  it("synchronised three-joint moves take Ruckig's synchronised duration to 1e-6 s", () => {
    for (const c of ref.multi) {
      const o = { maxSpeed: c.V, maxAccel: c.A, maxJerk: c.J, profile: 'jerk' as const };
      expect(Math.abs(minDuration(c.p0, c.pf, o) - c.duration), c.name).toBeLessThanOrEqual(1e-6);
    }
  });

  it('every reference case stays within its speed, acceleration and jerk limits (finite differences)', () => {
    for (const c of ref.one) {
      const p = scurveOptimal(c.p0, c.pf - c.p0, c.v0, c.vf, { V: c.V, A: c.A, J: c.J });
      expectWithin(p, c.V, c.A, c.J, c.pf - c.p0);
      expect(p.v0).toBe(c.v0);
      expect(p.vf).toBe(c.vf);
    }
  });

  it('a longer duration is taken exactly, within the limits (the slower joints of a move)', () => {
    for (const c of ref.one) {
      const l = { V: c.V, A: c.A, J: c.J };
      const opt = scurveOptimal(c.p0, c.pf - c.p0, c.v0, c.vf, l);
      for (const k of [1.001, 1.3, 2]) {
        const p = scurveFixed(c.p0, c.pf - c.p0, c.v0, c.vf, l, opt.tf * k);
        // With boundary velocities a much longer time may need another kind of profile.
        if (c.v0 !== 0 || c.vf !== 0) {
          if (!p) continue;
        }
        expect(p, c.name).not.toBeNull();
        expect(Math.abs(p!.tf - opt.tf * k)).toBeLessThanOrEqual(1e-9 * opt.tf);
        expectWithin(p!, c.V, c.A, c.J, c.pf - c.p0);
      }
    }
  });

  it('scaledJtraj: the MG995 arm, every joint arrives together at the 20 ms rate, within every limit', () => {
    const q0 = [0, -0.3, 0.2],
      qf = [deg(120), deg(-100), deg(10)];
    const J = armJerk(PAPER);
    const o = { maxSpeed: PAPER.maxSpeed, maxAccel: PAPER.maxAccel, maxJerk: J, profile: 'jerk' as const };
    const tmin = minDuration(q0, qf, o);
    const tr = scaledJtraj(q0, qf, { ...o, dt: 0.02 });
    const n = tr.t.length;
    const tf = tr.t[n - 1]!;
    expect(tf).toBeGreaterThanOrEqual(tmin);
    expect(tf).toBeLessThan(tmin + 0.02);
    expect(tr.q[n - 1]).toEqual(qf);
    expect(tr.q[0]).toEqual(q0);
    // Every joint is still moving until close to the end: they arrive together.
    for (let j = 0; j < 3; j++) expect(Math.abs(tr.qd[n - 3]![j]!)).toBeGreaterThan(0);
    // Finely sampled (1 ms) to check the jerk by differences.
    const fine = scaledJtraj(q0, qf, { ...o, dt: 0.005 });
    checkLimits(fine, PAPER.maxSpeed, PAPER.maxAccel, J);
  });

  it('scaledJtraj takes start and end velocities for the jerk profile, and refuses them for the others', () => {
    const o = { maxSpeed: [2, 2], maxAccel: [1, 1], maxJerk: [1, 1], dt: 0.01 };
    const tr = scaledJtraj([0, 0], [5, 2], { ...o, profile: 'jerk', qd0: [1, 0], qdf: [0, 0.5] });
    expect(tr.qd[0]).toEqual([1, 0]);
    expect(tr.qd[tr.qd.length - 1]).toEqual([0, 0.5]);
    checkLimits(tr, o.maxSpeed, o.maxAccel, o.maxJerk);
    expect(() =>
      scaledJtraj([0], [1], { ...o, maxSpeed: [1], maxAccel: [1], profile: 'lspb', qd0: [1] }),
    ).toThrow(/qd0 cannot be given to a 'lspb' move timed to the limits/);
    const one = { maxSpeed: [1], maxAccel: [1], maxJerk: [1] };
    expect(() => scaledJtraj([0], [1], { ...one, profile: 'jerk', qd0: [3] })).toThrow(
      /qd0\[0\] must lie within the joint's speed limit/,
    );
    expect(() => minDuration([0], [1], { maxSpeed: [1], maxAccel: [1], profile: 'jerk' })).toThrow(/maxJerk/);
  });

  it('jtraj with a given duration: the normalised S-curve, rest to rest, every joint together', () => {
    const t = timeVector(2, 2001);
    const tr = jtraj([0, 1, 2], [1, -1, 2], t, { profile: 'jerk' });
    expect(tr.q[2000]).toEqual([1, -1, 2]);
    expect(tr.qd[0]!.map(Math.abs)).toEqual([0, 0, 0]);
    expect(tr.qd[2000]!.map(Math.abs)).toEqual([0, 0, 0]);
    // s: peak speed 1.5 / tf, peak acceleration 6.75 / tf^2, jerk 60.75 / tf^3 (UNIT_SCURVE).
    checkLimits(
      tr,
      [1.5 / 2 + 1e-12, 3 / 2 + 1e-12, 1e-12],
      [6.75 / 4, 13.5 / 4, 1e-12],
      [60.75 / 8, 121.5 / 8, 1e-9],
    );
    expect(() => jtraj([0], [1], t, { profile: 'jerk', qd0: [1] })).toThrow(
      /qd0 applies to the cubic and quintic profiles only, not 'jerk'/,
    );
  });
});

describe('the profile table', () => {
  it('lists every profile once, in the page order, with the fields it needs', () => {
    expect(PROFILES).toEqual(['cubic', 'quintic', 'lspb', 'jerk']);
    expect(Object.keys(PROFILE_TABLE)).toEqual([...PROFILES]);
    expect(PROFILE_TABLE.lspb.fields).toEqual(['V']);
    expect(PROFILE_TABLE.jerk.limits).toContain('jerk');
  });
  it('every path shape goes from 0 to 1 at rest', () => {
    const t = timeVector(1, 101);
    for (const p of PROFILES) {
      const s = pathParameter(t, p);
      expect(s.q[0]).toBe(0);
      expect(s.q[100]).toBe(1);
      expect(Math.abs(s.qd[0]!)).toBeLessThan(1e-12);
      expect(Math.abs(s.qd[100]!)).toBeLessThan(1e-12);
    }
  });
  it('an unknown profile name is an error everywhere, never another profile', () => {
    const t = timeVector(1, 11);
    const bad = 'septic' as never;
    const msg = /profile must be one of cubic, quintic, lspb, jerk, got "septic"/;
    // The path parameter of a Cartesian line used to run an unknown name as LSPB.
    expect(() => pathParameter(t, bad)).toThrow(msg);
    expect(() => jtraj([0], [1], t, { profile: bad })).toThrow(msg);
    expect(() => timing([0], [1], { maxSpeed: [1], maxAccel: [1], profile: bad })).toThrow(msg);
    expect(() => scaledJtraj([0], [1], { maxSpeed: [1], maxAccel: [1], profile: bad })).toThrow(msg);
    expect(() => checkProfile('toString')).toThrow(/got "toString"/);
  });
});

/** Speeds, accelerations and (by differences of the acceleration) jerks of every joint within limits. */
function checkLimits(tr: TrajectoryN, V: readonly number[], A: readonly number[], J: readonly number[]) {
  for (let j = 0; j < V.length; j++) {
    const qd = tr.qd.map((r) => r[j]!),
      qdd = tr.qdd.map((r) => r[j]!);
    expect(Math.max(...qd.map(Math.abs))).toBeLessThanOrEqual(V[j]! * (1 + 1e-9));
    expect(Math.max(...qdd.map(Math.abs))).toBeLessThanOrEqual(A[j]! * (1 + 1e-9));
    const jerk = centralDiff(tr.t, qdd);
    expect(Math.max(...jerk.map(Math.abs))).toBeLessThanOrEqual(J[j]! * (1 + 1e-6));
  }
}
