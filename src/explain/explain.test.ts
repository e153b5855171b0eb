import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, PAPER_PEN_HOLDER, deg, toDeg } from '../arm';
import type { JointVector } from '../arm';
import { forward, forwardFrames, inverse } from '../kinematics';
import { explainForward, explainInverse } from './index';
import type { Step } from './index';

const stepOf = (steps: readonly Step[], eq: string, label?: string) =>
  steps.find((s) => s.eq === eq && (label === undefined || s.label === label))!;

describe('explainInverse', () => {
  it("works the paper's goal (12, 10, 90 deg) with the numbers of the field notes", () => {
    const e = explainInverse(PAPER, { x: 12, y: 10, phi: deg(90) }, { current: [0, 0, 0] });
    // Eqs 13-14: the pen holder is 1 cm, pointing along +y.
    expect(stepOf(e.common, '13').value).toBeCloseTo(12, 12);
    expect(stepOf(e.common, '14').value).toBeCloseTo(9, 12);
    expect(stepOf(e.common, '13').substituted).toBe('12 − 1·cos(90°)');
    // Eq 15: (144 + 81 - 110.25 - 96.04) / (2 * 10.5 * 9.8) = 18.71 / 205.8
    expect(stepOf(e.common, '15').value).toBeCloseTo(18.71 / 205.8, 12);
    expect(e.reachable).toBe(true);
    expect(e.branches.map((b) => b.elbow)).toEqual(['up', 'down']);
    const [up, down] = e.branches;
    // Field notes section 1: (77.5, -84.8, 97.3) or (-3.7, 84.8, 8.9).
    expect(up!.q.map((v) => +toDeg(v).toFixed(1))).toEqual([77.5, -84.8, 97.3]);
    expect(down!.q.map((v) => +toDeg(v).toFixed(1))).toEqual([-3.7, 84.8, 8.9]);
    expect(up!.withinLimits).toBe(true);
    expect(down!.withinLimits).toBe(false);
    expect(down!.violations.join(' ')).toMatch(/θ1 = -3.7° is 3.7° below its min 0°/);
    expect(e.chosen).toBe('up');
    expect(up!.chosen && !down!.chosen).toBe(true);
    expect(e.why).toMatch(
      /^Only elbow up is within the joint limits: elbow down is outside the limits \(θ1 = -3.7°/,
    );
  });

  it('gives per branch the paper eqs 16, 17, 20-23 in order, then a limit check per joint', () => {
    const e = explainInverse(PAPER, { x: 16, y: 10, phi: deg(45) });
    for (const b of e.branches) {
      expect(b.steps.map((s) => s.eq)).toEqual(['16', '17', '20', '21', '22', '23', '', '', '']);
      const s1 = stepOf(b.steps, '20').value;
      const c1 = stepOf(b.steps, '21').value;
      expect(s1 * s1 + c1 * c1).toBeCloseTo(1, 12); // eqs 20-21 are a sine and a cosine
      expect(Math.sign(stepOf(b.steps, '16').value)).toBe(b.elbow === 'up' ? -1 : 1);
    }
  });

  it('agrees with the library on every reachable pose: same joints up to whole turns, FK returns the pose', () => {
    const poses = fc.record({
      x: fc.double({ min: -25, max: 25, noNaN: true }),
      y: fc.double({ min: -25, max: 25, noNaN: true }),
      phi: fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }),
    });
    fc.assert(
      fc.property(poses, fc.constantFrom(PAPER, PAPER_PEN_HOLDER), (pose, arm) => {
        const e = explainInverse(arm, pose);
        const lib = inverse(arm, pose);
        expect(e.reachable).toBe(lib.reachable);
        expect(e.branches.length).toBe(lib.solutions.length);
        e.branches.forEach((b, i) => {
          const raw = [stepOf(b.steps, '22').value, stepOf(b.steps, '17').value, stepOf(b.steps, '23').value];
          raw.forEach((v, j) => {
            const turns = (lib.solutions[i]!.q[j]! - v) / (2 * Math.PI);
            expect(Math.abs(turns - Math.round(turns))).toBeLessThan(1e-9);
          });
          for (const s of b.steps) expect(Number.isFinite(s.value)).toBe(true);
          const p = forward(arm, b.q);
          expect(Math.hypot(p.x - pose.x, p.y - pose.y)).toBeLessThan(1e-9);
        });
        if (e.chosen === null) expect(e.why).toMatch(/^No solution/);
      }),
      { numRuns: 300 },
    );
  });

  it('says why a pose beyond reach has no solution and stops at eq 15', () => {
    const e = explainInverse(PAPER, { x: 24, y: 0, phi: 0 });
    expect(e.reachable).toBe(false);
    expect(e.branches).toEqual([]);
    expect(e.chosen).toBeNull();
    expect(stepOf(e.common, '15').note).toMatch(/\|c2\| > 1/);
    expect(e.why).toMatch(/^No solution: beyond reach: r = 23(\.0)? cm > 20.3 cm/);
  });

  it('picks the elbow nearest the current joints when both are within the limits, and says by how much', () => {
    // A pose with both branches inside wide limits.
    const arm = {
      ...PAPER,
      limits: [
        [-Math.PI, Math.PI],
        [-Math.PI, Math.PI],
        [-Math.PI, Math.PI],
      ] as const,
    };
    const pose = { x: 12, y: 10, phi: deg(90) };
    const nearDown: JointVector = [deg(-3), deg(80), deg(10)];
    const e = explainInverse(arm, pose, { current: nearDown });
    expect(e.chosen).toBe('down');
    expect(e.why).toMatch(
      /elbow down is nearer the current joints \(−3°, 80°, 10°\): \d+(\.\d)?° of joint travel against \d+(\.\d)?° for elbow up/,
    );
    const asked = explainInverse(arm, pose, { current: nearDown, prefer: 'up' });
    expect(asked.chosen).toBe('up');
    expect(asked.why).toBe('Elbow up was asked for and is within the joint limits.');
  });

  it('explains falling back when the asked-for elbow is out of limits', () => {
    const e = explainInverse(PAPER, { x: 12, y: 10, phi: deg(90) }, { prefer: 'down' });
    expect(e.chosen).toBe('up');
    expect(e.why).toMatch(
      /^Elbow down was asked for, but elbow down is outside the limits .*; elbow up is within them\.$/,
    );
  });

  it('shows a whole-turn shift into the range in the limit check', () => {
    // Home of the paper arm: theta1 = 0 in [0, 180]; phi = 180 deg puts theta3 at 180 deg.
    const arm = {
      ...PAPER,
      limits: [
        [0, Math.PI],
        [-deg(120), 0],
        [deg(90), deg(270)],
      ] as const,
      home: [0, 0, deg(180)] as const,
    };
    const pose = forward(arm, [deg(10), deg(-20), deg(200)]);
    const e = explainInverse(arm, pose);
    const b = e.branches.find((x) => x.chosen)!;
    const check3 = b.steps.filter((s) => s.eq === '')[2]!;
    expect(check3.note).toMatch(/shifted by a whole turn/);
    expect(check3.substituted).toMatch(/\+ 360° = 200°/);
  });

  it('handles full stretch as one singular solution, with no NaN', () => {
    const e = explainInverse(PAPER, { x: 21.3, y: 0, phi: 0 });
    expect(e.branches).toHaveLength(1);
    expect(e.branches[0]!.singular).toBe(true);
    expect(e.why).toMatch(/singular/);
    for (const s of [...e.common, ...e.branches[0]!.steps]) expect(s.result).not.toMatch(/NaN/);
  });
});

describe('explainForward', () => {
  const q: JointVector = [deg(60), deg(60), deg(60)];

  it("prints the paper's chain (eqs 3-8) whose last matrix is the pen pose", () => {
    const f = explainForward(PAPER, q);
    expect(f.chain.map((m) => m.eq)).toEqual(['3', '4', '5', '6', '7', '8']);
    const t0tool = f.chain[5]!.rows;
    // Figure 11's pose: x = 5.25 - 4.9 - 1 = -0.65, y = 10.5 sin60 + 9.8 sin120 = 17.58, phi = 180.
    expect(t0tool[0]![3]).toBeCloseTo(-0.65, 12);
    expect(t0tool[1]![3]).toBeCloseTo((10.5 + 9.8) * Math.sin(deg(60)), 12);
    expect(t0tool[0]![0]).toBeCloseTo(-1, 12); // c123 = cos 180
    expect(f.pose.x).toBeCloseTo(-0.65, 12);
    // eq 4 carries l1 in its translation, eq 3 none.
    expect(f.chain[0]!.rows[0]![3]).toBe(0);
    expect(f.chain[1]!.rows[0]![3]).toBe(10.5);
    expect(f.chain[3]!.rows[0]![3]).toBe(1);
  });

  it('multiplies the chain and the standard DH links (eq 2) to the same 0Ttool as the library', () => {
    fc.assert(
      fc.property(
        fc.tuple(
          fc.double({ min: -4, max: 4, noNaN: true }),
          fc.double({ min: -4, max: 4, noNaN: true }),
          fc.double({ min: -4, max: 4, noNaN: true }),
        ),
        (qq) => {
          const f = explainForward(PAPER_PEN_HOLDER, qq);
          type M = readonly (readonly number[])[];
          const mul = (A: M, B: M): number[][] =>
            A.map((row) => B[0]!.map((_, c) => row.reduce((s, v, k) => s + v * B[k]![c]!, 0)));
          const eye: M = [0, 1, 2, 3].map((i) => [0, 1, 2, 3].map((j) => (i === j ? 1 : 0)));
          const chain = f.chain.slice(0, 4).reduce<M>((acc, m) => mul(acc, m.rows), eye);
          const links = f.links.reduce<M>((acc, m) => mul(acc, m.rows), eye);
          const lib = forwardFrames(PAPER_PEN_HOLDER, qq)[4]!;
          for (let r = 0; r < 4; r++)
            for (let c = 0; c < 4; c++) {
              expect(chain[r]![c]).toBeCloseTo(lib[c * 4 + r]!, 10);
              expect(links[r]![c]).toBeCloseTo(lib[c * 4 + r]!, 10);
              expect(f.chain[5]!.rows[r]![c]).toBe(lib[c * 4 + r]! === 0 ? 0 : lib[c * 4 + r]);
            }
        },
      ),
      { numRuns: 200 },
    );
  });

  it('lists the DH table of Table 1 with the current joint angles', () => {
    const f = explainForward(PAPER, q);
    expect(f.dh.map((r) => [r.link, r.alpha, r.a, r.d])).toEqual([
      [1, 0, 10.5, 0],
      [2, 0, 9.8, 0],
      [3, 0, 1, 0],
    ]);
    expect(f.dh.map((r) => r.theta)).toEqual([...q]);
  });
});
