/** Property tests of the inverse kinematics (fast-check): round trips, no NaN, limits, choice. */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, PAPER_PEN_HOLDER, deg, wrapAngle } from '../arm/index';
import type { ArmModel, JointVector, Pose } from '../arm/index';
import { chooseSolution, forward, inverse, solve, ArmSolver } from './index';
import { LIMIT_TOL_RAD } from './ranges';
import { ELBOW_PREFERENCES, type IkResult } from './index';

const wide = (links: readonly [number, number, number]): ArmModel => ({
  name: 'wide',
  links,
  limits: [
    [-Math.PI, Math.PI],
    [-Math.PI, Math.PI],
    [-Math.PI, Math.PI],
  ],
  maxSpeed: [1, 1, 1],
  maxAccel: [1, 1, 1],
  home: [0, 0, 0],
});

const length = fc.double({ min: 0.5, max: 25, noNaN: true });
const armArb: fc.Arbitrary<ArmModel> = fc.oneof(
  fc.constant(PAPER),
  fc.constant(PAPER_PEN_HOLDER),
  fc.tuple(length, length, length).map(wide),
);
/** An arm and a configuration within its limits (fast-check also tries the limits themselves). */
const armAndQ = armArb.chain((arm) =>
  fc
    .tuple(
      ...(arm.limits.map(([lo, hi]) => fc.double({ min: lo, max: hi, noNaN: true })) as [
        fc.Arbitrary<number>,
        fc.Arbitrary<number>,
        fc.Arbitrary<number>,
      ]),
    )
    .map((q) => ({ arm, q: q as JointVector })),
);

const posErr = (arm: ArmModel, q: JointVector, p: Pose) => {
  const f = forward(arm, q);
  return { cm: Math.hypot(f.x - p.x, f.y - p.y), rad: Math.abs(wrapAngle(f.phi - p.phi)) };
};
const qDist = (a: JointVector, b: JointVector) =>
  Math.max(...a.map((v, i) => Math.abs(wrapAngle(v - b[i]!))));
/** A cheap assertion for the hot property bodies (expect() costs microseconds per call). */
function must(ok: boolean, what: string, data?: unknown): void {
  if (!ok) throw new Error(`${what}${data === undefined ? '' : ': ' + JSON.stringify(data)}`);
}
const allFinite = (r: IkResult) =>
  Object.values(r.steps).every(Number.isFinite) &&
  r.solutions.every((s) => s.q.every(Number.isFinite) && s.violations.every((v) => Number.isFinite(v.by)));

describe('inverse: properties', () => {
  it(
    'IK then FK returns the pose within 1e-9 cm and 1e-9 rad; q itself is among the solutions',
    { timeout: 60_000 },
    () => {
      fc.assert(
        fc.property(armAndQ, ({ arm, q }) => {
          const p = forward(arm, q);
          const r = inverse(arm, p);
          must(r.reachable && r.reason === null, 'reachable within limits', r.reason);
          must(allFinite(r), 'no NaN');
          must(r.solutions.length >= 1, 'a solution');
          for (const s of r.solutions) {
            const e = posErr(arm, s.q, p);
            must(e.cm < 1e-9 && e.rad < 1e-9, 'FK of the solution is the pose', e);
          }
          // q lies within the limits, so some solution does, and one of them is q (mod 2 pi):
          // to 1e-7 rad, or 1e-4 rad where a pose next to a reach circle was snapped onto it.
          // (Skipped with the wrist within 1e-3 cm of the base, where theta1 is undetermined.)
          must(
            r.solutions.some((s) => s.withinLimits),
            'a solution within limits',
          );
          const near = Math.min(...r.solutions.map((s) => qDist(s.q, q)));
          if (r.steps.r > 1e-3) must(near < (r.solutions.length === 1 ? 1e-4 : 1e-7), 'q recovered', near);
        }),
        { numRuns: 3000 },
      );
    },
  );

  it(
    'never returns NaN; says why when nothing is within limits; violations are accurate',
    { timeout: 60_000 },
    () => {
      const coord = fc.double({ min: -45, max: 45, noNaN: true });
      fc.assert(
        fc.property(armArb, coord, coord, fc.double({ min: -20, max: 20, noNaN: true }), (arm, x, y, phi) => {
          const r = inverse(arm, { x, y, phi });
          must(allFinite(r), 'no NaN');
          if (!r.reachable) {
            must(r.solutions.length === 0, 'no solutions when unreachable');
            must(
              /^(beyond reach: r = [\d.]+ cm > [\d.]+ cm|inside the inner hole: r = [\d.]+ cm < [\d.]+ cm)/.test(
                r.reason ?? '',
              ),
              'reach reason',
              r.reason,
            );
            return;
          }
          for (const s of r.solutions) {
            must(s.withinLimits === (s.violations.length === 0), 'withinLimits iff no violations');
            if (s.withinLimits) {
              s.q.forEach((v, j) => {
                const [lo, hi] = arm.limits[j]!;
                must(v >= lo - LIMIT_TOL_RAD && v <= hi + LIMIT_TOL_RAD, 'within limits', { v, lo, hi });
              });
            }
            for (const v of s.violations) {
              must(v.by > LIMIT_TOL_RAD, 'by > tolerance', v);
              must(v.value === s.q[v.joint], 'value is the joint value', v);
              must(Math.abs(v.by - (v.value > v.max ? v.value - v.max : v.min - v.value)) < 1e-12, 'by', v);
              must(v.value > -Math.PI && v.value <= Math.PI, 'principal value', v);
            }
            must(
              s.elbow === 'down' ? s.q[1] >= 0 || s.withinLimits : s.q[1] < 0 || s.withinLimits,
              'elbow sign',
              s,
            );
          }
          const any = r.solutions.some((s) => s.withinLimits);
          must((r.reason === null) === any, 'reason iff none within limits', r.reason);
          if (!any) {
            must(
              /^outside the joint limits: .*θ\d = -?[\d.]+° (is [\d.e-]+° (above|below)|\((min|max) -?[\d.]+°\))/.test(
                r.reason!,
              ),
              'limits reason',
              r.reason,
            );
          }
        }),
        { numRuns: 3000 },
      );
    },
  );

  it('solveInto chooses exactly what solve chooses', { timeout: 60_000 }, () => {
    const coord = fc.double({ min: -35, max: 35, noNaN: true });
    const ang = fc.double({ min: -4, max: 4, noNaN: true });
    const opts = fc.record(
      {
        current: fc.tuple(ang, ang, ang),
        prefer: fc.constantFrom(...ELBOW_PREFERENCES),
        strictElbow: fc.boolean(),
      },
      { requiredKeys: [] },
    );
    const out = new Float64Array(3);
    fc.assert(
      fc.property(armArb, coord, coord, ang, opts, (arm, x, y, phi, o) => {
        const s = solve(arm, { x, y, phi }, o);
        out.fill(NaN);
        const e = new ArmSolver(arm).solveInto({ x, y, phi }, out, o);
        if (!s.ok) return e === null;
        return e === s.solution.elbow && out[0] === s.q[0] && out[1] === s.q[1] && out[2] === s.q[2];
      }),
      { numRuns: 3000 },
    );
  });

  it(
    'nearest to current keeps the branch the arm is on (no snapping mid-motion)',
    { timeout: 60_000 },
    () => {
      const ang = fc.double({ min: -Math.PI, max: Math.PI, noNaN: true });
      // theta2 at least 0.1 rad from the singularities, either sign
      const bend = fc.tuple(fc.double({ min: 0.1, max: Math.PI - 0.1, noNaN: true }), fc.boolean());
      const noise = fc.double({ min: -0.02, max: 0.02, noNaN: true });
      fc.assert(
        fc.property(
          fc.tuple(length, length, length),
          fc.tuple(ang, bend, ang),
          fc.tuple(noise, noise, noise),
          fc.integer({ min: -1, max: 1 }),
          (links, [t1, [b, neg], t3], n, turns) => {
            const q: JointVector = [t1, neg ? -b : b, t3];
            const arm = wide(links);
            const r = inverse(arm, forward(arm, q));
            // current a little off q, joint 1 possibly written a whole turn away
            const current: JointVector = [q[0] + n[0] + turns * 2 * Math.PI, q[1] + n[1], q[2] + n[2]];
            const c = chooseSolution(r, { current });
            must(c !== null, 'a choice');
            must(qDist(c!.q, q) < 1e-7, 'the branch of current', { q, c });
            must(c!.elbow === (q[1] >= 0 ? 'down' : 'up'), 'elbow');
          },
        ),
        { numRuns: 2000 },
      );
    },
  );
});

describe('inverse: singular poses and rounding at the boundary', () => {
  it('full stretch gives one solution with theta2 exactly 0, never NaN', () => {
    fc.assert(
      fc.property(armArb, fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }), (arm, t1) => {
        const p = forward(arm, [t1, 0, 0]);
        const r = inverse(arm, p);
        expect(r.solutions).toHaveLength(1);
        const s = r.solutions[0]!;
        expect(s.singular).toBe(true);
        expect(s.q[1]).toBe(0);
        expect(Math.abs(r.steps.cosTheta2)).toBe(1);
        expect(posErr(arm, s.q, p).cm).toBeLessThan(1e-9);
      }),
      { numRuns: 1000 },
    );
  });
  it('fully folded gives one solution with theta2 = pi', () => {
    const arm = wide([10.5, 9.8, 1]);
    const p = forward(arm, [0.4, Math.PI, 0.2]);
    const r = inverse(arm, p);
    expect(r.solutions).toHaveLength(1);
    expect(r.solutions[0]!.singular).toBe(true);
    expect(Math.abs(r.solutions[0]!.q[1])).toBe(Math.PI);
    expect(posErr(arm, r.solutions[0]!.q, p).cm).toBeLessThan(1e-9);
  });
  it('treats the reach circle as such only within rounding; near it, two solutions flagged singular', () => {
    const rMax = 10.5 + 9.8;
    const justOver = inverse(PAPER, { x: rMax + 1 + 1e-13, y: 0, phi: 0 });
    expect(justOver.reachable).toBe(true);
    expect(justOver.steps.cosTheta2Raw).toBeGreaterThan(1);
    expect(justOver.solutions[0]!.q).toEqual([0, 0, 0]);
    const justUnder = inverse(PAPER, { x: rMax + 1 - 1e-12, y: 0, phi: 0 });
    expect(justUnder.solutions).toHaveLength(2);
    expect(justUnder.solutions.every((s) => s.singular)).toBe(true);
    const over = inverse(PAPER, { x: rMax + 1 + 1e-6, y: 0, phi: 0 });
    expect(over.reachable).toBe(false);
    expect(over.reason).toMatch(/^beyond reach: r = 20\.300001 cm > 20\.300000 cm/);
  });
  it('a pose needing theta1 = 180 deg is within [0, 180] deg', () => {
    for (const q of [
      [Math.PI, 0, 0],
      [Math.PI, -deg(90), deg(90)],
      [Math.PI, -deg(120), deg(150)],
    ] as JointVector[]) {
      const s = solve(PAPER, forward(PAPER, q));
      expect(s.ok).toBe(true);
      if (s.ok) expect(qDist(s.q, q)).toBeLessThan(1e-7);
    }
  });
  it('shifts a joint by a whole turn into a range that crosses pi', () => {
    const arm: ArmModel = {
      ...PAPER,
      limits: [[deg(90), deg(270)], PAPER.limits[1], [deg(-180), deg(180)]],
      home: [deg(180), 0, 0],
    };
    const q: JointVector = [deg(200), deg(-60), deg(30)];
    const r = inverse(arm, forward(arm, q));
    const up = r.solutions.find((s) => s.elbow === 'up')!;
    expect(up.withinLimits).toBe(true);
    expect(up.q[0]).toBeCloseTo(deg(200), 12); // atan2 gives -160 deg
  });
});
