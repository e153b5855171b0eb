import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { atan2, sincos } from './trig';

const out = new Float64Array(2);

/** Deterministic uniform numbers (mulberry32). */
function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

describe('sincos', () => {
  it('is within 4e-16 of Math over 200000 angles in [-4 pi, 4 pi], table ties included', () => {
    const r = rng(1);
    let worst = 0;
    for (let n = 0; n < 200000; n++) {
      // every other sample sits on a rounding tie k + 1/2 of the pi/32 grid, the largest |r|
      const x = n % 2 ? (r() - 0.5) * 8 * Math.PI : ((Math.floor(r() * 256) - 128 + 0.5) * Math.PI) / 32;
      sincos(x, out, 0);
      worst = Math.max(worst, Math.abs(out[0]! - Math.sin(x)), Math.abs(out[1]! - Math.cos(x)));
    }
    expect(worst).toBeLessThanOrEqual(4e-16);
  });
  it('matches Math.sin / Math.cos within 4e-16 for kinematic angles', () => {
    fc.assert(
      fc.property(fc.double({ min: -20, max: 20, noNaN: true }), (x) => {
        sincos(x, out, 0);
        return Math.abs(out[0]! - Math.sin(x)) <= 4e-16 && Math.abs(out[1]! - Math.cos(x)) <= 4e-16;
      }),
      { numRuns: 5000 },
    );
  });
  it('stays within 1e-15 for large arguments and falls back to Math beyond them', () => {
    fc.assert(
      fc.property(fc.double({ min: -1e6, max: 1e6, noNaN: true }), (x) => {
        sincos(x, out, 0);
        return Math.abs(out[0]! - Math.sin(x)) <= 1e-15 && Math.abs(out[1]! - Math.cos(x)) <= 1e-15;
      }),
      { numRuns: 2000 },
    );
  });
  it('is exact at 0 and multiples of pi/2 where the table is exact, and NaN for non-finite input', () => {
    sincos(0, out, 0);
    expect([out[0], out[1]]).toEqual([0, 1]);
    sincos(Math.PI / 2, out, 0);
    expect(out[0]).toBe(1);
    expect(Math.abs(out[1]!)).toBeLessThan(1e-16);
    sincos(NaN, out, 0);
    expect(out[0]).toBeNaN();
    sincos(Infinity, out, 0);
    expect(out[1]).toBeNaN();
  });
});

describe('atan2', () => {
  it('matches Math.atan2 within 1e-15 rad over all quadrants', () => {
    const coord = fc.oneof(
      fc.double({ min: -100, max: 100, noNaN: true }),
      fc.constantFrom(0, -0, 1e-300, -1e-300),
    );
    fc.assert(
      fc.property(coord, coord, (y, x) => {
        const a = atan2(y, x),
          m = Math.atan2(y, x);
        // Math gives -pi for atan2(-0, x < 0); this gives pi (the same angle, in (-pi, pi]).
        if (Math.abs(m) === Math.PI && Math.abs(a) === Math.PI) return true;
        return Math.abs(a - m) <= 1e-15;
      }),
      { numRuns: 5000 },
    );
  });
  it('handles the axes, the diagonal and special values', () => {
    expect(atan2(0, 1)).toBe(0);
    expect(atan2(1, 0)).toBe(Math.PI / 2);
    expect(atan2(-1, 0)).toBe(-Math.PI / 2);
    expect(atan2(0, -1)).toBe(Math.PI);
    expect(atan2(-0, -1)).toBe(Math.PI);
    expect(atan2(1, 1)).toBeCloseTo(Math.PI / 4, 15);
    expect(atan2(0, 0)).toBe(0);
    expect(atan2(NaN, 1)).toBeNaN();
    expect(atan2(1, Infinity)).toBe(0);
  });
});
