/**
 * A Clock (src/clock.ts) on a simulated board's time: `now()` is the board's, and timers run when
 * the desk that steps the board calls `fireDue()` between steps. So the link's banner wait, its
 * status polls and the flasher's timeouts count the board's time, not the wall's: a run on a busy
 * machine is the same run, only slower.
 */
import type { Clock, TimerHandle } from '../../src/clock';

interface Timer {
  readonly at: number;
  readonly seq: number;
  readonly fn: () => void;
}

export class SimClock implements Clock {
  private readonly timers = new Map<number, Timer>();
  private seq = 0;

  constructor(readonly now: () => number) {}

  setTimeout(fn: () => void, ms: number): TimerHandle {
    const id = ++this.seq;
    this.timers.set(id, { at: this.now() + Math.max(0, ms), seq: id, fn });
    return id;
  }

  clearTimeout(handle: TimerHandle): void {
    this.timers.delete(handle as number);
  }

  /** Runs every timer due by now, earliest first (first set first), including those set meanwhile. */
  fireDue(): void {
    for (;;) {
      const t = this.nextDue();
      if (!t) return;
      this.timers.delete(t.seq);
      t.fn();
    }
  }

  private nextDue(): Timer | null {
    const now = this.now();
    let first: Timer | null = null;
    for (const t of this.timers.values())
      if (t.at <= now && (!first || t.at < first.at || (t.at === first.at && t.seq < first.seq))) first = t;
    return first;
  }
}
