/**
 * The order of a script's calls: each runs after every call made before it has ended (resolved or
 * rejected), so a move is planned from where the one before it left the arm, whether or not the
 * script awaits each call. Bounded: a script that never awaits is refused past MAX_WAITING_CALLS
 * instead of piling up work without end.
 */
import { ApiArgumentError } from './args';

/** Calls waiting for the one before them to end, at most. */
export const MAX_WAITING_CALLS = 1000;

export class CallQueue {
  private tail: Promise<unknown>;
  private waiting = 0;

  /** `first`: what the first call waits for (the page's own start), whether it succeeds or not. */
  constructor(first: Promise<unknown> = Promise.resolve()) {
    this.tail = first.catch(() => undefined);
  }

  /** Runs fn once every call queued before it has ended; its promise is fn's. */
  run<T>(call: string, fn: () => Promise<T>): Promise<T> {
    if (this.waiting >= MAX_WAITING_CALLS)
      return Promise.reject(
        new ApiArgumentError(
          `${call}: ${MAX_WAITING_CALLS} calls are already waiting for the arm, the most allowed; await each call before making the next`,
        ),
      );
    this.waiting++;
    const p = this.tail.then(fn).finally(() => this.waiting--);
    this.tail = p.catch(() => undefined);
    return p;
  }
}
