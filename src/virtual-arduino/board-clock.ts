/**
 * The Virtual Arduino's clock as the page sees it: the simulated time the worker last reported,
 * run on by the wall clock at the simulation's measured speed (never backwards), but never more
 * than AHEAD_MAX_MS past the last report. The worker reports at least every 100 ms of wall time
 * while it runs, so a longer silence means the board is not running either (a starved worker),
 * and its time must not run on.
 *
 * The link's timers (banner wait, status polls, stall detection, the streamer's deadlines) run
 * on it, so on a machine too busy to simulate in real time the host slows down with the board
 * instead of timing out on it. (At load 20 on two cores, before the cap, the first second at an
 * assumed 1x made a board running at 0.16x look silent for 3 s while it booted.)
 *
 * With `aheadMaxMs` 0 it is the board's time as last reported, and nothing more: the flasher's
 * clock. Its timeouts are tens of milliseconds, shorter than one of the worker's slices on a busy
 * machine (up to 100 ms of board time, whose bytes are posted at its end), so any run-on makes an
 * answer that is on its way look late; the caller feeds it a report's bytes before its time.
 */
import { every, realClock, type Clock, type TimerHandle } from '../clock';

/** How far the board's clock may run on past the worker's last report (ms of board time). */
export const AHEAD_MAX_MS = 100;
/** How often due timers are looked for between reports (ms of wall time). */
const TICK_MS = 10;

export class BoardClock implements Clock {
  private simMs = 0;
  private wallAt: number;
  private rate = 1;
  private last = 0;
  private readonly timers = new Map<number, { at: number; fn: () => void }>();
  private nextId = 1;
  private stopTicks: (() => void) | null = null;

  /**
   * @param wall the page's own clock, that board time is run on by between reports
   * @param aheadMaxMs how far past the last report it may run on (ms of board time)
   */
  constructor(
    private readonly wall: Clock = realClock,
    private readonly aheadMaxMs = AHEAD_MAX_MS,
  ) {
    this.wallAt = wall.now();
  }

  /** A new board powered up: its time starts at 0 now. */
  restart(): void {
    this.simMs = 0;
    this.last = 0;
    this.rate = 1;
    this.wallAt = this.wall.now();
  }

  /** A report from the worker: the board's time (ms) and, with telemetry, its speed (x real time). */
  sync(simMs: number, realTime?: number): void {
    this.simMs = simMs;
    this.wallAt = this.wall.now();
    if (realTime !== undefined && realTime > 0.01) this.rate = Math.min(1, realTime);
    this.fire();
  }

  now(): number {
    const ahead = Math.min(this.aheadMaxMs, (this.wall.now() - this.wallAt) * this.rate);
    this.last = Math.max(this.last, this.simMs + ahead);
    return this.last;
  }

  setTimeout(fn: () => void, ms: number): TimerHandle {
    const id = this.nextId++;
    this.timers.set(id, { at: this.now() + ms, fn });
    this.stopTicks ??= every(this.wall, TICK_MS, () => this.fire());
    return id;
  }

  clearTimeout(handle: TimerHandle): void {
    this.timers.delete(handle as number);
  }

  private fire(): void {
    const now = this.now();
    for (const [id, t] of [...this.timers]) {
      if (t.at <= now && this.timers.delete(id)) t.fn();
    }
    if (this.timers.size === 0 && this.stopTicks !== null) {
      this.stopTicks();
      this.stopTicks = null;
    }
  }
}
