/**
 * Clocks (src/clock.ts) for tests: time moves only when the test moves it, so whatever waits on
 * one (a session's timeouts and polls, the simulated arm's servo loop, the flasher) runs on
 * simulated time, the same on a quiet machine and a busy one.
 *
 * - `manualClock()`: the test moves time itself (advance, advanceTo, jump).
 * - `drivenClock(now)`: time is read from elsewhere (a simulated board's CPU: `vm.timeS`); the
 *   test steps the board and calls `fireDue()` after each step.
 */
import type { Clock } from '../src/clock';

/** Timers kept in a list, run when a test says time has come. */
class Timers {
  private readonly list = new Map<number, { fn: () => void; at: number }>();
  private seq = 0;

  add(fn: () => void, at: number): number {
    this.list.set(++this.seq, { fn, at });
    return this.seq;
  }

  remove(handle: unknown): void {
    this.list.delete(handle as number);
  }

  /** Runs every timer due by `by()`, earliest first (first set first among equals), including
   * those set meanwhile; `before(at)` is told each one's time just before it runs. */
  runDue(by: () => number, before?: (at: number) => void): void {
    for (;;) {
      let id = 0;
      let first: { fn: () => void; at: number } | null = null;
      for (const [k, t] of this.list) if (t.at <= by() && (!first || t.at < first.at)) [id, first] = [k, t];
      if (!first) return;
      this.list.delete(id);
      before?.(first.at);
      first.fn();
    }
  }
}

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
  const timers = new Timers();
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

export interface DrivenClock extends Clock {
  /** Runs every timer whose time has come by `now()`, earliest first. */
  fireDue(): void;
}

/** A clock whose time is `now()` (a simulated board's): timers run when the test calls fireDue. */
export function drivenClock(now: () => number): DrivenClock {
  const timers = new Timers();
  return {
    now,
    setTimeout: (fn, ms) => timers.add(fn, now() + Math.max(0, ms)),
    clearTimeout: (h) => timers.remove(h),
    fireDue: () => timers.runDue(now),
  };
}
