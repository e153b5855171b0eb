/**
 * The Virtual Arduino in Node, on a desk: our real firmware (or only the Mega's bootloader) on an
 * ArmRig in avr8js (src/virtual-arduino's VirtualBoard), its USB port as a ByteTransport, run on
 * simulated time as fast as this machine can: the desk steps the board `stepMs` at a time, hands
 * the firmware's bytes to the host and fires the host's timers (SimClock) in between, and yields
 * to Node's event loop so the host's promises run.
 *
 * What the page's Web Worker does in real time, the desk does as a loop the caller drives:
 * `settle(promise, maxMs)` runs the board until the promise settles, at most `maxMs` of board time
 * (then it fails with a message: nothing waits for ever).
 */
import { TransportEvents, type ByteTransport } from '../../src/link/transport';
import { VirtualBoard, type BoardTelemetry } from '../../src/virtual-arduino/board';
import { linkFailure } from '../exit-codes';
import { SimClock } from './sim-clock';

export interface DeskOptions {
  /** The bootloader's Intel HEX (a board as shipped); none: the application starts at once. */
  readonly bootloader?: string;
  /** Board time per step, ms (default 1; the flasher's exchanges want finer steps). */
  readonly stepMs?: number;
  /** Called after every step: a host that polls its side of the cable (a bridge to another port). */
  readonly afterStep?: () => void;
}

export class VirtualDesk {
  readonly board: VirtualBoard;
  readonly clock: SimClock;
  private events: TransportEvents | null = null;
  private readonly stepMs: number;
  private readonly afterStep: (() => void) | undefined;

  /** @param firmware the application's Intel HEX, or null for a board with only its bootloader */
  constructor(firmware: string | null, options: DeskOptions = {}) {
    this.board = new VirtualBoard(firmware, options.bootloader ? { bootloader: options.bootloader } : {});
    this.clock = new SimClock(() => this.now());
    this.stepMs = options.stepMs ?? 1;
    this.afterStep = options.afterStep;
  }

  /** Board time since power-on, ms. */
  now(): number {
    return this.board.rig.vm.timeS * 1000;
  }

  /** The host opens the port (DTR resets the board, except on the first open after power-on). */
  openTransport(): ByteTransport {
    const ev = new TransportEvents();
    this.events = ev;
    this.board.open();
    const board = this.board;
    return {
      async write(bytes) {
        if (ev.isClosed) throw new Error('the port is closed');
        board.write(bytes);
      },
      onData: (l) => ev.onData(l),
      onClose: (l) => ev.onClose(l),
      async close() {
        board.close();
        ev.emitClose(null);
      },
    };
  }

  /** A DTR pulse through the host's modem signals: the board resets (into its bootloader). */
  async reset(): Promise<void> {
    this.board.setSignals({ dataTerminalReady: false });
    this.board.setSignals({ dataTerminalReady: true });
  }

  telemetry(): BoardTelemetry {
    return this.board.telemetry();
  }

  private step(): void {
    this.board.run(Math.round((this.stepMs * this.board.rig.vm.freqHz) / 1000));
    const out = this.board.takeOutput();
    if (out.length && this.events && !this.events.isClosed) this.events.emitData(out);
    this.clock.fireDue();
    this.afterStep?.();
  }

  /** Runs the board for `ms` of board time. */
  async run(ms: number): Promise<void> {
    const end = this.now() + ms;
    while (this.now() < end) {
      this.step();
      await new Promise((r) => setImmediate(r));
    }
  }

  /**
   * Runs the board until `p` settles and returns its value (or throws its error); fails with
   * `what` when `maxMs` of board time pass first (a function: a limit that can grow, such as a
   * program's once it is planned).
   */
  async settle<T>(p: Promise<T>, maxMs: number | (() => number), what: string): Promise<T> {
    let done = false;
    const watched = p.finally(() => (done = true));
    watched.catch(() => undefined);
    const start = this.now();
    const limit = typeof maxMs === 'number' ? () => maxMs : maxMs;
    while (!done) {
      if (this.now() - start >= limit())
        throw linkFailure(`${what}: no end within ${Math.round(limit() / 1000)} s of the board's time`);
      this.step();
      await new Promise((r) => setImmediate(r));
    }
    return watched;
  }
}
