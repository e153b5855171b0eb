/**
 * Random arms for property tests (fast-check): link lengths, joint ranges, servo speeds and
 * accelerations within the ranges a real 3R desk arm has, and joint angles within an arm's ranges.
 */
import fc from 'fast-check';
import type { ArmModel, JointVector } from '../src/arm';

const D2R = Math.PI / 180;

export const between = (lo: number, hi: number) => fc.double({ min: lo, max: hi, noNaN: true });

/** A random arm: links 5-15 cm (pen 0.5-10), ranges 60-330° wide, servos 1-10 rad/s, 5-60 rad/s^2. */
export const armArb: fc.Arbitrary<ArmModel> = fc
  .record({
    links: fc.tuple(between(5, 15), between(5, 15), between(0.5, 10)),
    lo: fc.tuple(between(-180, 0), between(-180, 0), between(-180, 0)),
    width: fc.tuple(between(60, 330), between(60, 330), between(60, 330)),
    speed: fc.tuple(between(1, 10), between(1, 10), between(1, 10)),
    accel: fc.tuple(between(5, 60), between(5, 60), between(5, 60)),
  })
  .map(({ links, lo, width, speed, accel }) => {
    const limits = [0, 1, 2].map((j) => [lo[j]! * D2R, (lo[j]! + width[j]!) * D2R] as const);
    return {
      name: 'random',
      links,
      limits: limits as unknown as ArmModel['limits'],
      maxSpeed: speed,
      maxAccel: accel,
      home: limits.map(([a, b]) => (a + b) / 2) as unknown as JointVector,
    };
  });

/** Joint angles within the arm's ranges, from three fractions of them. */
export const within = (arm: ArmModel, u: readonly number[]): JointVector =>
  arm.limits.map(([a, b], j) => a + u[j]! * (b - a)) as unknown as JointVector;

/** Three fractions in [0, 1], for {@link within}. */
export const fractions = fc.tuple(between(0, 1), between(0, 1), between(0, 1));
