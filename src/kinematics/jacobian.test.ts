import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, PAPER_PEN_HOLDER, deg } from '../arm/index';
import type { JointVector } from '../arm/index';
import { forward, isSingular, jacobian, manipulability } from './index';

const angle = fc.double({ min: -7, max: 7, noNaN: true });
const qArb = fc.tuple(angle, angle, angle);

const det3 = (m: number[][]) =>
  m[0]![0]! * (m[1]![1]! * m[2]![2]! - m[1]![2]! * m[2]![1]!) -
  m[0]![1]! * (m[1]![0]! * m[2]![2]! - m[1]![2]! * m[2]![0]!) +
  m[0]![2]! * (m[1]![0]! * m[2]![1]! - m[1]![1]! * m[2]![0]!);

describe('jacobian', () => {
  it('agrees with central finite differences of forward()', () => {
    const h = 1e-6;
    fc.assert(
      fc.property(qArb, (q) => {
        const J = jacobian(PAPER_PEN_HOLDER, q);
        for (let j = 0; j < 3; j++) {
          const qp = [...q] as [number, number, number];
          const qm = [...q] as [number, number, number];
          qp[j] = qp[j]! + h;
          qm[j] = qm[j]! - h;
          const fp = forward(PAPER_PEN_HOLDER, qp),
            fm = forward(PAPER_PEN_HOLDER, qm);
          const dphi = Math.atan2(Math.sin(fp.phi - fm.phi), Math.cos(fp.phi - fm.phi));
          const fd = [(fp.x - fm.x) / (2 * h), (fp.y - fm.y) / (2 * h), dphi / (2 * h)];
          for (let i = 0; i < 3; i++) if (Math.abs(J[i]![j]! - fd[i]!) > 1e-6) return false;
        }
        return true;
      }),
      { numRuns: 1000 },
    );
  });
  it('is 3x3 with the phi row all ones; det J = a1 a2 sin(theta2)', () => {
    fc.assert(
      fc.property(qArb, (q) => {
        const J = jacobian(PAPER, q);
        if (J.length !== 3 || J.some((r) => r.length !== 3)) return false;
        if (J[2]!.some((v) => v !== 1)) return false;
        return Math.abs(det3(J) - 10.5 * 9.8 * Math.sin(q[1])) < 1e-11;
      }),
      { numRuns: 1000 },
    );
  });
});

describe('manipulability and singularities', () => {
  it('is |det J|, largest at theta2 = +-90 deg', () => {
    fc.assert(
      fc.property(
        qArb,
        (q) => Math.abs(manipulability(PAPER, q) - Math.abs(det3(jacobian(PAPER, q)))) < 1e-11,
      ),
      { numRuns: 500 },
    );
    expect(manipulability(PAPER, [0, deg(90), 0])).toBeCloseTo(10.5 * 9.8, 12);
    expect(manipulability(PAPER, [1, deg(-90), 2])).toBeCloseTo(10.5 * 9.8, 12);
  });
  it('is zero at full stretch and fold, where isSingular is true', () => {
    const stretched: JointVector = [0.7, 0, -0.3];
    const folded: JointVector = [0.7, Math.PI, -0.3];
    expect(manipulability(PAPER, stretched)).toBe(0);
    expect(manipulability(PAPER, folded)).toBeLessThan(1e-13);
    expect(isSingular(PAPER, stretched)).toBe(true);
    expect(isSingular(PAPER, folded)).toBe(true);
    expect(isSingular(PAPER, [0.7, -Math.PI, 0])).toBe(true);
    expect(isSingular(PAPER, [0, 2 * Math.PI, 0])).toBe(true);
    expect(isSingular(PAPER, [0, deg(-30), 0])).toBe(false);
    expect(isSingular(PAPER, [0, 1e-4, 0], 1e-3)).toBe(true);
    expect(isSingular(PAPER, [0, 1e-4, 0])).toBe(false);
  });
  it('validates its inputs', () => {
    expect(() => jacobian(PAPER, [0, NaN, 0])).toThrow(/q\[1\] \(theta2\) must be a finite angle/);
    expect(() => manipulability(PAPER, [0, 0] as unknown as JointVector)).toThrow(
      /q must be 3 finite joint angles/,
    );
    expect(() => isSingular(PAPER, [0, 0, 0], -1)).toThrow(/tol must be a finite number >= 0/);
  });
});
