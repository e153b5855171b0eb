/** Joint ranges a turn wide or more are followed across +-180 deg (no 359 deg turns). */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { deg, toDeg, type ArmModel, type JointVector } from '../arm/index';
import { chooseSolution, forward, inverse, solve, ArmSolver } from './index';
import { ctraj } from '../trajectory/ctraj';
import { timeVector } from '../trajectory/time';
import { currentIn, fitJoint, shiftInto } from './ranges';

/** The paper's links with theta1 in [-200, 200] deg (wider than a turn), the others free-ish. */
const WIDE: ArmModel = {
  name: 'wide theta1',
  links: [10.5, 9.8, 1],
  limits: [
    [deg(-200), deg(200)],
    [deg(-150), deg(150)],
    [deg(-200), deg(200)],
  ],
  maxSpeed: [6, 6, 6],
  maxAccel: [30, 30, 30],
  home: [0, deg(-60), 0],
};

describe('a joint range wider than a turn', () => {
  const from: JointVector = [deg(189), deg(-60), deg(30)];
  const target = forward(WIDE, [deg(190), deg(-60), deg(30)]);

  it('solving from theta1 = 189 deg gives 190 deg, not -170 deg (a 359 deg turn)', () => {
    const s = solve(WIDE, target, { current: from });
    expect(s.ok).toBe(true);
    if (!s.ok) return;
    expect(toDeg(s.q[0])).toBeCloseTo(190, 9);
    const out = [0, 0, 0];
    expect(new ArmSolver(WIDE).solveInto(target, out, { current: from })).toBe(s.solution.elbow);
    expect(toDeg(out[0]!)).toBeCloseTo(190, 9);
    // chooseSolution on a result solved without the current joints drives the same way.
    const c = chooseSolution(inverse(WIDE, target), { current: from });
    expect(toDeg(c!.q[0])).toBeCloseTo(190, 9);
    // Without current joints: the principal value, which is inside the range.
    expect(
      toDeg(
        solve(WIDE, target).ok && solve(WIDE, target, {}).ok ? inverse(WIDE, target).solutions[0]!.q[0] : 0,
      ),
    ).toBeCloseTo(-170, 9);
  });

  it('a Cartesian line that takes theta1 across 180 deg keeps going, no jump', () => {
    // The pen on the line from the pose at theta1 = 170 deg to the one at 190 deg (theta2, theta3
    // the same): theta1 passes 180 deg.
    const start: JointVector = [deg(170), deg(-60), deg(30)];
    const p0 = forward(WIDE, start);
    const p1 = forward(WIDE, [deg(190), deg(-60), deg(30)]);
    const r = ctraj(WIDE, p0, p1, timeVector(2, 101), { current: start });
    expect(r.ok).toBe(true);
    if (!r.ok) return;
    const t1 = r.q.map((q) => toDeg(q[0]!));
    expect(t1[0]).toBeLessThan(180);
    expect(t1[t1.length - 1]).toBeGreaterThan(180);
    for (let k = 1; k < t1.length; k++) expect(Math.abs(t1[k]! - t1[k - 1]!)).toBeLessThan(2);
  });

  it('property: each joint of a wide range takes the value within it nearest its current one', () => {
    const ang = fc.double({ min: deg(-180), max: deg(180), noNaN: true });
    const cur = fc.double({ min: deg(-199), max: deg(199), noNaN: true });
    fc.assert(
      fc.property(
        fc.tuple(ang, fc.double({ min: deg(5), max: deg(145), noNaN: true }), ang),
        fc.boolean(),
        cur,
        cur,
        (q, neg, c0, c2) => {
          const qq: JointVector = [q[0], neg ? -q[1] : q[1], q[2]];
          const current: JointVector = [c0, qq[1], c2];
          const out = [0, 0, 0];
          if (new ArmSolver(WIDE).solveInto(forward(WIDE, qq), out, { current }) === null) return false;
          // No other value a whole turn away that is within the range is nearer the current one.
          return [0, 2].every((j) => {
            const [lo, hi] = WIDE.limits[j]!;
            const c = current[j]!;
            return [-2 * Math.PI, 2 * Math.PI].every((turn) => {
              const w = out[j]! + turn;
              return w < lo || w > hi || Math.abs(w - c) >= Math.abs(out[j]! - c) - 1e-9;
            });
          });
        },
      ),
      { numRuns: 2000 },
    );
  });

  it('fitJoint: nearest to the current value in a wide range, the only value in a narrow one', () => {
    expect(fitJoint(deg(-170), deg(-200), deg(200), deg(189))).toBeCloseTo(deg(190), 12);
    expect(fitJoint(deg(-170), deg(-200), deg(200), deg(0))).toBe(deg(-170));
    // Nearest is past the max: the value a turn below it.
    expect(fitJoint(deg(-150), deg(-200), deg(200), deg(190))).toBeCloseTo(deg(-150), 12);
    expect(fitJoint(deg(-170), deg(100), deg(250), NaN)).toBeCloseTo(deg(190), 12);
    expect(fitJoint(deg(-170), -Infinity, Infinity, deg(900))).toBeCloseTo(deg(910), 9);
    expect(shiftInto(deg(10), deg(100), deg(250))).toBeNaN();
    // A current value past a limit is brought in by the turn nearest it.
    expect(currentIn(deg(250), deg(-200), deg(200))).toBeCloseTo(deg(-110), 12);
    expect(currentIn(deg(-250), deg(-200), deg(200))).toBeCloseTo(deg(110), 12);
    expect(currentIn(Math.PI + 4e-16, -Math.PI, Math.PI)).toBe(Math.PI + 4e-16);
    expect(currentIn(deg(-10), 0, deg(180))).toBeNaN();
    expect(shiftInto(Math.PI + 1e-13, 0, Math.PI)).toBe(Math.PI);
  });
});
