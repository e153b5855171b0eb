/**
 * A session clock on simulated time, for tests that step the board themselves: timers are kept in
 * a list and fire when the test calls `fireDue()` after advancing the board, so the link's
 * timeouts, polls and silence watch run on the board's clock, not on the wall clock.
 */
import type { SessionClock } from '../../src/link/session';

export interface SimClock {
  readonly clock: SessionClock;
  /** Runs (once, and forgets) every timer whose time has come by `now()`. */
  fireDue(): void;
}

export function simClock(now: () => number): SimClock {
  const timers = new Map<number, { at: number; fn: () => void }>();
  let id = 0;
  return {
    clock: {
      now,
      setTimeout: (fn, ms) => {
        timers.set(++id, { at: now() + ms, fn });
        return id;
      },
      clearTimeout: (h) => void timers.delete(h as number),
    },
    fireDue() {
      for (const [k, t] of [...timers]) {
        if (t.at <= now()) {
          timers.delete(k);
          t.fn();
        }
      }
    },
  };
}
