/**
 * Clocks whose time is not the wall's: one timer list, and the driven clock built on it.
 *
 * - `TimerList`: timers kept in a list and run when their owner says time has come (earliest
 *   first, first set first among equals, including timers set while others run). The driven clock
 *   below and the tests' manual clock (test-support/clock.ts) both keep their timers in one.
 * - `drivenClock(now)`: a Clock (clock.ts) whose time is read from elsewhere, a simulated board's
 *   CPU (`vm.timeS`); its timers run when whoever steps the board calls `fireDue()` between
 *   steps (the board desk, virtual-arduino/desk.ts). So a link's banner wait, its status polls
 *   and the flasher's timeouts count the board's time, not the wall's: a run on a busy machine is
 *   the same run, only slower.
 */
import type { Clock, TimerHandle } from './clock';

interface Timer {
  readonly fn: () => void;
  readonly at: number;
}

export class TimerList {
  private readonly list = new Map<number, Timer>();
  private seq = 0;

  /** Adds `fn` to run at time `at`; returns its handle. */
  add(fn: () => void, at: number): number {
    this.list.set(++this.seq, { fn, at });
    return this.seq;
  }

  remove(handle: TimerHandle): void {
    this.list.delete(handle as number);
  }

  /**
   * Runs every timer due by `by()`, earliest first (first set first among equals: the Map keeps
   * insertion order and only a strictly earlier time displaces the first found), including those
   * set meanwhile; `before(at)` is told each one's time just before it runs.
   */
  runDue(by: () => number, before?: (at: number) => void): void {
    for (;;) {
      let id = 0;
      let first: Timer | null = null;
      for (const [k, t] of this.list) if (t.at <= by() && (!first || t.at < first.at)) [id, first] = [k, t];
      if (!first) return;
      this.list.delete(id);
      before?.(first.at);
      first.fn();
    }
  }
}

export interface DrivenClock extends Clock {
  /** Runs every timer whose time has come by `now()`, earliest first. */
  fireDue(): void;
}

/** A clock whose time is `now()` (a simulated board's): timers run when `fireDue()` is called. */
export function drivenClock(now: () => number): DrivenClock {
  const timers = new TimerList();
  return {
    now,
    setTimeout: (fn, ms) => timers.add(fn, now() + Math.max(0, ms)),
    clearTimeout: (h) => timers.remove(h),
    fireDue: () => timers.runDue(now),
  };
}
