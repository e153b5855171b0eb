/**
 * The e2e build's clock for the Web Serial link (./serial-board.ts): it follows the clock of the
 * simulated board the page opened last, switched when the page opens another.
 */
import { realClock, type Clock, type TimerHandle } from '../../src/clock';

/**
 * A clock that follows another, switched when the page opens another board: its time never goes
 * back (each switch keeps on from where the last clock was), and a timer runs on the clock it was
 * set on.
 */
export class FollowingClock implements Clock {
  private offset = 0;
  private last = 0;
  private readonly owners = new Map<TimerHandle, Clock>();

  constructor(private current: Clock = realClock) {
    this.offset = -current.now();
  }

  follow(next: Clock): void {
    if (next === this.current) return;
    const at = this.now();
    this.current = next;
    this.offset = at - next.now();
  }

  now(): number {
    this.last = Math.max(this.last, this.current.now() + this.offset);
    return this.last;
  }

  setTimeout(fn: () => void, ms: number): TimerHandle {
    const clock = this.current;
    const h: TimerHandle = clock.setTimeout(() => {
      this.owners.delete(h);
      fn();
    }, ms);
    this.owners.set(h, clock);
    return h;
  }

  clearTimeout(handle: TimerHandle): void {
    this.owners.get(handle)?.clearTimeout(handle);
    this.owners.delete(handle);
  }
}
