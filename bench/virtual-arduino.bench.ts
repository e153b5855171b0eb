/**
 * The Virtual Arduino's speed in Node: one op is 1 ms of simulated time (16,000 cycles of the
 * ATmega2560), so real time at 16 MHz is 1 ms per op and the target. Simulated MHz = 16 / (mean
 * in ms). The firmware figures (setpoint rate, latency, loop time) are printed by
 * `npx tsx bench/virtual-arduino-figures.ts`.
 */
import { existsSync, readFileSync } from 'node:fs';
import type { BenchCase } from './case';
import { buildFixture } from '../test-support/virtual-arduino/avr-fixtures/build';
import { VirtualMega } from '../src/virtual-arduino/virtual-mega';
import { firmwareHexPath } from '../tools/firmware-image';

const REAL_TIME_NS = 1e6;

function running(hex: string, warmMs: number): () => void {
  const vm = new VirtualMega(hex);
  vm.runMs(warmMs);
  return () => vm.runCycles(16_000);
}

export const cases: BenchCase[] = [
  {
    name: 'virtual-arduino: 1 ms simulated, UART echo fixture (CPU only)',
    targetNs: REAL_TIME_NS,
    setup: () => running(buildFixture('uart_echo'), 5),
  },
  {
    name: 'virtual-arduino: 1 ms simulated, 12 servo PWM channels on Timers 1/3/4/5 + Timer0',
    targetNs: REAL_TIME_NS,
    setup: () => running(buildFixture('pwm'), 5),
  },
];

const fw = firmwareHexPath();
if (existsSync(fw)) {
  cases.push({
    name: 'virtual-arduino: 1 ms simulated, Arm3R firmware idle (servos, ADC, LCD)',
    targetNs: REAL_TIME_NS,
    setup: () => running(readFileSync(fw, 'utf8'), 500),
  });
}
