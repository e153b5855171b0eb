/**
 * Real-time pacing: how many CPU cycles to run now so that simulated time keeps up with the wall
 * clock, for a Web Worker that runs the board in slices (say every 10 ms).
 *
 * Each call to `due(nowMs)` returns the cycles owed since the last call at `freqHz`. If the
 * simulation falls behind by more than `maxLagMs` (a slow machine, a background tab), the debt
 * is dropped rather than run in a burst, and counted in `droppedMs`, so the board never races to
 * catch up (servo pulses and serial timing stay as a real board's, only late).
 */
import { every, realClock, type Clock } from '../clock';

export class RealTimePacer {
  private last: number | null = null;
  private owed = 0;
  /** Wall-clock time dropped because the simulation could not keep up. */
  droppedMs = 0;

  constructor(
    readonly freqHz = 16_000_000,
    readonly maxLagMs = 100,
    /** Never more than this many cycles in one slice, so the worker stays responsive. */
    readonly maxSliceCycles = 16_000_000 / 10,
  ) {}

  /** Cycles to run now. Call it, run that many, repeat. */
  due(nowMs: number): number {
    if (this.last === null) {
      this.last = nowMs;
      return 0;
    }
    const dt = Math.max(0, nowMs - this.last);
    this.last = nowMs;
    this.owed += (dt * this.freqHz) / 1000;
    const maxOwed = (this.maxLagMs * this.freqHz) / 1000;
    if (this.owed > maxOwed) {
      this.droppedMs += ((this.owed - maxOwed) * 1000) / this.freqHz;
      this.owed = maxOwed;
    }
    const run = Math.floor(Math.min(this.owed, this.maxSliceCycles));
    this.owed -= run;
    return run;
  }

  /** Cycles handed out by `due` that were not run (a slice ended early): owed again. */
  refund(cycles: number): void {
    if (cycles > 0) this.owed += cycles;
  }

  /** Call when the simulation was paused (tab hidden, user pause): forget the time in between. */
  resume(nowMs: number): void {
    this.last = nowMs;
    this.owed = 0;
  }
}

/** Speed of a run: simulated MHz and the ratio to real time. */
export function simulatedSpeed(
  cycles: number,
  wallMs: number,
  freqHz = 16_000_000,
): { mhz: number; realTime: number } {
  const mhz = cycles / (wallMs * 1000);
  return { mhz, realTime: (mhz * 1e6) / freqHz };
}

/**
 * What the runner drives: anything that can run a number of CPU cycles (VirtualMega can). It may
 * stop early and return the cycles it ran; the rest stay owed and run in the next slice.
 */
export interface CycleRunner {
  /** Returns the cycles it ran when it stopped early (anything else: all of them). */
  runCycles(cycles: number): unknown;
}

export interface RealTimeLoopOptions {
  /** The wall clock the board keeps up with, and where the slices are scheduled (default real). */
  readonly clock?: Clock;
  /** Time between slices, ms (default 10). */
  readonly sliceMs?: number;
  readonly pacer?: RealTimePacer;
  /** Called after each slice with the cycles run and the wall time it took (ms). */
  readonly onSlice?: (cycles: number, tookMs: number) => void;
}

/**
 * Runs a board in real time, a slice every `sliceMs`: what a Web Worker does with a
 * VirtualMega. Returns a function that stops it.
 */
export function runRealTime(board: CycleRunner, options: RealTimeLoopOptions = {}): () => void {
  const clock = options.clock ?? realClock;
  const now = () => clock.now();
  const sliceMs = options.sliceMs ?? 10;
  const pacer = options.pacer ?? new RealTimePacer();
  pacer.resume(now());
  return every(clock, sliceMs, () => {
    const t0 = now();
    const cycles = pacer.due(t0);
    const r = cycles > 0 ? board.runCycles(cycles) : 0;
    const ran = typeof r === 'number' && r >= 0 && r < cycles ? r : cycles;
    pacer.refund(cycles - ran);
    options.onSlice?.(ran, now() - t0);
  });
}
