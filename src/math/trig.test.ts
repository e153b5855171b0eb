import { describe, expect, it } from 'vitest';
import { PRESETS, deg } from '../arm/index';
import { mulberry32 as rng } from './random';
import { atan2, cos, sin, sincos } from './trig';

const out = new Float64Array(2);
function sc(x: number): [number, number] {
  sincos(x, out, 0);
  return [out[0]!, out[1]!];
}

/** Max |ours - Math| of sin and cos over the angles xs. */
function maxErr(xs: Iterable<number>): { sin: number; cos: number } {
  let es = 0,
    ec = 0;
  for (const x of xs) {
    const [s, c] = sc(x);
    es = Math.max(es, Math.abs(s - Math.sin(x)));
    ec = Math.max(ec, Math.abs(c - Math.cos(x)));
  }
  return { sin: es, cos: ec };
}

function* random(n: number, lo: number, hi: number, seed: number): Generator<number> {
  const r = rng(seed);
  for (let i = 0; i < n; i++) yield lo + (hi - lo) * r();
}

describe('sincos', () => {
  it('agrees with Math.sin / Math.cos to 4e-16 over 2e5 random angles in [-20 pi, 20 pi]', () => {
    const e = maxErr(random(200_000, -20 * Math.PI, 20 * Math.PI, 1));
    expect(e.sin).toBeLessThanOrEqual(4e-16);
    expect(e.cos).toBeLessThanOrEqual(4e-16);
  });

  it('agrees to 4e-16 over the joint range, next to the table points and out to |x| = 1e5', () => {
    for (const [n, lo, hi, seed] of [
      [50_000, -Math.PI, Math.PI, 2],
      [50_000, -1e5, 1e5, 3],
      [20_000, -1e-3, 1e-3, 4],
    ] as const) {
      const e = maxErr(random(n, lo, hi, seed));
      expect(e.sin).toBeLessThanOrEqual(4e-16);
      expect(e.cos).toBeLessThanOrEqual(4e-16);
    }
    // Around every j pi/32 (the table points and the half-way points where k rounds either way).
    const near: number[] = [];
    for (let j = -64; j <= 64; j++) {
      const c = (j * Math.PI) / 32;
      for (let d = -4; d <= 4; d++) near.push(c + d * 1e-17 * Math.max(1, Math.abs(c)), c * (1 + d * 2e-16));
    }
    const e = maxErr(near);
    expect(e.sin).toBeLessThanOrEqual(4e-16);
    expect(e.cos).toBeLessThanOrEqual(4e-16);
  });

  it('is exact (or as Math) at 0, +-pi/2, +-pi, 2 pi and the preset joint limits', () => {
    expect(sc(0)).toEqual([0, 1]);
    expect(sc(Math.PI / 2)).toEqual([1, Math.cos(Math.PI / 2)]);
    expect(sc(-Math.PI / 2)).toEqual([-1, Math.cos(-Math.PI / 2)]);
    expect(sc(Math.PI)).toEqual([Math.sin(Math.PI), -1]);
    expect(sc(-Math.PI)).toEqual([Math.sin(-Math.PI), -1]);
    expect(sc(2 * Math.PI)[1]).toBe(1);
    expect(Math.abs(sc(2 * Math.PI)[0] - Math.sin(2 * Math.PI))).toBeLessThan(1e-30);
    expect(sc(Math.PI)[0] / Math.sin(Math.PI)).toBeCloseTo(1, 14); // relative precision kept near 0
    const limits = PRESETS.flatMap((a) => a.limits.flat());
    for (const x of [...limits, deg(90), deg(-90), deg(45), deg(30), deg(60)]) {
      const [s, c] = sc(x);
      expect(Math.abs(s - Math.sin(x))).toBeLessThanOrEqual(2.3e-16);
      expect(Math.abs(c - Math.cos(x))).toBeLessThanOrEqual(2.3e-16);
    }
  });

  it('keeps signed zeros and gives NaN for NaN and infinities', () => {
    expect(Object.is(sc(-0)[0], -0)).toBe(true);
    expect(Object.is(sc(0)[0], 0)).toBe(true);
    expect(sc(-0)[1]).toBe(1);
    for (const x of [NaN, Infinity, -Infinity]) {
      expect(sc(x)).toEqual([NaN, NaN]);
      expect(sin(x)).toBeNaN();
      expect(cos(x)).toBeNaN();
    }
    expect(Object.is(sin(-0), -0)).toBe(true);
  });

  it('hands |x| > 1e5 to Math and writes at the index given', () => {
    for (const x of [1e5 + 1, -3e7, 1e300]) expect(sc(x)).toEqual([Math.sin(x), Math.cos(x)]);
    const o = new Float64Array(6).fill(7);
    sincos(0.5, o, 3);
    expect([o[0], o[1], o[2], o[5]]).toEqual([7, 7, 7, 7]);
    expect([o[3], o[4]]).toEqual([sin(0.5), cos(0.5)]);
  });

  it('sin and cos are sincos halves', () => {
    for (const x of random(1000, -10, 10, 5)) expect([sin(x), cos(x)]).toEqual(sc(x));
  });
});

describe('atan2', () => {
  const ulp = (v: number) => 2 ** (Math.floor(Math.log2(Math.abs(v))) - 52);

  it('agrees with Math.atan2 over 2e5 random points in all quadrants, ratios up to 1e6', () => {
    const r = rng(11);
    let small = 0,
      large = 0,
      ulps = 0;
    for (let k = 0; k < 200_000; k++) {
      const y = (r() < 0.5 ? -1 : 1) * Math.exp((2 * r() - 1) * 6.9);
      const x = (r() < 0.5 ? -1 : 1) * Math.exp((2 * r() - 1) * 6.9);
      const m = Math.atan2(y, x);
      const e = Math.abs(atan2(y, x) - m);
      if (Math.abs(m) <= 1) small = Math.max(small, e);
      else large = Math.max(large, e);
      ulps = Math.max(ulps, e / ulp(m));
    }
    expect(small).toBeLessThanOrEqual(2.3e-16);
    expect(large).toBeLessThanOrEqual(4.5e-16);
    expect(ulps).toBeLessThanOrEqual(2);
  });

  it('agrees at and next to the table points, the octant edges and the calls IK makes', () => {
    const pts: [number, number][] = [];
    for (let i = 0; i <= 32; i++)
      for (const d of [-1e-15, 0, 1e-15])
        for (const sy of [1, -1])
          for (const sx of [1, -1]) pts.push([sy * (i / 32 + d), sx], [sy, sx * (i / 32 + d)]);
    // theta2 = atan2(s2, c2) over the circle, theta1's arguments at cm scale.
    const r = rng(12);
    for (let k = 0; k < 20_000; k++) {
      const a = (2 * r() - 1) * Math.PI;
      pts.push([Math.sin(a), Math.cos(a)], [30 * Math.sin(a) * r(), 30 * Math.cos(a) * r()]);
    }
    for (const [y, x] of pts) {
      const m = Math.atan2(y, x);
      expect(Math.abs(atan2(y, x) - m), `atan2(${y}, ${x})`).toBeLessThanOrEqual(
        Math.abs(m) <= 1 ? 2.3e-16 : 4.5e-16,
      );
    }
  });

  it('is exact at the axes, the diagonals and tiny or huge ratios', () => {
    expect(atan2(1, 1)).toBe(Math.PI / 4);
    expect(atan2(-1, -1)).toBe((-3 * Math.PI) / 4);
    expect(atan2(1, -1)).toBe(Math.atan2(1, -1));
    expect(atan2(2, 0)).toBe(Math.PI / 2);
    expect(atan2(-2, 0)).toBe(-Math.PI / 2);
    expect(atan2(0, -1)).toBe(Math.PI);
    expect(atan2(1e-300, 1)).toBe(1e-300);
    expect(atan2(1, 1e-300)).toBe(Math.PI / 2);
    expect(atan2(5e-324, 1e300)).toBe(Math.atan2(5e-324, 1e300));
    expect(atan2(1e300, 1e300)).toBe(Math.PI / 4);
  });

  it('keeps signed zeros, infinities and NaN as Math.atan2', () => {
    const specials = [0, -0, 1, -1, Infinity, -Infinity, NaN, 5e-324, -5e-324, 1.7e308];
    for (const y of specials)
      for (const x of specials)
        expect(Object.is(atan2(y, x), Math.atan2(y, x)), `atan2(${y}, ${x})`).toBe(true);
  });
});
