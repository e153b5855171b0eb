/** The one elbow rule, and its use by solveInto, chooseSolution, solve and the Cartesian follower. */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, PAPER_PEN_HOLDER, deg, type Chain, type JointVector, type Pose } from '../arm/index';
import {
  ELBOW_PREFERENCES,
  chooseSolution,
  elbowOf,
  forward,
  inverse,
  pickElbow,
  solve,
  ArmSolver,
  type BranchFacts,
  type ElbowPreference,
} from './index';
import { ctraj } from '../trajectory/ctraj';

const facts = (f: Partial<BranchFacts>): BranchFacts => ({
  upOk: true,
  downOk: true,
  merged: false,
  travelUp: NaN,
  travelDown: NaN,
  ...f,
});

describe('pickElbow: one rule', () => {
  it('prefers the elbow asked for, falls back to the other unless strict', () => {
    expect(pickElbow(facts({}), 'down')).toBe('down');
    expect(pickElbow(facts({ travelUp: 9, travelDown: 1 }), 'up')).toBe('up');
    expect(pickElbow(facts({ downOk: false }), 'down')).toBe('up');
    expect(pickElbow(facts({ downOk: false }), 'down', true)).toBeNull();
  });

  it('takes a merged (singular) solution as either elbow, also when strict', () => {
    expect(pickElbow(facts({ upOk: false, merged: true }), 'up', true)).toBe('down');
    expect(pickElbow(facts({ downOk: false, merged: true }), 'down', true)).toBe('up');
  });

  it('otherwise the branch nearest the current joints, ties and no current to elbow up', () => {
    expect(pickElbow(facts({ travelUp: 2, travelDown: 1 }))).toBe('down');
    expect(pickElbow(facts({ travelUp: 1, travelDown: 2 }))).toBe('up');
    expect(pickElbow(facts({ travelUp: 1, travelDown: 1 }))).toBe('up');
    expect(pickElbow(facts({}))).toBe('up');
    expect(pickElbow(facts({ upOk: false }))).toBe('down');
    expect(pickElbow(facts({ upOk: false, downOk: false }))).toBeNull();
    expect(pickElbow(facts({ upOk: false, downOk: false }), 'up')).toBeNull();
  });

  it('elbowOf reads the branch of theta2 in any turn (320° is -40°, elbow up)', () => {
    expect([deg(-40), deg(320), deg(-400), deg(40), deg(-320), 0, Math.PI, -Math.PI].map(elbowOf)).toEqual([
      'up',
      'up',
      'up',
      'down',
      'down',
      'down',
      'down',
      'down',
    ]);
  });

  it('refuses an unknown preference by name', () => {
    const bad = { prefer: 'left' as ElbowPreference };
    expect(() => solve(PAPER, { x: 12, y: 10, phi: 0 }, bad)).toThrow(
      /prefer must be one of nearest, up, down, got "left"/,
    );
    expect(() => new ArmSolver(PAPER).solveInto({ x: 12, y: 10, phi: 0 }, [0, 0, 0], bad)).toThrow(
      /prefer must be one of/,
    );
  });
});

/** A plain chain whose joints each turn a full turn, [-pi, pi]. */
const TURN = [-Math.PI, Math.PI] as const;
const free = (links: readonly [number, number, number]): Chain => ({ links, limits: [TURN, TURN, TURN] });

describe('every caller chooses by the same rule', () => {
  const len = fc.double({ min: 0.5, max: 25, noNaN: true });
  const arm = fc.oneof(
    fc.constant<Chain>(PAPER),
    fc.constant<Chain>(PAPER_PEN_HOLDER),
    fc.tuple(len, len, len).map(free),
  );
  const ang = fc.double({ min: -4, max: 4, noNaN: true });
  const coord = fc.double({ min: -35, max: 35, noNaN: true });
  const pref = fc.constantFrom(...ELBOW_PREFERENCES);

  it('property: solveInto, chooseSolution and the first sample of a Cartesian line agree', () => {
    fc.assert(
      fc.property(arm, coord, coord, ang, fc.tuple(ang, ang, ang), pref, (a, x, y, phi, current, prefer) => {
        const pose: Pose = { x, y, phi };
        const out = [NaN, NaN, NaN];
        const e = new ArmSolver(a).solveInto(pose, out, { current, prefer });
        const c = chooseSolution(inverse(a, pose, { current }), { current, prefer });
        if ((e === null) !== (c === null)) return false;
        const line = ctraj(a, pose, pose, [0, 1], { current, elbow: prefer });
        if (c === null) return !line.ok && line.sample === 0;
        if (!line.ok) return false;
        return (
          e === c.elbow &&
          out.every((v, j) => v === c.q[j]) &&
          line.q[0]!.every((v, j) => v === c.q[j]) &&
          line.q[1]!.every((v, j) => v === c.q[j])
        );
      }),
      { numRuns: 2000 },
    );
  });

  it('next to a singular pose, a preferred elbow is met by the merged solution on every path', () => {
    // Home is full stretch: one solution, labelled 'down', that counts as 'up' too.
    const home = { x: 21.3, y: 0, phi: 0 };
    const s = solve(PAPER, home, { prefer: 'up', strictElbow: true });
    expect(s.ok && s.solution.singular).toBe(true);
    expect(new ArmSolver(PAPER).solveInto(home, [0, 0, 0], { prefer: 'up', strictElbow: true })).toBe('down');
    expect(ctraj(PAPER, home, home, [0, 1], { elbow: 'up' }).ok).toBe(true);
    // |sin theta2| just under the tolerance: two solutions listed, both flagged singular.
    const q: JointVector = [deg(10), -5e-7, deg(20)];
    // PAPER's theta2 range is [-120, 0] deg: elbow down (theta2 = +5e-7) is 5e-7 rad outside, within
    // the 1e-6 tolerance, so both qualify; with 'down' strict, both entry points take elbow down.
    const pose = forward(PAPER, q);
    const r = inverse(PAPER, pose);
    expect(r.solutions.map((x) => x.singular)).toEqual([true, true]);
    const strictDown = { prefer: 'down', strictElbow: true } as const;
    expect(chooseSolution(r, strictDown)?.elbow).toBe(
      new ArmSolver(PAPER).solveInto(pose, [0, 0, 0], strictDown),
    );
  });
});
