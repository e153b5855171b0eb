/**
 * Servo pulse widths measured on pins, timed to the CPU cycle: what an oscilloscope (or the
 * servo) sees. A pulse is a rising edge followed by a falling edge on the same pin; its width is
 * the time between them, its period the time since the previous rising edge.
 *
 * Timing resolution: a pin changes when the instruction running at the timer's compare tick
 * completes, so an edge is late by up to one instruction (at most 5 cycles, 0.31 us at 16 MHz);
 * hardware PWM at prescaler 8 itself moves in 0.5 us steps.
 */

/** What a PulseMonitor needs of a board (VirtualMega provides it). */
export interface PinSource {
  readonly freqHz: number;
  readonly cycles: number;
  onPin(pin: number, fn: (high: boolean, cycle: number) => void): () => void;
}

export interface Pulse {
  readonly pin: number;
  /** CPU cycle of the rising edge. */
  readonly riseCycle: number;
  readonly widthUs: number;
  /** Time since the previous rising edge on this pin, or null for the first pulse. */
  readonly periodUs: number | null;
}

interface PinState {
  rise: number | null;
  prevRise: number | null;
  last: Pulse | null;
  history: Pulse[];
}

export interface PulseMonitorOptions {
  /** Keep every pulse (default false: only the last). */
  readonly history?: boolean;
}

export class PulseMonitor {
  private readonly state = new Map<number, PinState>();
  private readonly offs: (() => void)[] = [];
  private readonly listeners: ((p: Pulse) => void)[] = [];

  constructor(
    private readonly board: PinSource,
    readonly pins: readonly number[],
    private readonly options: PulseMonitorOptions = {},
  ) {
    for (const pin of pins) {
      const s: PinState = { rise: null, prevRise: null, last: null, history: [] };
      this.state.set(pin, s);
      this.offs.push(board.onPin(pin, (high, cycle) => this.edge(pin, s, high, cycle)));
    }
  }

  private edge(pin: number, s: PinState, high: boolean, cycle: number): void {
    if (high) {
      s.prevRise = s.rise ?? s.prevRise;
      s.rise = cycle;
      return;
    }
    if (s.rise === null) return;
    const us = 1e6 / this.board.freqHz;
    const p: Pulse = {
      pin,
      riseCycle: s.rise,
      widthUs: (cycle - s.rise) * us,
      periodUs: s.prevRise === null ? null : (s.rise - s.prevRise) * us,
    };
    s.prevRise = s.rise;
    s.rise = null;
    s.last = p;
    if (this.options.history) s.history.push(p);
    for (const l of this.listeners) l(p);
  }

  private get(pin: number): PinState {
    const s = this.state.get(pin);
    if (!s) throw new RangeError(`pin ${pin} is not monitored (monitored: ${this.pins.join(', ')})`);
    return s;
  }

  /** The last complete pulse on `pin`, or null if none yet. */
  last(pin: number): Pulse | null {
    return this.get(pin).last;
  }

  /**
   * The last pulse on `pin` if it is current (its rising edge within `maxAgeUs`, default one
   * 20 ms servo frame plus margin), else null: the output has stopped or was never started.
   */
  current(pin: number, maxAgeUs = 25_000): Pulse | null {
    const p = this.get(pin).last;
    if (!p) return null;
    const ageUs = ((this.board.cycles - p.riseCycle) * 1e6) / this.board.freqHz;
    return ageUs <= maxAgeUs ? p : null;
  }

  /** Every pulse on `pin` since the start or the last `clear()` (with `history: true`). */
  history(pin: number): readonly Pulse[] {
    return this.get(pin).history;
  }

  clear(): void {
    for (const s of this.state.values()) s.history = [];
  }

  onPulse(fn: (p: Pulse) => void): () => void {
    this.listeners.push(fn);
    return () => {
      const i = this.listeners.indexOf(fn);
      if (i >= 0) this.listeners.splice(i, 1);
    };
  }

  dispose(): void {
    for (const off of this.offs) off();
    this.offs.length = 0;
  }
}
