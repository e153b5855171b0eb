import { describe, expect, it } from 'vitest';
import { MG995, Servo } from './servo-model';

/** Pulses of `widthUs` every 20 ms (the firmware's frame) from `fromS` to `toS`. */
function train(s: Servo, widthUs: number, fromS: number, toS: number): void {
  for (let t = fromS; t < toS - 1e-9; t += 0.02) s.pulse(widthUs, t);
}

describe('Servo', () => {
  it('moves toward the pulse target at its speed limit while pulsed, then holds', () => {
    const s = new Servo(MG995, 0, 0);
    train(s, 1800, 0, 0.06); // +30 deg
    expect(s.targetDeg).toBeCloseTo(30, 9);
    expect(s.angleAt(0.05)).toBeCloseTo(15, 9); // 300 deg/s
    train(s, 1800, 0.06, 0.2);
    expect(s.angleAt(0.2)).toBeCloseTo(30, 9);
    train(s, 1200, 0.2, 0.26);
    expect(s.angleAt(0.25)).toBeCloseTo(15, 9);
  });

  it('one pulse and then none (a reset in mid-pulse): it twitches toward it for driveS, then is limp', () => {
    const s = new Servo(MG995, 0, 0);
    s.pulse(1250, 1); // a 1500 us pulse cut short by the reset: -25 deg
    expect(s.angleAt(1.5)).toBeCloseTo(-300 * MG995.driveS, 9);
    expect(s.angleAt(3)).toBeCloseTo(-7.5, 9);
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
    train(s, 1500, 3, 3.1); // driven again: back toward the centre at its speed
    expect(s.angleAt(3.1)).toBeCloseTo(60, 9);
  });
});
