/**
 * Time for everything in src/ that waits, in milliseconds: the link's session (banner wait,
 * status polls, stall and silence watches), the flasher, the simulated arm's servo loop and the
 * Virtual Arduino's real-time pacing. One interface, so each of them runs on the wall clock in the
 * page, on the board's clock for the Virtual Arduino (its time, not the wall's, see
 * board-clock.ts), and on simulated time in tests (test-support/clock.ts, manualClock).
 */

/** What `setTimeout` returns; only ever handed back to the same clock's `clearTimeout`. */
export type TimerHandle = unknown;

export interface Clock {
  /** Milliseconds on this clock (never backwards). */
  now(): number;
  /** Calls `fn` once, `ms` milliseconds from now on this clock. */
  setTimeout(fn: () => void, ms: number): TimerHandle;
  clearTimeout(handle: TimerHandle): void;
}

/** The wall clock: performance.now() where there is one, and the global timers. */
export const realClock: Clock = {
  now: () => (typeof performance !== 'undefined' ? performance.now() : Date.now()),
  setTimeout: (fn, ms) => setTimeout(fn, ms),
  clearTimeout: (h) => clearTimeout(h as ReturnType<typeof setTimeout>),
};

/**
 * Calls `fn` every `ms` on `clock` until the returned function is called. Each call is
 * scheduled after the last one ran (a late one does not bring the next one closer), so a busy
 * page gets fewer, later calls rather than a burst.
 */
export function every(clock: Clock, ms: number, fn: () => void): () => void {
  let handle: TimerHandle = null;
  let stopped = false;
  const step = () => {
    if (stopped) return;
    fn();
    if (!stopped) handle = clock.setTimeout(step, ms);
  };
  handle = clock.setTimeout(step, ms);
  return () => {
    stopped = true;
    clock.clearTimeout(handle);
  };
}

/** What `within` resolves with when its time ran out first. */
export const TIMED_OUT: unique symbol = Symbol('timed out');

/**
 * `p`, or TIMED_OUT if it has not settled `ms` from now on `clock`; a rejection is passed on.
 * For waits on things that may never finish (a write to a wedged port): the wait ends, `p` is
 * left to settle (or not) on its own.
 */
export function within<T>(clock: Clock, ms: number, p: Promise<T>): Promise<T | typeof TIMED_OUT> {
  return new Promise<T | typeof TIMED_OUT>((resolve, reject) => {
    const timer = clock.setTimeout(() => resolve(TIMED_OUT), Math.max(0, ms));
    p.then(
      (v) => {
        clock.clearTimeout(timer);
        resolve(v);
      },
      (e: unknown) => {
        clock.clearTimeout(timer);
        reject(e instanceof Error ? e : new Error(String(e)));
      },
    );
  });
}
