/**
 * Wire units: joint angles travel as integers in 0.01 degree ("centidegrees").
 */
import type { JointVector } from '../arm/model';
import type { Centideg3 } from './commands';

/** Radians to the nearest 0.01 degree. */
export const radToCentideg = (rad: number): number => {
  const v = Math.round((rad * 18000) / Math.PI);
  return v === 0 ? 0 : v; // never -0
};

export const centidegToRad = (cd: number): number => (cd * Math.PI) / 18000;

export const jointsToCentideg = (q: JointVector): Centideg3 => [
  radToCentideg(q[0]),
  radToCentideg(q[1]),
  radToCentideg(q[2]),
];

export const jointsFromCentideg = (c: readonly number[]): JointVector => [
  centidegToRad(c[0] ?? 0),
  centidegToRad(c[1] ?? 0),
  centidegToRad(c[2] ?? 0),
];
