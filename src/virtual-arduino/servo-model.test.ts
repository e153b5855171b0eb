import { describe, expect, it } from 'vitest';
import { MG995, Servo } from './servo-model';

describe('Servo', () => {
  it('moves toward the pulse target at its speed limit, then holds', () => {
    const s = new Servo(MG995, 0, 0);
    s.pulse(1800, 0); // +30 deg
    expect(s.targetDeg).toBeCloseTo(30, 9);
    expect(s.angleAt(0.05)).toBeCloseTo(15, 9); // 300 deg/s
    expect(s.angleAt(0.2)).toBeCloseTo(30, 9);
    s.pulse(1200, 0.2);
    expect(s.angleAt(0.25)).toBeCloseTo(15, 9);
  });

  it('ignores pulses outside its window and clamps to its travel', () => {
    const s = new Servo(MG995, 10, 0);
    s.pulse(3000, 0);
    s.pulse(Number.NaN, 0);
    expect(s.targetDeg).toBe(10);
    s.pulse(2500, 0);
    expect(s.targetDeg).toBe(90);
  });

  it('moved by hand while limp, it stays where it is put (within its travel) until a pulse comes', () => {
    const s = new Servo(MG995, 0, 0);
    s.moveByHand(-45, 1);
    expect(s.angleAt(2)).toBe(-45);
    s.moveByHand(120, 2);
    expect(s.angleAt(3)).toBe(90);
    s.pulse(1500, 3); // driven again: back toward the centre at its speed
    expect(s.angleAt(3.1)).toBeCloseTo(60, 9);
  });
});
