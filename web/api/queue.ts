/**
 * The order of a script's calls: each runs after every call made before it has ended (resolved or
 * rejected), so a move is planned from where the one before it left the arm, whether or not the
 * script awaits each call. Bounded: a script that never awaits is refused past MAX_WAITING_CALLS
 * instead of piling up work without end.
 *
 * disconnect() acts at once (./arm3r.ts): the calls made before it that are still waiting are
 * dropped (`dropWaiting`): each rejects, in its turn, without running, so nothing made before the
 * disconnect runs after it.
 */
import { ApiArgumentError } from './args';

/** Calls waiting for the one before them to end, at most. */
export const MAX_WAITING_CALLS = 1000;

export class CallQueue {
  private tail: Promise<unknown>;
  private waiting = 0;
  /** Calls numbered in the order they were made. */
  private made = 0;
  /** Calls numbered up to this that had not started when dropped are refused with `dropReason`. */
  private droppedUpTo = 0;
  private dropReason = '';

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
    const n = ++this.made;
    const p = this.tail
      .then(() => {
        if (n <= this.droppedUpTo) throw new Error(`${call}: ${this.dropReason}`);
        return fn();
      })
      .finally(() => this.waiting--);
    this.tail = p.catch(() => undefined);
    return p;
  }

  /** Every call made so far that has not started yet rejects with `${call}: ${reason}` instead of running. */
  dropWaiting(reason: string): void {
    this.droppedUpTo = this.made;
    this.dropReason = reason;
  }
}
