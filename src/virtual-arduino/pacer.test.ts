import { describe, expect, it } from 'vitest';
import { manualClock } from '../../test-support/clock';
import { RealTimePacer, runRealTime, simulatedSpeed } from './pacer';

describe('RealTimePacer', () => {
  it('owes 16,000 cycles per wall-clock millisecond', () => {
    const p = new RealTimePacer();
    expect(p.due(1000)).toBe(0);
    expect(p.due(1010)).toBe(160_000);
    expect(p.due(1010)).toBe(0);
    expect(p.due(1012.5)).toBe(40_000);
  });

  it('drops time it cannot catch up on instead of racing, and counts it', () => {
    const p = new RealTimePacer(16e6, 100);
    p.due(0);
    expect(p.due(1000)).toBe(1_600_000); // capped at 100 ms of lag (also the slice cap)
    expect(p.droppedMs).toBeCloseTo(900, 6);
  });

  it('splits a large debt over slices and forgets paused time on resume', () => {
    const p = new RealTimePacer(16e6, 100, 400_000);
    p.due(0);
    expect(p.due(50)).toBe(400_000);
    expect(p.due(50)).toBe(400_000);
    p.resume(5000);
    expect(p.due(5001)).toBe(16_000);
  });

  it('reports simulated MHz and the ratio to real time', () => {
    expect(simulatedSpeed(32e6, 500)).toEqual({ mhz: 64, realTime: 4 });
  });
});

describe('runRealTime', () => {
  it('runs the cycles the wall clock owes, slice by slice, until stopped', () => {
    const clock = manualClock();
    const runs: number[] = [];
    const stop = runRealTime({ runCycles: (c) => void runs.push(c) }, { clock });
    clock.advance(30);
    expect(runs).toEqual([160_000, 160_000, 160_000]);
    stop();
    clock.advance(100);
    expect(runs).toHaveLength(3);
  });

  it('owes again what a slice did not run when the board stopped early', () => {
    const clock = manualClock();
    const asked: number[] = [];
    const stop = runRealTime(
      {
        runCycles: (c) => {
          asked.push(c);
          return asked.length === 1 ? 16_000 : c; // the first slice stops after 1 ms
        },
      },
      { clock },
    );
    clock.advance(20);
    expect(asked).toEqual([160_000, 144_000 + 160_000]);
    stop();
  });
});
