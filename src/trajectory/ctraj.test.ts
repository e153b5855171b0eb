import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, PAPER_PEN_HOLDER, deg, type ArmModel, type Pose } from '../arm';
import { forward } from '../kinematics';
import fixture from '../../test-support/trajectory/rtb.json';
import { ctraj, lspb, timeVector } from './index';
import { centralDiff, maxAbsDiff } from '../../test-support/trajectory/differences';

const HOME: Pose = { x: 21.3, y: 0, phi: 0 };
const GOALS: Pose[] = [
  { x: 12, y: 10, phi: deg(90) },
  { x: 16, y: 10, phi: deg(45) },
  { x: 10, y: 10, phi: deg(45) },
];
/** theta1 in [0, 180], theta2 free, theta3 in [-180, 180]: both elbows possible, so jumps can be forced. */
const WIDE: ArmModel = {
  ...PAPER,
  name: 'wide limits',
  limits: [
    [0, Math.PI],
    [deg(-170), deg(170)],
    [-Math.PI, Math.PI],
  ],
};

function expectOk(r: ReturnType<typeof ctraj>): asserts r is Extract<ReturnType<typeof ctraj>, { ok: true }> {
  if (!r.ok) throw new Error(`expected ok, got ${r.kind}: ${r.reason}`);
}

describe('ctraj', () => {
  const t = timeVector(2, 201);
  it('home to each goal of Figs 14-15: a straight line, IK at every sample, FK back within 1e-9 cm', () => {
    for (const [a, b] of [
      [HOME, GOALS[0]!],
      [GOALS[0]!, GOALS[1]!],
      [GOALS[1]!, GOALS[2]!],
      [GOALS[2]!, HOME],
    ] as const) {
      const r = ctraj(PAPER, a, b, t);
      expectOk(r);
      expect(r.q).toBe(r.traj.q);
      expect(r.traj.source).toBe('ctraj');
      expect(r.poses[0]).toEqual(a);
      expect(r.poses[200]!.x).toBe(b.x);
      expect(r.poses[200]!.y).toBe(b.y);
      for (let k = 0; k < t.length; k++) {
        const p = forward(PAPER, r.q[k] as unknown as [number, number, number]);
        expect(Math.hypot(p.x - r.poses[k]!.x, p.y - r.poses[k]!.y)).toBeLessThan(1e-9);
        // Collinear: the cross product of (p - a) and (b - a) is zero.
        const cross = (r.poses[k]!.x - a.x) * (b.y - a.y) - (r.poses[k]!.y - a.y) * (b.x - a.x);
        expect(Math.abs(cross)).toBeLessThan(1e-9);
        // The paper arm's limits allow only elbow up (theta2 <= 0).
        expect(r.q[k]![1]!).toBeLessThanOrEqual(0);
      }
    }
  });

  it("s(t) is the toolbox ctraj's trapezoidal s (fixture, 1e-12)", () => {
    const { t: ts, s } = fixture.ctrajS;
    const a: Pose = { x: 16, y: 10, phi: deg(45) };
    const b: Pose = { x: 10, y: 10, phi: deg(45) };
    const r = ctraj(PAPER, a, b, ts);
    expectOk(r);
    r.poses.forEach((p, k) => expect(Math.abs((p.x - a.x) / (b.x - a.x) - s[k]!)).toBeLessThan(1e-12));
  });

  it('starts at rest and ends at rest; the profile is selectable', () => {
    for (const profile of ['lspb', 'cubic', 'quintic'] as const) {
      const r = ctraj(PAPER, GOALS[1]!, GOALS[2]!, t, { profile });
      expectOk(r);
      expect(r.traj.qd[0]!.every((v) => Math.abs(v) === 0)).toBe(true);
      expect(r.traj.qd[200]!.every((v) => Math.abs(v) < 1e-15)).toBe(true);
      if (profile === 'quintic') expect(r.traj.qdd[0]!.every((v) => Math.abs(v) < 1e-15)).toBe(true);
    }
  });

  it('phi turns the shorter way (170 deg to -170 deg is +20 deg)', () => {
    const r = ctraj(WIDE, { x: -8, y: 8, phi: deg(170) }, { x: -8, y: 9, phi: deg(-170) }, t);
    expectOk(r);
    expect(r.poses[200]!.phi - r.poses[0]!.phi).toBeCloseTo(deg(20), 12);
  });

  it('qd and qdd (analytic, through the Jacobian) agree with finite differences of q', () => {
    const tt = timeVector(2, 4001);
    const r = ctraj(PAPER, GOALS[0]!, GOALS[1]!, tt, { profile: 'quintic' });
    expectOk(r);
    for (let j = 0; j < 3; j++) {
      const q = r.q.map((row) => row[j]!);
      const qd = r.traj.qd.map((row) => row[j]!);
      const dq = centralDiff(tt, q);
      const dqd = centralDiff(tt, qd);
      expect(maxAbsDiff(dq, qd, 1)).toBeLessThan(1e-6);
      expect(
        maxAbsDiff(
          dqd,
          r.traj.qdd.map((row) => row[j]!),
          1,
        ),
      ).toBeLessThan(1e-4);
    }
  });

  it('starting at home (full stretch, singular): qd = 0 at rest, the singular sample listed', () => {
    const r = ctraj(PAPER, HOME, GOALS[0]!, t);
    expectOk(r);
    expect(r.singularSamples).toEqual([0]);
    expect(r.traj.qd[0]).toEqual([0, 0, 0]);
    for (const row of r.traj.qdd) for (const v of row) expect(Number.isFinite(v)).toBe(true);
  });

  it('leaving the workspace: which sample, and why', () => {
    const r = ctraj(PAPER, GOALS[1]!, { x: 25, y: 10, phi: deg(45) }, t);
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.kind).toBe('unreachable');
    expect(r.sample).toBeGreaterThan(0);
    expect(r.q).toHaveLength(r.sample);
    expect(r.poses).toHaveLength(201);
    expect(r.reason).toMatch(
      new RegExp(
        `^sample ${r.sample} of 201 \\(t = [0-9.]+ s, pen at .*leaves the workspace: beyond reach: r = 20.\\d+ cm > 20.3 cm`,
      ),
    );
  });

  it('breaking a limit: which joint, by how much', () => {
    const r = ctraj(PAPER, { x: 15, y: 5, phi: 0 }, { x: -15, y: 5, phi: 0 }, t);
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.kind).toBe('limit');
    expect(r.reason).toMatch(/breaks a joint limit: elbow up: θ2 = -12\d.\d° is \d.\d° below its min -120°/);
  });

  it('a start outside the limits fails at sample 0', () => {
    const r = ctraj(PAPER, { x: 3, y: 3, phi: deg(45) }, { x: 3, y: 8, phi: deg(45) }, t);
    expect(r.ok).toBe(false);
    if (!r.ok) expect([r.sample, r.kind]).toEqual([0, 'limit']);
  });

  it('where the only way on is the other elbow, it reports the jump instead of snapping', () => {
    const r = ctraj(WIDE, { x: 10, y: 8, phi: deg(90) }, { x: -12, y: 8, phi: deg(90) }, t, { elbow: 'up' });
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.kind).toBe('jump');
    expect(r.reason).toMatch(
      /would make the joints jump between samples 116 and 117 \(t = 1\.16 to 1\.17 s\), with the pen at \(-3\.6\d?, 8\) cm, phi 90 deg: theta2 from -134\.4 deg to 134\.4 deg \(its range is -170 deg to 170 deg\) and the elbow would switch from up to down \(elbow up: θ1 = -\d/,
    );
  });

  it('a joint that would wrap through its +-180 deg stops is a jump too', () => {
    const r = ctraj(WIDE, { x: 15, y: 1, phi: deg(90) }, { x: -15, y: 1, phi: deg(90) }, t);
    expect(r.ok).toBe(false);
    if (!r.ok)
      expect(r.reason).toMatch(
        /jump between samples 83 and 84 \(t = 0\.83 to 0\.84 s\), .*: theta3 from 180 deg to -180 deg/,
      );
  });

  it('stays on the elbow it started on (both elbows within limits)', () => {
    for (const elbow of ['up', 'down'] as const) {
      const r = ctraj(WIDE, { x: 5, y: 14, phi: deg(90) }, { x: -5, y: 14, phi: deg(90) }, t, { elbow });
      expectOk(r);
      for (const row of r.q) expect(Math.sign(row[1]!)).toBe(elbow === 'up' ? -1 : 1);
    }
  });

  it('carries the lspb phases of s(t) for plots', () => {
    const r = ctraj(PAPER, GOALS[1]!, GOALS[2]!, t);
    expectOk(r);
    expect(r.traj.phases!.map((p) => p.name)).toEqual(['accel', 'cruise', 'decel']);
    expect(r.traj.phases![0]!.t1).toBeCloseTo(2 / 3, 12);
  });

  it('an LSPB cruise rate V for s sets the pen speed along the line; out of range or with another profile it is refused', () => {
    const [a, b] = [GOALS[1]!, GOALS[2]!]; // 6 cm apart along x, over t (2 s)
    const tf = t[t.length - 1]!;
    const r = ctraj(PAPER, a, b, t, { V: 0.6 }); // allowed [1 / tf, 2 / tf] = [0.5, 1]
    expectOk(r);
    // In the cruise the pen moves at V L = 3.6 cm/s; the blends last tf - 1 / V.
    const mid = r.poses.findIndex((_, i) => Math.abs(t[i]! - tf / 2) < 1e-9);
    const speed = Math.hypot(
      r.poses[mid + 1]!.x - r.poses[mid - 1]!.x,
      r.poses[mid + 1]!.y - r.poses[mid - 1]!.y,
    );
    expect(speed / (t[mid + 1]! - t[mid - 1]!)).toBeCloseTo(0.6 * 6, 9);
    expect(r.traj.phases![0]!.t1).toBeCloseTo(tf - 1 / 0.6, 12);
    expect(r.poses.at(-1)!.x).toBeCloseTo(b.x, 12);
    expect(() => ctraj(PAPER, a, b, t, { V: 1.2 })).toThrow(/V must lie in \[0.5, 1\] per second/);
    expect(() => ctraj(PAPER, a, b, t, { profile: 'quintic', V: 0.6 })).toThrow(
      /V is the cruise rate of an LSPB profile; the profile is 'quintic'/,
    );
  });

  it('validates its inputs', () => {
    expect(() => ctraj(PAPER, HOME, GOALS[0]!, t, { elbow: 'left' as never })).toThrow(
      /elbow must be one of nearest, up, down, got "left"/,
    );
    expect(() => ctraj(PAPER, HOME, GOALS[0]!, t, { current: [0, NaN, 0] })).toThrow(/current\[1\]/);
    expect(() => ctraj(PAPER, { x: NaN, y: 0, phi: 0 }, HOME, t)).toThrow(
      /pose0.x must be a finite position in cm, got NaN/,
    );
    expect(() => ctraj(PAPER, HOME, { x: 1, y: 0 } as Pose, t)).toThrow(/pose1.phi/);
    expect(() => ctraj(PAPER, HOME, GOALS[0]!, [0, 1, 0.5])).toThrow(/strictly increasing/);
    expect(() => ctraj(PAPER, HOME, GOALS[0]!, t, { profile: 'linear' as never })).toThrow(
      /profile must be one of cubic, quintic, lspb, jerk, got "linear"/,
    );
    expect(() => ctraj({ ...PAPER, links: [10, -1, 1] }, HOME, GOALS[0]!, t)).toThrow(/links\[1\]/);
  });

  it('property: every line between reachable poses either follows exactly or says why', () => {
    const pose = fc.record({
      x: fc.double({ min: -20, max: 30, noNaN: true }),
      y: fc.double({ min: -5, max: 30, noNaN: true }),
      phi: fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }),
    });
    fc.assert(
      fc.property(pose, pose, (a, b) => {
        const r = ctraj(PAPER_PEN_HOLDER, a, b, timeVector(1, 101));
        if (!r.ok) {
          expect(r.reason).toMatch(/^sample \d+ of 101/);
          expect(['unreachable', 'limit', 'jump']).toContain(r.kind);
          return;
        }
        for (let k = 0; k < 101; k++) {
          const p = forward(PAPER_PEN_HOLDER, r.q[k] as unknown as [number, number, number]);
          expect(Math.hypot(p.x - r.poses[k]!.x, p.y - r.poses[k]!.y)).toBeLessThan(1e-9);
          if (k > 0) {
            const step = Math.max(...r.q[k]!.map((v, j) => Math.abs(v - r.q[k - 1]![j]!)));
            expect(step).toBeLessThan(deg(30));
          }
        }
      }),
      { numRuns: 300 },
    );
  });

  it('the s profile equals lspb(0, 1, t)', () => {
    const s = lspb(0, 1, t);
    const r = ctraj(PAPER, GOALS[1]!, GOALS[2]!, t);
    expectOk(r);
    r.poses.forEach((p, k) => expect(p.x).toBeCloseTo(16 - 6 * s.q[k]!, 12));
  });
});
