/**
 * The Virtual Arduino on a desk, on simulated time: a VirtualBoard (our firmware, or only the
 * Mega's bootloader, on an ArmRig in avr8js), its board clock (a DrivenClock on the CPU's time),
 * the USB cable to a host (a ByteTransport) and the loop that steps them. What the page's Web
 * Worker does in real time (worker.ts, paced to the wall clock), the desk does as fast as the
 * machine can, as a loop its caller drives: the command line's `--virtual` runs and flashes
 * (cli/), and the Node tests of the link, the flasher and the fault tests (test-support/).
 *
 * One step: the host's bytes that have arrived go onto the board's wire, the board runs `stepMs`
 * of its time, the bytes it sent go to the host (after the cable's latency), the host's timers
 * that came due fire (they are on `clock`), `afterStep` runs, and the desk yields once to the
 * host's event loop so its promises run. Because the host's timers and the board share one time,
 * a wait of the host (a banner wait, a status poll, the flasher's timeouts) counts the board's
 * time: a run on a busy machine is the same run, only slower.
 *
 * `settle(promise, maxMs)` runs the board until the promise settles, for at most `maxMs` of board
 * time (then it fails with a message: nothing waits for ever).
 *
 * Pure (no DOM, no Node): the yield to the host is setImmediate where there is one (Node), else
 * a zero timeout.
 */
import { drivenClock, type DrivenClock } from '../driven-clock';
import { TransportEvents, type ByteTransport } from '../link/transport';
import { VirtualBoard, type BoardTelemetry } from './board';
import type { FlashImage } from './hex';
import type { RigOptions } from './rig';

export interface DeskOptions {
  /** The bootloader's Intel HEX (a board as shipped); none: the application starts at once. */
  readonly bootloader?: string;
  /** The rig's own options (start angles, pulse history, EEPROM, ...). */
  readonly rig?: RigOptions;
  /** Board time per step, ms (default 1; the flasher's exchanges want finer steps). */
  readonly stepMs?: number;
  /** One-way latency of the USB-serial cable, ms (default 0: bytes cross at the next step). */
  readonly latencyMs?: number;
  /** Rewrites each host write before it reaches the wire (a targeted fault: one damaged byte). */
  readonly toBoard?: (bytes: Uint8Array) => Uint8Array;
  /** Called after every step: a host that polls its side of the cable (a bridge to another port). */
  readonly afterStep?: () => void;
  /**
   * Replaces the USB cable's delivery of each step (a test's own cable that reads the board's
   * UART itself: chunked, damaged or held replies); the desk's transport then carries nothing.
   */
  readonly deliver?: () => void;
  /** The error a settle that ran out of time throws (default an Error with the message). */
  readonly failure?: (message: string) => Error;
}

/** Lets the host's promises and I/O run between two steps. */
function yieldToHost(): Promise<void> {
  const g = globalThis as { setImmediate?: (fn: () => void) => unknown };
  return new Promise((r) => (g.setImmediate ? g.setImmediate(r) : setTimeout(r, 0)));
}

/** A board-time span for a message: ms below a second, else whole seconds. */
function span(ms: number): string {
  return ms < 1000 ? `${Math.round(ms)} ms` : `${Math.round(ms / 1000)} s`;
}

export class BoardDesk {
  readonly board: VirtualBoard;
  /** The board's clock, for the host's timers (session, flasher). */
  readonly clock: DrivenClock;
  private readonly stepMs: number;
  private readonly latency: number;
  private readonly options: DeskOptions;
  private events: TransportEvents | null = null;
  private current: ByteTransport | null = null;
  /** Bytes on their way through the cable, either direction, with when they arrive. */
  private readonly inFlight: { at: number; toBoard: boolean; bytes: Uint8Array }[] = [];
  private muted = false;
  private writtenText = '';
  private sentText = '';

  /** @param firmware the application (Intel HEX or an image), or null for a board with only its bootloader */
  constructor(firmware: string | FlashImage | null, options: DeskOptions = {}) {
    this.options = options;
    this.board = new VirtualBoard(firmware, {
      ...options.rig,
      ...(options.bootloader ? { bootloader: options.bootloader } : {}),
    });
    this.clock = drivenClock(() => this.now());
    this.stepMs = options.stepMs ?? 1;
    this.latency = options.latencyMs ?? 0;
  }

  /** Board time since power-on, ms. */
  now(): number {
    return this.board.rig.vm.timeS * 1000;
  }

  /** The host's current transport (null before the first open). */
  get transport(): ByteTransport | null {
    return this.current;
  }

  /** The host opens the port (DTR resets the board, except on the first open after power-on). */
  openTransport(): ByteTransport {
    const ev = new TransportEvents();
    this.events = ev;
    this.board.open();
    const t: ByteTransport = {
      write: async (bytes) => {
        if (ev.isClosed) throw new Error('the port is closed');
        const out = this.options.toBoard ? this.options.toBoard(bytes) : bytes.slice();
        for (const b of out) this.writtenText += String.fromCharCode(b);
        this.inFlight.push({ at: this.now() + this.latency, toBoard: true, bytes: out });
      },
      onData: (l) => ev.onData(l),
      onClose: (l) => ev.onClose(l),
      close: async () => {
        this.board.close();
        ev.emitClose(null);
      },
    };
    this.current = t;
    return t;
  }

  /** A DTR pulse through the host's modem signals: the board resets (into its bootloader). */
  async reset(): Promise<void> {
    this.board.setSignals({ dataTerminalReady: false });
    this.board.setSignals({ dataTerminalReady: true });
  }

  /** Pulls the cable out: the host sees its transport close with this reason; the board runs on. */
  unplug(reason = 'the USB cable was unplugged'): void {
    this.board.close();
    this.inFlight.length = 0;
    this.events?.emitClose(reason);
  }

  /**
   * The board's TX wire comes off (or its adapter stops delivering): from now on (until called
   * with false) not one byte reaches the host, while the port stays open and the board still
   * hears the host.
   */
  mute(on = true): void {
    this.muted = on;
  }

  /** Every host -> board byte written (after `toBoard`), as text. */
  written(): string {
    return this.writtenText;
  }

  /** Every byte the board sent to the host since the last call, as text (for banners). */
  takeText(): string {
    const t = this.sentText;
    this.sentText = '';
    return t;
  }

  telemetry(): BoardTelemetry {
    return this.board.telemetry();
  }

  /** The cable's work at this instant: what the board sent sets off, what has arrived is handed over. */
  private deliver(): void {
    if (this.options.deliver) return this.options.deliver();
    const out = this.board.takeOutput();
    if (out.length && !this.muted) {
      for (const b of out) this.sentText += String.fromCharCode(b);
      this.inFlight.push({ at: this.now() + this.latency, toBoard: false, bytes: out });
    }
    while (this.inFlight.length && this.inFlight[0]!.at <= this.now()) {
      const m = this.inFlight.shift()!;
      if (m.toBoard) this.board.write(m.bytes);
      else if (this.events && !this.events.isClosed) this.events.emitData(m.bytes);
    }
  }

  /** One step of the desk, without the yield to the host (see the file's comment). */
  step(): void {
    this.deliver();
    this.board.run(Math.round((this.stepMs * this.board.rig.vm.freqHz) / 1000));
    this.deliver();
    this.clock.fireDue();
    this.options.afterStep?.();
  }

  /**
   * Runs the board for `ms` of board time, or until `until()` holds (checked before each step);
   * `each()` runs after every step, once the host has had its turn.
   */
  async run(ms: number, opts: { until?: () => boolean; each?: () => void } = {}): Promise<void> {
    const end = this.now() + ms;
    // 1e-9: a step's cycles are rounded, so the end may fall a hair short of whole steps.
    while (this.now() < end - 1e-9 && !opts.until?.()) {
      this.step();
      await yieldToHost();
      opts.each?.();
    }
  }

  /**
   * Runs the board until `p` settles and returns its value (or throws its error); fails with
   * `what` when `maxMs` of board time pass first (a function: a limit that can grow, such as a
   * program's once it is planned).
   */
  async settle<T>(p: Promise<T>, maxMs: number | (() => number), what = 'the wait'): Promise<T> {
    let done = false;
    const watched = p.finally(() => (done = true));
    watched.catch(() => undefined);
    const start = this.now();
    const limit = typeof maxMs === 'number' ? () => maxMs : maxMs;
    while (!done) {
      if (this.now() - start >= limit() - 1e-9) {
        const message = `${what}: no end within ${span(limit())} of the board's time`;
        throw this.options.failure ? this.options.failure(message) : new Error(message);
      }
      this.step();
      await yieldToHost();
    }
    return watched;
  }
}
