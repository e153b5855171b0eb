import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, PAPER_PEN_HOLDER, deg } from '../arm/index';
import type { JointVector } from '../arm/index';
import { InputError } from '../errors';
import { at, dhTransform, forward, forwardFrames, forwardInto, identity, multiply } from './index';

const angle = fc.double({ min: -10, max: 10, noNaN: true });
const qArb = fc.tuple(angle, angle, angle);

/** Eq 8 written out with Math.sin / Math.cos, the reference. */
function eq8(links: readonly number[], q: JointVector) {
  const [a1, a2, a3] = links as [number, number, number];
  const t1 = q[0],
    t12 = t1 + q[1],
    t123 = t12 + q[2];
  return {
    x: a1 * Math.cos(t1) + a2 * Math.cos(t12) + a3 * Math.cos(t123),
    y: a1 * Math.sin(t1) + a2 * Math.sin(t12) + a3 * Math.sin(t123),
  };
}

describe('dhTransform (eqs 1-2)', () => {
  it('lays out Rot(z, theta) Trans(z, d) Trans(x, a) Rot(x, alpha) column-major', () => {
    const th = 0.3,
      al = 0.7,
      a = 2,
      d = 5;
    const m = dhTransform(a, al, d, th);
    const rows = [
      [Math.cos(th), -Math.cos(al) * Math.sin(th), Math.sin(al) * Math.sin(th), a * Math.cos(th)],
      [Math.sin(th), Math.cos(al) * Math.cos(th), -Math.sin(al) * Math.cos(th), a * Math.sin(th)],
      [0, Math.sin(al), Math.cos(al), d],
      [0, 0, 0, 1],
    ];
    for (let r = 0; r < 4; r++) for (let c = 0; c < 4; c++) expect(at(m, r, c)).toBeCloseTo(rows[r]![c]!, 15);
    // column-major: translation in elements 12..14 as in three.js Matrix4.elements
    expect([m[12], m[13], m[14], m[15]]).toEqual([a * Math.cos(th), a * Math.sin(th), d, 1]);
  });
  it('is eq 3 for a = 0, alpha = 0, d = 0', () => {
    const m = dhTransform(0, 0, 0, 1.1);
    expect(Array.from(m, (v) => v + 0)).toEqual([
      Math.cos(1.1),
      Math.sin(1.1),
      0,
      0,
      -Math.sin(1.1),
      Math.cos(1.1),
      0,
      0,
      0,
      0,
      1,
      0,
      0,
      0,
      0,
      1,
    ]);
  });
  it('multiply composes transforms (identity is neutral)', () => {
    const a = dhTransform(1, 0.2, 0.5, 0.4);
    expect(Array.from(multiply(identity(), a))).toEqual(Array.from(a));
    const b = multiply(dhTransform(0, 0, 0, 0.3), dhTransform(0, 0, 0, 0.4));
    const c = dhTransform(0, 0, 0, 0.7);
    for (let i = 0; i < 16; i++) expect(b[i]).toBeCloseTo(c[i]!, 15);
  });
});

describe('forward (eq 8)', () => {
  it('home is (21.3, 0, 0) for PAPER and (30.3, 0, 0) with the pen holder', () => {
    expect(forward(PAPER, [0, 0, 0])).toEqual({ x: 21.3, y: 0, phi: 0 });
    expect(forward(PAPER_PEN_HOLDER, [0, 0, 0])).toEqual({ x: 30.3, y: 0, phi: 0 });
  });
  it('the all-60-degree pose of Fig 11', () => {
    const p = forward(PAPER, [deg(60), deg(60), deg(60)]);
    expect(p.x).toBeCloseTo(10.5 * 0.5 - 9.8 * 0.5 - 1, 12);
    expect(p.y).toBeCloseTo(10.5 * Math.sin(deg(60)) + 9.8 * Math.sin(deg(120)), 12);
    expect(p.phi).toBeCloseTo(Math.PI, 15);
  });
  it('agrees with eq 8 (Math.sin / Math.cos) within 3e-14 cm (a few ulp of 30 cm); phi wrapped to (-pi, pi]', () => {
    fc.assert(
      fc.property(qArb, (q) => {
        const p = forward(PAPER_PEN_HOLDER, q);
        const r = eq8(PAPER_PEN_HOLDER.links, q);
        const dphi = Math.abs(Math.sin(p.phi - (q[0] + q[1] + q[2])));
        return (
          Math.abs(p.x - r.x) < 3e-14 &&
          Math.abs(p.y - r.y) < 3e-14 &&
          dphi < 1e-14 &&
          p.phi > -Math.PI &&
          p.phi <= Math.PI
        );
      }),
      { numRuns: 3000 },
    );
  });
  it('forwardInto writes the same numbers as forward', () => {
    const out = new Float64Array(3);
    fc.assert(
      fc.property(qArb, (q) => {
        const p = forward(PAPER, q);
        forwardInto(PAPER, q, out);
        return out[0] === p.x && out[1] === p.y && out[2] === p.phi;
      }),
      { numRuns: 500 },
    );
  });
  it('rejects bad joint vectors with messages that say what is allowed', () => {
    expect(() => forward(PAPER, [0, NaN, 0])).toThrow(
      'q[1] (theta2) must be a finite angle in radians, got NaN',
    );
    expect(() => forward(PAPER, [Infinity, 0, 0])).toThrow(/q\[0\] .* got Infinity/);
    expect(() => forward(PAPER, [0, 0] as unknown as JointVector)).toThrow(
      /q must be 3 finite joint angles \[theta1, theta2, theta3\] in radians, got \[0,0\] of length 2/,
    );
    expect(() => forward(PAPER, null as unknown as JointVector)).toThrow(InputError);
    expect(() => forward({ ...PAPER, links: [1, -2, 1] }, [0, 0, 0])).toThrow(
      /links\[1\] must be a positive/,
    );
  });
});

describe('forwardFrames', () => {
  it('gives base, shoulder, elbow, wrist and pen frames; the last is the DH chain product', () => {
    fc.assert(
      fc.property(qArb, (q) => {
        const f = forwardFrames(PAPER_PEN_HOLDER, q);
        expect(f).toHaveLength(5);
        expect(Array.from(f[0]!)).toEqual(Array.from(identity()));
        const [a1, a2, a3] = PAPER_PEN_HOLDER.links;
        const chain = multiply(
          multiply(dhTransform(a1, 0, 0, q[0]), dhTransform(a2, 0, 0, q[1])),
          dhTransform(a3, 0, 0, q[2]),
        );
        for (let i = 0; i < 16; i++) expect(Math.abs(f[4]![i]! - chain[i]!)).toBeLessThan(1e-13);
        // origins: shoulder at the base, elbow a1 out, wrist a2 further, pen = forward()
        expect([f[1]![12], f[1]![13]]).toEqual([0, 0]);
        expect(Math.hypot(f[2]![12]!, f[2]![13]!)).toBeCloseTo(a1, 12);
        expect(Math.hypot(f[3]![12]! - f[2]![12]!, f[3]![13]! - f[2]![13]!)).toBeCloseTo(a2, 12);
        const p = forward(PAPER_PEN_HOLDER, q);
        expect(f[4]![12]).toBeCloseTo(p.x, 12);
        expect(f[4]![13]).toBeCloseTo(p.y, 12);
        // frame i is rotated by theta1 + ... + theta_i (x axis = column 0)
        expect(Math.atan2(f[2]![1]!, f[2]![0]!)).toBeCloseTo(
          Math.atan2(Math.sin(q[0] + q[1]), Math.cos(q[0] + q[1])),
          12,
        );
      }),
      { numRuns: 200 },
    );
  });
});
