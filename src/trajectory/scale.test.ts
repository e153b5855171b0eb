import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, deg, type JointVector, type Pose } from '../arm';
import { forward } from '../kinematics';
import { InputError } from '../errors';
import {
  checkTrajectory,
  ctraj,
  jtraj,
  minDuration,
  scaledCtraj,
  scaledJtraj,
  stretchToFit,
  time,
  timeVector,
  timing,
  PROFILES,
} from './index';

const LIM = { maxSpeed: [1, 2, 4], maxAccel: [10, 10, 10] };

/** max over samples and joints of |x| / limit. */
function peakRatio(rows: number[][], limit: readonly number[]): number {
  let m = 0;
  for (const r of rows) r.forEach((v, j) => (m = Math.max(m, Math.abs(v) / limit[j]!)));
  return m;
}

describe('minDuration / timing', () => {
  it('lspb: the time-optimal trapezoid, or the triangle when the speed is never reached', () => {
    // D = 1, v = 1, a = 10: cruise reached; tf = D/v + v/a.
    expect(minDuration([0], [1], { maxSpeed: [1], maxAccel: [10], profile: 'lspb' })).toBeCloseTo(1.1, 15);
    // D = 0.05: v^2 / a = 0.1 > D: triangle tf = 2 sqrt(D / a).
    expect(minDuration([0], [0.05], { maxSpeed: [1], maxAccel: [10], profile: 'lspb' })).toBeCloseTo(
      2 * Math.sqrt(0.005),
      15,
    );
  });
  it('cubic and quintic: from their peak speed and acceleration', () => {
    expect(minDuration([0], [1], { maxSpeed: [1], maxAccel: [100], profile: 'cubic' })).toBeCloseTo(1.5, 15);
    expect(minDuration([0], [1], { maxSpeed: [100], maxAccel: [1], profile: 'cubic' })).toBeCloseTo(
      Math.sqrt(6),
      15,
    );
    expect(minDuration([0], [1], { maxSpeed: [1], maxAccel: [100], profile: 'quintic' })).toBeCloseTo(
      1.875,
      15,
    );
    expect(minDuration([0], [1], { maxSpeed: [100], maxAccel: [1] })).toBeCloseTo(
      Math.sqrt(10 / Math.sqrt(3)),
      15,
    );
  });
  it('synchronises to the slowest joint and says which limit binds', () => {
    const r = timing([0, 0, 0], [0.5, 3, 1], { ...LIM, profile: 'lspb' });
    expect(r.limitedBy).toEqual({ joint: 1, limit: 'speed' });
    // vs = min_j v_j / D_j = 2/3, as = min_j a_j / D_j = 10/3: tf = 1 / vs + vs / as.
    expect(r.tf).toBeCloseTo(1.5 + 0.2, 12);
  });
  it('a joint that does not move does not crash (and nothing moving takes 0 s)', () => {
    expect(minDuration([0, 1, 2], [0.5, 1, 2], LIM)).toBeGreaterThan(0);
    expect(timing([0, 1, 2], [0, 1, 2], LIM)).toEqual({ tf: 0, limitedBy: null });
    const tr = scaledJtraj([0, 1, 2], [0, 1, 2], LIM);
    expect(tr.t).toEqual([0, 0.02]);
    expect(tr.q).toEqual([
      [0, 1, 2],
      [0, 1, 2],
    ]);
  });
  it('validates limits and lengths, saying what is allowed', () => {
    expect(() => minDuration([0, 0], [1], LIM)).toThrow(/qf must have 2 elements \(one per joint\), got 1/);
    expect(() => minDuration([0], [1], { maxSpeed: [0], maxAccel: [1] })).toThrow(
      /maxSpeed\[0\] must be a positive finite number in rad\/s, got 0/,
    );
    expect(() => minDuration([0], [1], { maxSpeed: [1], maxAccel: [-1] })).toThrow(
      /maxAccel\[0\].*rad\/s\^2/,
    );
    expect(() => minDuration([NaN], [1], { maxSpeed: [1], maxAccel: [1] })).toThrow(
      /q0\[0\] must be a finite/,
    );
    expect(() => minDuration([0], [1], { maxSpeed: [1], maxAccel: [1], profile: 'sine' as never })).toThrow(
      InputError,
    );
    expect(() => scaledJtraj([0], [1], { maxSpeed: [1], maxAccel: [1], dt: 0 })).toThrow(
      /dt must be a sample period from 0.005 s to 1 s, got 0/,
    );
  });
});

describe('scaledJtraj', () => {
  it('samples at exactly dt, ends exactly at tf, a whole number of periods', () => {
    const tr = scaledJtraj([0, 0, 0], [1, -1, 0.5], {
      maxSpeed: PAPER.maxSpeed,
      maxAccel: PAPER.maxAccel,
      dt: 0.02,
    });
    const n = tr.t.length;
    expect(tr.t[0]).toBe(0);
    for (let k = 1; k < n; k++) expect(tr.t[k]! - tr.t[k - 1]!).toBeCloseTo(0.02, 12);
    expect(tr.t[n - 1]! / 0.02).toBeCloseTo(Math.round(tr.t[n - 1]! / 0.02), 9);
    expect(tr.q[n - 1]).toEqual([1, -1, 0.5]);
  });

  it('property: every sample within the speed and acceleration limits, and tf is the shortest', () => {
    const joint = fc.double({ min: -3, max: 3, noNaN: true });
    const lim = fc.double({ min: 0.2, max: 20, noNaN: true });
    fc.assert(
      fc.property(
        fc.tuple(joint, joint, joint),
        fc.tuple(joint, joint, joint),
        fc.tuple(lim, lim, lim),
        fc.tuple(lim, lim, lim),
        fc.constantFrom(...PROFILES),
        fc.constantFrom(0.005, 0.02, 0.05),
        (q0, qf, v, a, profile, dt) => {
          // Sometimes a joint does not move at all.
          qf[1] = q0[1];
          // The jerk limit (used by the jerk-limited profile only): ten times the acceleration's.
          const o = { maxSpeed: v, maxAccel: a, maxJerk: a.map((x) => 10 * x), profile };
          const tr = scaledJtraj(q0, qf, { ...o, dt });
          expect(peakRatio(tr.qd, v)).toBeLessThanOrEqual(1 + 1e-9);
          expect(peakRatio(tr.qdd, a)).toBeLessThanOrEqual(1 + 1e-9);
          expect(tr.q.every((r) => r[1] === q0[1])).toBe(true);
          const tf = tr.t[tr.t.length - 1]!;
          const tmin = minDuration(q0, qf, o);
          // Whole periods: tf is tmin rounded up, but a tmin within rounding of a whole number of
          // periods may round down by an ulp or two (22.5 for 22.500000000000004).
          expect(tf).toBeGreaterThanOrEqual(tmin - 1e-9 * dt); // fixedRateDuration's tolerance
          expect(tf).toBeLessThan(Math.max(tmin, 0) + dt * (1 + 1e-9));
          // Shortest: at tmin itself, some joint reaches a limit (sampled finely, within 0.1 %). The
          // profile is sampled at 1 s and scaled to tmin (speeds / tmin, accelerations / tmin^2), as
          // tmin can be shorter than the shortest trajectory the generators accept.
          if (tmin > 0) {
            // lspb and jerk are solved exactly (their own tests, jerk in scurve.test.ts).
            if (profile !== 'lspb' && profile !== 'jerk') {
              const fine = jtraj(q0, qf, timeVector(1, 1001), { profile });
              const r = Math.max(peakRatio(fine.qd, v) / tmin, peakRatio(fine.qdd, a) / (tmin * tmin));
              expect(r).toBeGreaterThan(0.998);
              expect(r).toBeLessThanOrEqual(1 + 1e-9);
            }
          }
        },
      ),
      { numRuns: 200, seed: 1607690892 },
    );
  });

  it('lspb at the minimum: the binding joint cruises at its speed limit or accelerates at its limit', () => {
    const tr = scaledJtraj([0, 0, 0], [3, 0.5, -1], { ...LIM, profile: 'lspb', dt: 0.005 });
    expect(peakRatio(tr.qd, LIM.maxSpeed)).toBeGreaterThan(0.99);
    expect(peakRatio(tr.qdd, LIM.maxAccel)).toBeGreaterThan(0.99);
    expect(tr.phases!.filter((p) => p.name === 'cruise')).toHaveLength(3); // synchronised phases
    const cruise = tr.phases!.filter((p) => p.name === 'cruise');
    expect(new Set(cruise.map((p) => p.t0.toFixed(12))).size).toBe(1);
  });
});

describe('scaledCtraj', () => {
  const HOME: Pose = { x: 21.3, y: 0, phi: 0 };
  const GOALS: Pose[] = [
    { x: 12, y: 10, phi: deg(90) },
    { x: 16, y: 10, phi: deg(45) },
    { x: 10, y: 10, phi: deg(45) },
  ];
  it('paper lines at the MG995 limits: every sample passes the check, one period less does not, 20 ms rate', () => {
    for (const [a, b] of [
      [HOME, GOALS[0]!],
      [GOALS[0]!, GOALS[1]!],
      [GOALS[1]!, GOALS[2]!],
    ] as const) {
      for (const profile of PROFILES) {
        const r = scaledCtraj(PAPER, a, b, { profile });
        if (!r.ok) throw new Error(r.reason);
        const n = r.traj.t.length;
        expect(r.traj.t[n - 1]).toBe(r.tf);
        expect(r.tf! / 0.02).toBeCloseTo(Math.round(r.tf! / 0.02), 9);
        // Every sample within the limits, singular ones included (the start at home, full stretch).
        expect(peakRatio(r.traj.qd, PAPER.maxSpeed)).toBeLessThanOrEqual(1 + 1e-9);
        expect(peakRatio(r.traj.qdd, PAPER.maxAccel)).toBeLessThanOrEqual(1 + 1e-9);
        expect(checkTrajectory(PAPER, r.traj).ok).toBe(true);
        // Not needlessly slow: one period less breaks a limit (for a profile-shaped line; the line
        // from home is timed along its path, tested below).
        if (r.alongPath) continue;
        const shorter = ctraj(PAPER, a, b, time(r.tf! - 0.02, 0.02), { profile });
        expect(shorter.ok && checkTrajectory(PAPER, shorter.traj).ok).toBe(false);
      }
    }
  });
  it('a line from home (full stretch) is timed along its path: 0.58 s instead of 1.66-5.52 s', () => {
    for (const profile of PROFILES) {
      const byProfile = stretchToFit(
        (T) => {
          const c = ctraj(PAPER, HOME, GOALS[0]!, time(T, 0.02), { profile });
          return c.ok ? c : c.reason;
        },
        PAPER,
        1,
      );
      const r = scaledCtraj(PAPER, HOME, GOALS[0]!, { profile });
      if (!r.ok || !byProfile.ok) throw new Error('not planned');
      expect(r.alongPath).toBe(true);
      expect(r.tf).toBeLessThan(0.7);
      expect(byProfile.duration).toBeGreaterThan(1.6); // 1.66 s quintic, 4.8 s LSPB, 5.52 s cubic
      expect(checkTrajectory(PAPER, r.traj).ok).toBe(true);
      // Still the straight line, from rest to rest, ending on the goal.
      const n = r.poses.length;
      for (const p of r.poses) {
        const u = (p.x - HOME.x) / (GOALS[0]!.x - HOME.x);
        expect(p.y).toBeCloseTo(u * GOALS[0]!.y, 9);
      }
      expect(r.poses[n - 1]!.x).toBe(GOALS[0]!.x);
      expect(r.traj.qd[0]).toEqual([0, 0, 0]);
    }
  });

  it('property: lines from home to any reachable pose, timed along the path, pass the check', () => {
    fc.assert(
      fc.property(
        fc.double({ min: 0.05, max: 0.95, noNaN: true }),
        fc.double({ min: 0.05, max: 0.95, noNaN: true }),
        fc.double({ min: 0.05, max: 0.95, noNaN: true }),
        (u1, u2, u3) => {
          const q = PAPER.limits.map(([lo, hi], j) => lo + [u1, u2, u3][j]! * (hi - lo));
          const goal = forward(PAPER, q as unknown as JointVector);
          const r = scaledCtraj(PAPER, HOME, goal);
          if (!r.ok) return; // the line may leave the workspace or the ranges: ctraj says why
          const c = checkTrajectory(PAPER, r.traj);
          expect(c.ok).toBe(true);
        },
      ),
      { numRuns: 40 },
    );
  }, 120_000);

  it('a motionless line is one period; a failing line says why', () => {
    const r = scaledCtraj(PAPER, GOALS[1]!, GOALS[1]!);
    expect(r.ok && r.tf).toBe(0.02);
    const bad = scaledCtraj(PAPER, GOALS[1]!, { x: 25, y: 10, phi: deg(45) });
    expect(bad.ok).toBe(false);
    if (!bad.ok) expect(bad.reason).toMatch(/leaves the workspace: beyond reach/);
  });
});
