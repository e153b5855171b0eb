/** The Cartesian path and its IK follower as public API, and ctraj's path parameter s (the toolbox's s=). */
import { describe, expect, it } from 'vitest';
import { PAPER, deg, type Chain, type JointVector, type Pose } from '../arm';
import { forward } from '../kinematics';
import fixture from '../../test-support/trajectory/rtb.json';
import { ctraj, followPath, linePath, lspb, quintic, time, timeVector } from './index';

const A: Pose = { x: 16, y: 10, phi: deg(45) };
const B: Pose = { x: 10, y: 10, phi: deg(45) };
const t = timeVector(2, 101);

describe('ctraj with a path parameter s', () => {
  it('a trajectory s with its rates gives exactly the line with that profile', () => {
    const viaProfile = ctraj(PAPER, A, B, t, { profile: 'quintic' });
    const viaS = ctraj(PAPER, A, B, t, { s: quintic(0, 1, t) });
    expect(viaS).toEqual(viaProfile);
  });

  it("the toolbox's s values (fixture): the poses are p0 + s (p1 - p0) to 1e-12, rates by differences", () => {
    const { t: ts, s } = fixture.ctrajS;
    const r = ctraj(PAPER, A, B, ts, { s });
    expect(r.ok).toBe(true);
    if (!r.ok) return;
    r.poses.forEach((p, k) => expect(Math.abs((p.x - A.x) / (B.x - A.x) - s[k]!)).toBeLessThan(1e-12));
    // Second-order differences of lspb's s: qd close to the analytic line's.
    const exact = ctraj(PAPER, A, B, ts);
    if (!exact.ok) throw new Error(exact.reason);
    const peak = Math.max(...exact.traj.qd.flat().map(Math.abs));
    r.traj.qd.forEach((row, k) =>
      row.forEach((v, j) => expect(Math.abs(v - exact.traj.qd[k]![j]!)).toBeLessThan(0.05 * peak)),
    );
  });

  it('s may go back and forth; values outside [0, 1], the wrong count or s with a profile are refused', () => {
    const back = lspb(0, 1, t).q.map((v) => 1 - Math.abs(1 - 2 * v));
    const r = ctraj(PAPER, A, B, t, { s: back });
    expect(r.ok).toBe(true);
    if (r.ok) expect(r.poses[100]!.x).toBe(A.x);
    expect(() => ctraj(PAPER, A, B, t, { s: t.map((x) => x) })).toThrow(
      /s\[51\] must be a path parameter in \[0, 1\], got 1\.02/,
    );
    expect(() => ctraj(PAPER, A, B, t, { s: [0, 1] })).toThrow(
      /s must have one value per sample time: 101, got 2/,
    );
    expect(() => ctraj(PAPER, A, B, t, { s: quintic(0, 1, t), profile: 'lspb' })).toThrow(
      /s gives the path parameter itself; leave out profile/,
    );
  });
});

describe('linePath and followPath', () => {
  it('followPath(linePath(...)) is ctraj, with its own source name', () => {
    const s = lspb(0, 1, t);
    const r = followPath(PAPER, linePath(A, B, t, { s: s.q, sd: s.qd, sdd: s.qdd }));
    const c = ctraj(PAPER, A, B, t);
    expect(r.ok && c.ok).toBe(true);
    if (!r.ok || !c.ok) return;
    expect(r.q).toEqual(c.q);
    expect(r.traj.qd).toEqual(c.traj.qd);
    expect(r.traj.source).toBe('followPath');
  });

  it('follows any sampled pen path, here a quarter circle, from a plain chain', () => {
    const n = t.length;
    const pose = new Float64Array(3 * n),
      vel = new Float64Array(3 * n),
      acc = new Float64Array(3 * n);
    const w = Math.PI / 4; // rad/s: a quarter turn in 2 s, radius 3 cm about (13, 8)
    t.forEach((tk, k) => {
      const a = w * tk;
      pose.set([13 + 3 * Math.cos(a), 8 + 3 * Math.sin(a), deg(90)], 3 * k);
      vel.set([-3 * w * Math.sin(a), 3 * w * Math.cos(a), 0], 3 * k);
      acc.set([-3 * w * w * Math.cos(a), -3 * w * w * Math.sin(a), 0], 3 * k);
    });
    const r = followPath(
      { links: PAPER.links, limits: PAPER.limits },
      { t, pose, velocity: vel, acceleration: acc },
    );
    expect(r.ok).toBe(true);
  });

  it('refuses a path whose arrays do not match its samples or are not finite', () => {
    const bad = {
      t,
      pose: new Float64Array(3),
      velocity: new Float64Array(3),
      acceleration: new Float64Array(3),
    };
    expect(() => followPath(PAPER, bad)).toThrow(
      /path.pose must hold 3 numbers \(x, y, phi\) per sample, 303 for 101 samples, got 3/,
    );
    const nan = new Float64Array(303).fill(NaN);
    expect(() => followPath(PAPER, { ...bad, pose: nan, velocity: nan, acceleration: nan })).toThrow(
      /path.pose\[0\] must be a finite number, got NaN/,
    );
  });

  it('a jump names the joint, its range and the elbow switch when theta2 is written past 180° (property-test find)', () => {
    // theta2 in [0, 321.5°]: the start's theta2 = 320° is -40°, elbow up. Stretching out, theta2
    // (elbow up) runs past the range's end, so the follower's only branch within the limits is
    // elbow down at 38.5°: a jump. It was reported without the range and as no switch of elbow
    // (theta2 > 0 was read as 'down' in whichever turn it was written).
    const arm: Chain = {
      links: [5, 5, 0.5],
      limits: [
        [deg(-90), deg(90)],
        [0, deg(321.5)],
        [deg(-90), deg(90)],
      ],
    };
    const from: JointVector = [deg(30), deg(320), deg(30)];
    const r = ctraj(arm, forward(arm, from), forward(arm, [0, 0, 0]), time(2, 0.02), { current: from });
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.kind).toBe('jump');
    expect(r.reason).toMatch(
      /theta2 from 321\.5 deg to 38\.5 deg \(its range is 0 deg to 321\.5 deg\) and the elbow would switch from up to down \(elbow up: /,
    );
  });
});
