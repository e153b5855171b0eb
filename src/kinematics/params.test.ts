import { describe, expect, it } from 'vitest';
import { PAPER, PAPER_PEN_HOLDER } from '../arm/index';
import type { ArmModel } from '../arm/index';
import { InputError } from '../errors';
import { chainParams } from './params';
import { forward, forwardInto } from './forward';
import { ArmSolver } from './solver';

describe('chainParams (per-chain copy of the numbers the kinematics read)', () => {
  it('holds links then [min, max] per joint, and follows the arm passed when arms alternate', () => {
    for (const arm of [PAPER, PAPER_PEN_HOLDER, PAPER, PAPER_PEN_HOLDER]) {
      expect(Array.from(chainParams(arm))).toEqual([...arm.links, ...arm.limits.flat()]);
    }
    const other: ArmModel = { ...PAPER, links: [8, 7, 2] };
    const out = new Float64Array(3);
    expect(forwardInto(other, [0, 0, 0], out)[0]).toBe(17);
    expect(forward(PAPER, [0, 0, 0]).x).toBeCloseTo(21.3, 12);
    expect(forwardInto(other, [0, 0, 0], out)[0]).toBe(17);
  });

  it('gives a chain without limits the range (-inf, inf) for every joint', () => {
    const p = chainParams({ links: [10.5, 9.8, 1] });
    expect(Array.from(p)).toEqual([
      10.5,
      9.8,
      1,
      -Infinity,
      Infinity,
      -Infinity,
      Infinity,
      -Infinity,
      Infinity,
    ]);
  });

  it('validates an arm before its first use and refuses it every time after', () => {
    const bad = { ...PAPER, links: [10, -1, 1] } as unknown as ArmModel;
    for (let n = 0; n < 2; n++) {
      expect(() => forward(bad, [0, 0, 0])).toThrow(InputError);
      expect(() => new ArmSolver(bad).solveInto({ x: 10, y: 0, phi: 0 }, new Float64Array(3))).toThrow(
        /links\[1\] must be a positive finite length in cm, got -1/,
      );
    }
  });
});
