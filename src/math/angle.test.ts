import { describe, expect, it } from 'vitest';
import { wrapAngle } from '../arm/units';
import { wrapNear } from './angle';

describe('wrapNear', () => {
  it('is wrapAngle bit for bit, inside and outside its fast range', () => {
    let a = 7;
    const xs: number[] = [];
    for (let i = 0; i < 100_000; i++) {
      a = (a * 16807) % 2147483647;
      xs.push((a / 2147483647 - 0.5) * 40);
    }
    const P = Math.PI,
      T = 2 * Math.PI;
    for (const c of [-3 * P, -P, 0, P, 3 * P, -9, 9, -T, T])
      for (let d = -3; d <= 3; d++) xs.push(c + d * 4.5e-16, c * (1 + d * 1.2e-16));
    xs.push(-0, 0, 1e300, -1e300, NaN, Infinity, -Infinity, 1e-300);
    // One assertion over the whole set (100,000 expect calls took over 5 s on a busy machine).
    const differ = xs.filter((x) => !Object.is(wrapNear(x), wrapAngle(x)));
    expect(differ).toEqual([]);
  });
});
