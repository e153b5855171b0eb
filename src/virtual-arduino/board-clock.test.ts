/** The Virtual Arduino's clock (board-clock.ts) on a hand-driven wall clock. */
import { describe, expect, it } from 'vitest';
import { manualClock } from '../../test-support/clock';
import { AHEAD_MAX_MS, BoardClock } from './board-clock';

describe('BoardClock', () => {
  it('runs on from the last report at the measured speed, never backwards', () => {
    const wall = manualClock(5000);
    const c = new BoardClock(wall);
    c.restart();
    c.sync(0, 0.5);
    wall.advance(40);
    expect(c.now()).toBeCloseTo(20, 9); // 40 ms of wall time at 0.5x
    c.sync(10); // a report older than what the clock already showed
    expect(c.now()).toBeCloseTo(20, 9);
    c.sync(50);
    expect(c.now()).toBe(50);
  });

  it('stops AHEAD_MAX_MS past the last report: a starved worker is a board whose time stands still', () => {
    const wall = manualClock();
    const c = new BoardClock(wall);
    c.restart(); // the speed is not measured yet: 1x is assumed
    let fired = false;
    c.setTimeout(() => (fired = true), 3000); // the session's banner wait, say
    wall.advance(5000); // five seconds of wall time, no report: the worker did not run
    expect(c.now()).toBe(AHEAD_MAX_MS);
    expect(fired).toBe(false);
    // The board runs at 0.16x: its 3 s take 19 s of wall time, reported at 10 Hz.
    for (let t = 0; t <= 3000; t += 16) {
      wall.advance(100);
      c.sync(t, 0.16);
    }
    expect(fired).toBe(false);
    wall.advance(100);
    c.sync(3016, 0.16);
    expect(fired).toBe(true);
  });

  it('fires due timers between reports, and stops ticking when none is left', () => {
    const wall = manualClock();
    const c = new BoardClock(wall);
    c.sync(0, 1);
    const order: string[] = [];
    c.setTimeout(() => order.push('b'), 30);
    c.setTimeout(() => order.push('a'), 20);
    const h = c.setTimeout(() => order.push('never'), 25);
    c.clearTimeout(h);
    wall.advance(25);
    expect(order).toEqual(['a']);
    wall.advance(10);
    expect(order).toEqual(['a', 'b']);
  });

  it('with aheadMaxMs 0 it is the last report: a timeout fires only when the board has reached it', () => {
    const wall = manualClock();
    const c = new BoardClock(wall, 0);
    c.restart();
    c.sync(100, 0.2);
    let fired = false;
    c.setTimeout(() => (fired = true), 52); // the flasher's exchange timeout
    wall.advance(1000); // the worker runs its next slice: no report yet
    expect(c.now()).toBe(100);
    expect(fired).toBe(false);
    c.sync(150);
    expect(fired).toBe(false);
    c.sync(200);
    expect(fired).toBe(true);
  });
});
