import { describe, expect, it } from 'vitest';
import { PAPER, PAPER_PEN_HOLDER, deg, toDeg } from '../arm/index';
import type { ArmModel, JointVector, Pose } from '../arm/index';
import { InputError } from '../errors';
import { chooseSolution, elbowsInRange, forward, inverse, solve } from './index';

const pose = (x: number, y: number, phiDeg: number): Pose => ({ x, y, phi: deg(phiDeg) });
const degs = (q: JointVector) => q.map(toDeg);

function expectFkMatches(arm: ArmModel, q: JointVector, p: Pose) {
  const f = forward(arm, q);
  expect(Math.hypot(f.x - p.x, f.y - p.y)).toBeLessThan(1e-9);
  expect(Math.abs(Math.atan2(Math.sin(f.phi - p.phi), Math.cos(f.phi - p.phi)))).toBeLessThan(1e-9);
}

describe('inverse: the paper cases (field notes section 1)', () => {
  // [pose, elbow-up (in limits) branch, elbow-down branch], degrees, a = (10.5, 9.8, 1).
  const cases: [Pose, number[], number[]][] = [
    [pose(12, 10, 90), [77.46, -84.78, 97.32], [-3.72, 84.78, 8.94]],
    [pose(16, 10, 45), [58.42, -56.38, 42.96], [4.15, 56.38, -15.54]],
    [pose(10, 10, 45), [92.37, -99.39, 52.02], [-2.37, 99.39, -52.02]],
  ];
  for (const [p, up, down] of cases) {
    it(`PAPER reaches (${p.x}, ${p.y}, ${toDeg(p.phi)} deg) within limits on elbow up`, () => {
      const r = inverse(PAPER, p);
      expect(r.reachable).toBe(true);
      expect(r.reason).toBeNull();
      expect(r.solutions).toHaveLength(2);
      const [su, sd] = r.solutions;
      expect(su!.elbow).toBe('up');
      expect(su!.withinLimits).toBe(true);
      expect(su!.violations).toEqual([]);
      degs(su!.q).forEach((v, i) => expect(v).toBeCloseTo(up[i]!, 1));
      expect(sd!.elbow).toBe('down');
      expect(sd!.withinLimits).toBe(false);
      degs(sd!.q).forEach((v, i) => expect(v).toBeCloseTo(down[i]!, 1));
      expectFkMatches(PAPER, su!.q, p);
      expectFkMatches(PAPER, sd!.q, p);
      const s = solve(PAPER, p);
      expect(s.ok && s.solution.elbow).toBe('up');
    });
  }

  it('home: all zeros, one singular solution at full stretch', () => {
    const r = inverse(PAPER, pose(21.3, 0, 0));
    expect(r.solutions).toHaveLength(1);
    const s = r.solutions[0]!;
    expect(s.singular).toBe(true);
    expect(s.withinLimits).toBe(true);
    expect(s.q[0]).toBe(0);
    expect(s.q[1]).toBe(0);
    expect(Math.abs(s.q[2])).toBe(0);
    expect(forward(PAPER, PAPER.home)).toEqual({ x: 21.3, y: 0, phi: 0 });
  });

  it('PAPER_PEN_HOLDER reaches home and the three goals within its limits', () => {
    const expected: [Pose, number[]][] = [
      [pose(12, 10, 90), [51.11, -107.62, 146.51]],
      [pose(16, 10, 45), [76.86, -124.98, 93.12]],
      [pose(10, 10, 45), [113.86, -156.78, 87.92]],
    ];
    for (const [p, q] of expected) {
      const s = solve(PAPER_PEN_HOLDER, p);
      expect(s.ok).toBe(true);
      if (!s.ok) continue;
      degs(s.q).forEach((v, i) => expect(v).toBeCloseTo(q[i]!, 1));
      expectFkMatches(PAPER_PEN_HOLDER, s.q, p);
    }
    const home = solve(PAPER_PEN_HOLDER, pose(30.3, 0, 0));
    expect(home.ok && home.q).toEqual([0, 0, 0]);
  });

  it('the 10 cm pen holder does not reach (10, 10, 45 deg) within Table 1 limits (field notes)', () => {
    const table1: ArmModel = { ...PAPER_PEN_HOLDER, limits: PAPER.limits };
    const s = solve(table1, pose(10, 10, 45));
    expect(s.ok).toBe(false);
    if (!s.ok) expect(s.message).toMatch(/θ2 = -156\.8° \(min -120°\)/);
  });
});

describe('inverse: steps (the intermediate values of eqs 13-17)', () => {
  it('reports the wrist point, its distance, the reach bounds and cos / sin theta2', () => {
    const p = pose(12, 10, 90);
    const { steps, solutions } = inverse(PAPER, p);
    expect(steps.wx).toBeCloseTo(12 - 1 * Math.cos(p.phi), 14);
    expect(steps.wy).toBeCloseTo(10 - 1 * Math.sin(p.phi), 14);
    expect(steps.r).toBeCloseTo(Math.hypot(steps.wx, steps.wy), 14);
    expect([steps.rMin, steps.rMax]).toEqual([10.5 - 9.8, 10.5 + 9.8]);
    const c2 = (steps.r ** 2 - 10.5 ** 2 - 9.8 ** 2) / (2 * 10.5 * 9.8);
    expect(steps.cosTheta2Raw).toBeCloseTo(c2, 14);
    expect(steps.cosTheta2).toBeCloseTo(c2, 14);
    expect(steps.cosTheta2).toBeCloseTo(Math.cos(solutions[0]!.q[1]), 14);
    expect(steps.sinTheta2).toBeCloseTo(Math.abs(Math.sin(solutions[0]!.q[1])), 14);
  });
});

describe('inverse: unreachable poses say why', () => {
  it('beyond reach', () => {
    const r = inverse(PAPER, pose(25, 0, 0));
    expect(r.reachable).toBe(false);
    expect(r.solutions).toEqual([]);
    expect(r.reason).toBe(
      'beyond reach: r = 24.0 cm > 20.3 cm (the wrist, at (24.0, 0.0) cm, is farther from the base than a1 + a2)',
    );
    expect(r.steps.cosTheta2Raw).toBeGreaterThan(1);
  });
  it('inside the inner hole', () => {
    const r = inverse(PAPER, pose(1.3, 0, 0));
    expect(r.reachable).toBe(false);
    expect(r.reason).toMatch(/^inside the inner hole: r = 0\.3 cm < 0\.7 cm/);
  });
  it('distinguishes r just past the boundary from the boundary in the message', () => {
    const r = inverse(PAPER, pose(21.31, 0, 0));
    expect(r.reason).toMatch(/r = 20\.31 cm > 20\.30 cm/);
  });
  it('rejects non-finite poses with an InputError naming the field', () => {
    expect(() => inverse(PAPER, { x: NaN, y: 0, phi: 0 })).toThrow(
      /pose\.x must be a finite position in cm, got NaN/,
    );
    expect(() => inverse(PAPER, { x: 0, y: Infinity, phi: 0 })).toThrow(InputError);
    expect(() => inverse(PAPER, { x: 0, y: 0, phi: -Infinity })).toThrow(/pose\.phi .* got -Infinity/);
  });
});

describe('chooseSolution', () => {
  const wide: ArmModel = {
    ...PAPER,
    name: 'wide',
    limits: [
      [-Math.PI, Math.PI],
      [-Math.PI, Math.PI],
      [-Math.PI, Math.PI],
    ],
  };
  it('picks the branch nearest the current configuration', () => {
    const r = inverse(wide, pose(12, 10, 90));
    const up = r.solutions.find((s) => s.elbow === 'up')!;
    const down = r.solutions.find((s) => s.elbow === 'down')!;
    expect(chooseSolution(r, { current: [deg(80), deg(-80), deg(90)] })).toBe(up);
    expect(chooseSolution(r, { current: [0, deg(80), 0] })).toBe(down);
  });
  it('honours a preferred elbow, falling back unless strict', () => {
    const r = inverse(PAPER, pose(12, 10, 90));
    expect(chooseSolution(r, { prefer: 'up' })!.elbow).toBe('up');
    expect(chooseSolution(r, { prefer: 'down' })!.elbow).toBe('up');
    expect(chooseSolution(r, { prefer: 'down', strictElbow: true })).toBeNull();
    const s = solve(PAPER, pose(12, 10, 90), { prefer: 'down', strictElbow: true });
    expect(s.ok).toBe(false);
    if (!s.ok)
      expect(s.message).toMatch(/^elbow down would need θ1 = -3\.7° \(min 0°\), θ2 = 84\.8° \(max 0°\)$/);
  });
  it('returns null when no solution is within limits', () => {
    expect(chooseSolution(inverse(PAPER, pose(25, 0, 0)))).toBeNull();
  });
});

describe('elbowsInRange: the branches an arm’s θ2 range allows', () => {
  it('the paper arms (θ2 in [-120, 0] and [-165, 0] deg) have elbow up only', () => {
    expect(elbowsInRange(PAPER)).toEqual({ up: true, down: false });
    expect(elbowsInRange(PAPER_PEN_HOLDER)).toEqual({ up: true, down: false });
  });
  it('a θ2 range either side of 0 has both; one above 0 has down only', () => {
    const both: ArmModel = { ...PAPER, limits: [PAPER.limits[0], [deg(-120), deg(120)], PAPER.limits[2]] };
    const down: ArmModel = { ...PAPER, limits: [PAPER.limits[0], [0, deg(120)], PAPER.limits[2]] };
    expect(elbowsInRange(both)).toEqual({ up: true, down: true });
    expect(elbowsInRange(down)).toEqual({ up: false, down: true });
  });
  it('agrees with solve: an elbow it rules out is never given, even where the pose is reachable', () => {
    const s = solve(PAPER, pose(12, 10, 90), { prefer: 'down', strictElbow: true });
    expect(s.ok).toBe(false);
  });
});
