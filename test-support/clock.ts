/**
 * Clocks (src/clock.ts) for tests: time moves only when the test moves it, so whatever waits on
 * one (a session's timeouts and polls, the simulated arm's servo loop, the flasher) runs on
 * simulated time, the same on a quiet machine and a busy one.
 *
 * - `manualClock()`: the test moves time itself (advance, advanceTo, jump).
 * - A clock on a simulated board's time (its CPU's `vm.timeS`) is src/driven-clock.ts's
 *   `drivenClock`, which the board desk (src/virtual-arduino/desk.ts) steps; the command line uses
 *   it too.
 */
import type { Clock } from '../src/clock';
import { TimerList } from '../src/driven-clock';

export interface ManualClock extends Clock {
  /** Moves time on by `ms`, running each timer due on the way at its own time, in order. */
  advance(ms: number): void;
  /** Moves time on to `t` (never back), as advance does. */
  advanceTo(t: number): void;
  /**
   * Moves time on by `ms` at once and only then runs every timer that came due, late: what a
   * page that was itself stalled (a long task, a background tab) sees.
   */
  jump(ms: number): void;
}

export function manualClock(startMs = 0): ManualClock {
  let now = startMs;
  const timers = new TimerList();
  const clock: ManualClock = {
    now: () => now,
    setTimeout: (fn, ms) => timers.add(fn, now + Math.max(0, ms)),
    clearTimeout: (h) => timers.remove(h),
    advance: (ms) => clock.advanceTo(now + ms),
    advanceTo(t) {
      if (t < now) return;
      timers.runDue(
        () => t,
        (at) => (now = Math.max(now, at)),
      );
      now = t;
    },
    jump(ms) {
      now += ms;
      timers.runDue(() => now);
    },
  };
  return clock;
}
