import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, deg, type Pose } from '../arm';
import { forward } from '../kinematics';
import fixture from '../../test-support/trajectory/rtb.json';
import { viaPath, viaPathCartesian } from './index';
import { centralDiff, maxAbsDiff } from '../../test-support/trajectory/differences';

const VIAS = fixture.mstraj.via as number[][];

describe('viaPath', () => {
  it('starts and ends exactly at rest; arrive, segment times and tf are whole periods', () => {
    const p = viaPath(VIAS, { dt: 0.05, tacc: 0.4, qdmax: [1, 0.8] });
    const n = p.t.length;
    expect(p.q[0]).toEqual(VIAS[0]);
    expect(p.q[n - 1]).toEqual(VIAS[3]);
    expect(p.qd[0]).toEqual([0, 0]);
    expect(p.qd[n - 1]).toEqual([0, 0]);
    expect(p.tacc).toBeCloseTo(0.4, 12);
    // Segment 0: max(|1 - 0| / 1, |0.5| / 0.8) = 1 s; 1: max(0.5, 1/0.8) = 1.25 s; 2: max(1, 0.625) = 1 s.
    expect(p.segmentTimes.map((x) => +x.toFixed(9))).toEqual([1, 1.25, 1]);
    expect(p.arrive.map((x) => +x.toFixed(9))).toEqual([0.2, 1.2, 2.45, 3.45]);
    expect(p.t[n - 1]).toBeCloseTo(3.65, 12);
    for (let k = 1; k < n; k++) expect(p.t[k]! - p.t[k - 1]!).toBeCloseTo(0.05, 12);
    expect(p.phases!.filter((ph) => ph.name === 'blend')).toHaveLength(4);
  });

  it('never exceeds qdmax, where the toolbox mstraj overshoots it by ~20 % (fixture)', () => {
    const qdmax = fixture.mstraj.qdmax;
    const tb = (fixture.mstraj.qd as number[][]).reduce(
      (m, r) => Math.max(m, Math.abs(r[0]!) / qdmax[0]!),
      0,
    );
    expect(tb).toBeGreaterThan(1.15); // the toolbox's first blend: 1.198 for qdmax 1
    const p = viaPath(VIAS, { dt: 0.05, tacc: 0.4, qdmax });
    for (const r of p.qd)
      r.forEach((v, j) => expect(Math.abs(v)).toBeLessThanOrEqual(qdmax[j]! * (1 + 1e-12)));
  });

  it('with tacc = 0 it is the toolbox mstraj (fixture, 1e-12), whose time stamps lag its samples by dt', () => {
    const ref = fixture.mstrajNoBlend;
    const p = viaPath(ref.via, { dt: ref.dt, tacc: 0, qdmax: ref.qdmax });
    // The toolbox leaves out the start sample yet stamps its first sample t = 0: its row k is
    // the state at (k + 1) dt, our row k + 1.
    expect(p.t).toHaveLength(ref.q.length + 1);
    expect(maxAbsDiff(p.q.slice(1).flat(), ref.q.flat())).toBeLessThan(1e-12);
    expect(maxAbsDiff(p.qd.slice(1, -1).flat(), ref.qd.slice(0, -1).flat())).toBeLessThan(1e-12);
    // Its arrive lists the via points after the start; ours includes the start (t = 0).
    expect(maxAbsDiff(p.arrive.slice(1), ref.arrive)).toBeLessThan(1e-12);
  });

  it('cuts the corners by the documented miss distance; tacc = 0 passes through every via exactly', () => {
    const p = viaPath(VIAS, { dt: 0.01, tacc: 0.4, qdmax: [1, 0.8] });
    for (let k = 1; k < VIAS.length - 1; k++) {
      const i = Math.round(p.arrive[k]! / 0.01);
      const dev = Math.max(...VIAS[k]!.map((v, j) => Math.abs(p.q[i]![j]! - v)));
      expect(dev).toBeCloseTo(p.miss[k]!, 9);
      expect(dev).toBeGreaterThan(0.01);
    }
    const exact = viaPath(VIAS, { dt: 0.01, qdmax: [1, 0.8] });
    expect(exact.miss).toEqual([0, 0, 0, 0]);
    for (let k = 0; k < VIAS.length; k++) {
      const i = Math.round(exact.arrive[k]! / 0.01);
      VIAS[k]!.forEach((v, j) => expect(exact.q[i]![j]!).toBeCloseTo(v, 12));
    }
  });

  it('parabolic blends: constant acceleration dv / tacc, larger miss (1/8 dv tacc)', () => {
    const p = viaPath(VIAS, { dt: 0.01, tacc: 0.4, qdmax: [1, 0.8], blend: 'parabolic' });
    const q = viaPath(VIAS, { dt: 0.01, tacc: 0.4, qdmax: [1, 0.8] });
    expect(p.miss[1]! / q.miss[1]!).toBeCloseTo(4 / 3, 12);
  });

  it('tsegment instead of qdmax', () => {
    const p = viaPath(VIAS, { dt: 0.1, tacc: 0.2, tsegment: [1, 2, 1] });
    expect(p.segmentTimes.map((x) => +x.toFixed(9))).toEqual([1, 2, 1]);
    expect(p.t[p.t.length - 1]).toBeCloseTo(4.2, 12);
  });

  it('validates with messages that say what is allowed', () => {
    expect(() => viaPath([[0, 0]], { qdmax: 1 })).toThrow(/at least 2 points/);
    expect(() => viaPath([[0, 0], [1]], { qdmax: 1 })).toThrow(/vias\[1\] must have 2 elements/);
    expect(() => viaPath([[0], [NaN]], { qdmax: 1 })).toThrow(/vias\[1\]\[0\] must be a finite number/);
    expect(() => viaPath(VIAS, {})).toThrow(/exactly one of qdmax .* or tsegment/);
    expect(() => viaPath(VIAS, { qdmax: 1, tsegment: [1, 1, 1] })).toThrow(/exactly one/);
    expect(() => viaPath(VIAS, { qdmax: [1, 0] })).toThrow(/qdmax\[1\] must be a positive finite number/);
    expect(() => viaPath(VIAS, { tsegment: [1, 1] })).toThrow(/tsegment must have 3 elements/);
    expect(() => viaPath(VIAS, { qdmax: 1, tacc: -1 })).toThrow(
      /tacc must be a blend time in seconds >= 0, got -1/,
    );
    expect(() => viaPath(VIAS, { qdmax: 1, dt: 0 })).toThrow(
      /dt must be a sample period from 0.005 s to 1 s/,
    );
    expect(() => viaPath(VIAS, { qdmax: 1, blend: 'cubic' as never })).toThrow(
      /blend must be 'quintic' or 'parabolic'/,
    );
  });

  it('property: speed and acceleration limits hold at every sample; qd, qdd match finite differences', () => {
    const point = fc.tuple(
      fc.double({ min: -2, max: 2, noNaN: true }),
      fc.double({ min: -2, max: 2, noNaN: true }),
    );
    fc.assert(
      fc.property(
        fc.array(point, { minLength: 2, maxLength: 6 }),
        fc.tuple(fc.double({ min: 0.3, max: 5, noNaN: true }), fc.double({ min: 0.3, max: 5, noNaN: true })),
        fc.tuple(fc.double({ min: 1, max: 50, noNaN: true }), fc.double({ min: 1, max: 50, noNaN: true })),
        fc.constantFrom<'quintic' | 'parabolic'>('quintic', 'parabolic'),
        (vias, qdmax, qddmax, blend) => {
          const dt = 0.005;
          const p = viaPath(vias, { dt, qdmax, qddmax, blend, tacc: 0.01 });
          const n = p.t.length;
          expect(p.q[0]).toEqual(vias[0]);
          expect(p.q[n - 1]).toEqual(vias[vias.length - 1]);
          let rv = 0,
            ra = 0;
          for (let k = 0; k < n; k++) {
            for (let j = 0; j < 2; j++) {
              rv = Math.max(rv, Math.abs(p.qd[k]![j]!) / qdmax[j]!);
              ra = Math.max(ra, Math.abs(p.qdd[k]![j]!) / qddmax[j]!);
            }
          }
          expect(rv).toBeLessThanOrEqual(1 + 1e-9);
          expect(ra).toBeLessThanOrEqual(1 + 1e-9);
          for (let j = 0; j < 2; j++) {
            const q = p.q.map((r) => r[j]!);
            const qd = p.qd.map((r) => r[j]!);
            const qdd = p.qdd.map((r) => r[j]!);
            // q is C1: its central difference matches qd to O(h qddmax); qd is C1 for quintic blends
            // (qdd continuous), C0 for parabolic ones (qdd steps at blend ends: O(qddmax) there).
            expect(maxAbsDiff(centralDiff(p.t, q), qd, 1)).toBeLessThan(dt * qddmax[j]! + 1e-9);
            if (blend === 'quintic') {
              const jerk = (6 * qddmax[j]!) / p.tacc; // |d qdd / dt| <= 6 |dv| / tacc^2 <= 4 qddmax / tacc
              expect(maxAbsDiff(centralDiff(p.t, qd), qdd, 1)).toBeLessThan(dt * jerk + 1e-9);
            }
          }
        },
      ),
      { numRuns: 100 },
    );
  });
});

describe('viaPathCartesian', () => {
  const HOME: Pose = { x: 21.3, y: 0, phi: 0 };
  const GOALS: Pose[] = [
    { x: 16, y: 10, phi: deg(45) },
    { x: 10, y: 10, phi: deg(45) },
    { x: 12, y: 10, phi: deg(90) },
  ];
  it('home through the paper goals: IK at every sample, FK back onto the blended path', () => {
    const r = viaPathCartesian(PAPER, [HOME, ...GOALS], { qdmax: [5, 5, 1], tacc: 0.3 });
    if (!r.ok) throw new Error(r.reason);
    expect(r.path!.miss[0]).toBe(0);
    expect(r.path!.miss[1]).toBeGreaterThan(0);
    const n = r.q.length;
    for (let k = 0; k < n; k++) {
      const p = forward(PAPER, r.q[k] as unknown as [number, number, number]);
      expect(Math.hypot(p.x - r.poses[k]!.x, p.y - r.poses[k]!.y)).toBeLessThan(1e-9);
    }
    expect(r.poses[n - 1]).toEqual({ x: 12, y: 10, phi: deg(90) });
    expect(r.traj.qd[n - 1]!.every((v) => Math.abs(v) < 1e-12)).toBe(true);
  });
  it('a via outside the workspace fails at the sample, with the reason', () => {
    const r = viaPathCartesian(PAPER, [GOALS[0]!, { x: 25, y: 10, phi: deg(45) }], { qdmax: [5, 5, 1] });
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.reason).toMatch(/leaves the workspace: beyond reach/);
    expect(() => viaPathCartesian(PAPER, [HOME], { qdmax: [5, 5, 1] })).toThrow(/at least 2 poses/);
  });
});

describe('viaPath: start and end velocities, a blend time per via (the toolbox qd0, qdf, tacc per via)', () => {
  const opts = { dt: 0.01, qdmax: [1, 0.8] };

  it('starts at the start with velocity qd0 and ends at the goal with qdf; qd is the derivative of q', () => {
    const qd0 = [0.5, -0.3],
      qdf = [-0.2, 0.4];
    const p = viaPath(VIAS, { ...opts, tacc: 0.4, qd0, qdf });
    const n = p.t.length;
    expect(p.q[0]).toEqual(VIAS[0]);
    expect(p.q[n - 1]).toEqual(VIAS[3]);
    expect(p.qd[0]).toEqual(qd0);
    expect(p.qd[n - 1]).toEqual(qdf);
    for (let j = 0; j < 2; j++) {
      const d = centralDiff(
        p.t,
        p.q.map((r) => r[j]!),
      );
      expect(
        maxAbsDiff(
          d,
          p.qd.map((r) => r[j]!),
          1,
        ),
      ).toBeLessThan(1e-3);
      // Just inside both ends the velocity is still that given (the blend has barely begun).
      expect(p.qd[1]![j]!).toBeCloseTo(qd0[j]!, 2);
      expect(p.qd[n - 2]![j]!).toBeCloseTo(qdf[j]!, 2);
    }
    for (const r of p.qd)
      r.forEach((v, j) => expect(Math.abs(v)).toBeLessThanOrEqual(opts.qdmax[j]! + 1e-12));
  });

  it('a blend time per via point: each blend lasts its own time, and each miss scales with it', () => {
    const tacc = [0.2, 0.6, 0.1, 0.4];
    const p = viaPath(VIAS, { ...opts, tacc });
    expect(p.blendTimes.map((x) => +x.toFixed(9))).toEqual(tacc);
    expect(p.tacc).toBeCloseTo(0.6, 12);
    const blends = p.phases!.filter((ph) => ph.name === 'blend').map((ph) => +(ph.t1 - ph.t0).toFixed(9));
    expect(blends).toEqual(tacc);
    const same = viaPath(VIAS, { ...opts, tacc: 0.6 });
    // Same segment velocities where the segment times agree: miss is 3/32 |dv| tau.
    expect(p.miss[1]!).toBeCloseTo(same.miss[1]!, 9);
    expect(p.miss[2]! / same.miss[2]!).toBeCloseTo(0.1 / 0.6, 9);
  });

  it('with qddmax each per-via blend is raised on its own; one shared tacc is raised for all', () => {
    const qddmax = [2, 2];
    const own = viaPath(VIAS, { ...opts, tacc: [0, 0, 0, 0], qddmax });
    const all = viaPath(VIAS, { ...opts, tacc: 0, qddmax });
    expect(new Set(all.blendTimes).size).toBe(1);
    expect(new Set(own.blendTimes).size).toBeGreaterThan(1);
    expect(Math.max(...own.blendTimes)).toBeCloseTo(all.tacc, 9);
    for (const p of [own, all])
      for (const r of p.qdd) r.forEach((a) => expect(Math.abs(a)).toBeLessThanOrEqual(2 + 1e-9));
    expect(own.t[own.t.length - 1]!).toBeLessThan(all.t[all.t.length - 1]!);
  });

  it('refuses blend times and velocities of the wrong length, with the allowed form', () => {
    expect(() => viaPath(VIAS, { ...opts, tacc: [0.2, 0.2] })).toThrow(
      /tacc must be one blend time, or one per via point \(4, start and goal included\), got 2/,
    );
    expect(() => viaPath(VIAS, { ...opts, tacc: [0.2, -1, 0, 0] })).toThrow(
      /tacc\[1\] must be a blend time in seconds >= 0, got -1/,
    );
    expect(() => viaPath(VIAS, { ...opts, qd0: [1] })).toThrow(/qd0 must have 2 elements/);
    expect(() => viaPath(VIAS, { ...opts, qdf: [1, NaN] })).toThrow(/qdf\[1\] must be a finite number/);
  });
});
