/** The kinematics take a plain chain { links, limits? }, as a robot made from link lengths. */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, deg, wrapAngle, type Chain, type JointVector } from '../arm/index';
import {
  forward,
  forwardFrames,
  forwardInto,
  inverse,
  isSingular,
  jacobian,
  manipulability,
  sampleWorkspace,
  solve,
  ArmSolver,
} from './index';
import { InputError } from '../errors';

const LINKS = [10.5, 9.8, 1] as const;

describe('a plain chain { links, limits? }', () => {
  it('forward({ links: [10.5, 9.8, 1] }, q) works, with no name, speeds, accelerations or home', () => {
    expect(forward({ links: [10.5, 9.8, 1] }, [0, 0, 0])).toEqual({ x: 21.3, y: 0, phi: 0 });
    const q: JointVector = [deg(30), deg(-40), deg(20)];
    expect(forward({ links: LINKS }, q)).toEqual(forward(PAPER, q));
    expect(Array.from(forwardInto({ links: LINKS }, q, new Float64Array(3)))).toEqual(
      Array.from(forwardInto(PAPER, q, new Float64Array(3))),
    );
    expect(forwardFrames({ links: LINKS }, q).map((m) => Array.from(m))).toEqual(
      forwardFrames(PAPER, q).map((m) => Array.from(m)),
    );
    expect(jacobian({ links: LINKS }, q)).toEqual(jacobian(PAPER, q));
    expect(manipulability({ links: LINKS }, q)).toBe(manipulability(PAPER, q));
    expect(isSingular({ links: LINKS }, [0, 0, 0])).toBe(true);
  });

  it('with limits, gives what the full arm model gives', () => {
    const chain: Chain = { links: PAPER.links, limits: PAPER.limits };
    const pose = { x: 12, y: 10, phi: deg(90) };
    expect(inverse(chain, pose)).toEqual(inverse(PAPER, pose));
    expect(solve(chain, pose, { current: [0, 0, 0] })).toEqual(solve(PAPER, pose, { current: [0, 0, 0] }));
    const w = sampleWorkspace(chain, 0, { resolutionCm: 1 });
    expect(w.count).toBe(sampleWorkspace(PAPER, 0, { resolutionCm: 1 }).count);
  });

  it('without limits every joint is free: both branches within limits, principal values', () => {
    const r = inverse({ links: LINKS }, { x: 12, y: 10, phi: deg(90) });
    expect(r.limits).toBeUndefined();
    expect(r.solutions.map((s) => s.withinLimits)).toEqual([true, true]);
    for (const s of r.solutions) for (const v of s.q) expect(v).toBe(wrapAngle(v));
    // Elbow down is outside PAPER's limits, but a free chain may take it.
    const down = solve(
      { links: LINKS },
      { x: 12, y: 10, phi: deg(90) },
      { prefer: 'down', strictElbow: true },
    );
    expect(down.ok && down.solution.elbow).toBe('down');
    const w = sampleWorkspace({ links: LINKS }, 0, { resolutionCm: 1 });
    expect(Array.from(w.reachable)).toEqual(Array.from(w.geometric));
  });

  it('property: a free chain solves every pose it can reach back to that pose, never NaN', () => {
    const len = fc.double({ min: 0.5, max: 25, noNaN: true });
    const ang = fc.double({ min: -10, max: 10, noNaN: true });
    fc.assert(
      fc.property(fc.tuple(len, len, len), fc.tuple(ang, ang, ang), (links, q) => {
        const chain = { links };
        const pose = forward(chain, q);
        const out = [NaN, NaN, NaN];
        const elbow = new ArmSolver(chain).solveInto(pose, out);
        if (elbow === null) return false;
        const back = forward(chain, out as unknown as JointVector);
        const scale = links[0] + links[1] + links[2];
        return (
          out.every(Number.isFinite) &&
          Math.hypot(back.x - pose.x, back.y - pose.y) <= 1e-9 * scale &&
          Math.abs(wrapAngle(back.phi - pose.phi)) <= 1e-9
        );
      }),
      { numRuns: 2000 },
    );
  });

  it('refuses a bad chain with every problem named, on every entry point', () => {
    const bad = [
      [{ links: [10, -1, 1] }, /links\[1\] must be a positive finite length in cm, got -1/],
      [{ links: [10, 9] }, /links must have exactly 3 entries \(one per joint\), got 2/],
      [
        {
          links: LINKS,
          limits: [
            [0, 1],
            [1, 0],
            [0, 1],
          ],
        },
        /limits\[1\] min must be less than max/,
      ],
      [{ links: LINKS, limits: [[0, 1]] }, /limits must have exactly 3 \[min, max\] pairs/],
      [null, /chain must be an object \{ links: \[a1, a2, a3\] \(cm\), limits\? \}, got null/],
    ] as const;
    for (const [chain, msg] of bad) {
      const c = chain as unknown as Chain;
      expect(() => forward(c, [0, 0, 0])).toThrow(msg);
      expect(() => inverse(c, { x: 1, y: 0, phi: 0 })).toThrow(InputError);
      expect(() => jacobian(c, [0, 0, 0])).toThrow(msg);
      expect(() => isSingular(c, [0, 0, 0])).toThrow(msg);
      expect(() => sampleWorkspace(c, 0)).toThrow(msg);
    }
  });
});
