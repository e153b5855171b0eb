import { describe, expect, it } from 'vitest';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';
import { POT_270, attachPot, potAngleDeg, potFromCounts, potVolts } from './pots';
import { VirtualMega } from './virtual-mega';

describe('potentiometers', () => {
  it('map angle to wiper voltage linearly and clamp at the ends of travel', () => {
    expect(potVolts(0, POT_270)).toBeCloseTo(2.5, 12);
    expect(potVolts(135, POT_270)).toBeCloseTo(5, 12);
    expect(potVolts(200, POT_270)).toBe(5);
    expect(potVolts(-200, POT_270)).toBe(0);
    expect(potVolts(Number.NaN, POT_270)).toBe(0);
    expect(potAngleDeg(potVolts(42.5, POT_270), POT_270)).toBeCloseTo(42.5, 9);
  });

  it('feed the ADC live: each conversion reads the angle at that moment', () => {
    const vm = new VirtualMega(buildFixture('adc'));
    const lines: string[] = [];
    vm.serial.onLine((l) => lines.push(l));
    let angle = -67.5; // a quarter of the travel: 1.25 V, 256 counts
    attachPot(vm, 0, () => angle);
    const cal = { angleAt0VDeg: 0, angleAtVccDeg: 180 };
    attachPot(vm, 8, () => 90, { calibration: cal }); // A8: 2.5 V
    vm.runMs(2);
    vm.serial.write('r');
    vm.runMs(3);
    angle = 135;
    vm.serial.write('r');
    vm.runMs(3);
    expect(lines.slice(1).map((l) => l.split(' ').map(Number))).toEqual([
      [256, 0, 0, 512, 0, 225],
      [1023, 0, 0, 512, 0, 225],
    ]);
  });

  it('add seeded noise of at most the given counts', () => {
    const a = { analog: [0] as (number | ((c: number) => number))[] };
    attachPot(a, 0, () => 0, { noiseCounts: 3, seed: 7 });
    const read = a.analog[0] as (c: number) => number;
    const counts = Array.from({ length: 200 }, () => (read(0) / 5) * 1024 - 512);
    expect(Math.max(...counts.map(Math.abs))).toBeLessThanOrEqual(3);
    expect(new Set(counts.map(Math.round)).size).toBeGreaterThan(3);
    expect(() => attachPot(a, 1, () => 0)).toThrow(/A0\.\.A0/);
  });
});

describe('potFromCounts', () => {
  it("gives the protocol's default feedback: 102 counts at -90 deg, 921 at +90", () => {
    const cal = potFromCounts(-90, 102, 90, 921);
    expect((potVolts(-90, cal) / 5) * 1024).toBeCloseTo(102, 9);
    expect((potVolts(90, cal) / 5) * 1024).toBeCloseTo(921, 9);
    expect((potVolts(0, cal) / 5) * 1024).toBeCloseTo(511.5, 9);
  });
});
