/**
 * The page's link (src/link: SerialLinkConnection, ProtocolSession, streamer) against the real
 * Arm3R firmware on a VirtualBoard, on the simulation's clock, for the fault-injection tests:
 * the session's timers and the streamer's `now` read simulated time, and `run()` steps the CPU
 * 1 ms at a time, delivering the firmware's bytes and firing due timers in between. Between the
 * link and the board sits a fault-injecting transport (fault-transport.ts), and the board's
 * servo pulses are recorded, so a test can check what the arm really did.
 */
import { SerialLinkConnection } from '../../src/link/connection';
import { drivenClock } from '../clock';
import { TransportEvents, type ByteTransport } from '../../src/link/transport';
import { VirtualBoard } from '../../src/virtual-arduino/board';
import { faultyTransport, type FaultSettings, type FaultyTransport } from './fault-transport';
import type { Pulse } from '../../src/virtual-arduino/servo-pulses';

export interface Harness {
  readonly board: VirtualBoard;
  readonly link: SerialLinkConnection;
  readonly faults: FaultSettings;
  /** The current transport (a new one each open). */
  transport(): FaultyTransport | null;
  /** Simulated milliseconds since power-on. */
  now(): number;
  /** Runs `ms` of simulated time (or until `until()`), with the host's work every millisecond. */
  run(ms: number, until?: () => boolean): Promise<void>;
  /** Runs until `p` settles (at most `maxMs`), then returns its value. */
  settle<T>(p: Promise<T>, maxMs: number): Promise<T>;
  /** Pulls the cable out: the host sees the link close with this reason; the board runs on. */
  unplug(reason?: string): void;
  /**
   * The board's TX wire comes off (or its adapter stops delivering): from now on (until called
   * with false) not one byte reaches the host, while the port stays open and the board still
   * hears the host.
   */
  mute(on?: boolean): void;
  /** Every host -> board byte written, as text (after `toBoard`, before the noise). */
  written(): string;
  /** Servo pulses on joint j (0..2) since the last clearPulses(). */
  pulses(j: number): readonly Pulse[];
  clearPulses(): void;
}

export interface HarnessOptions {
  /** Seed of the noise generator (each open adds one). */
  readonly seed?: number;
  readonly stallMs?: number;
  /** Rewrites each host write before the noise (a targeted fault: one damaged byte). */
  readonly toBoard?: (bytes: Uint8Array) => Uint8Array;
}

export function harness(hex: string, options: HarnessOptions = {}): Harness {
  const board = new VirtualBoard(hex, { history: true });
  const vm = board.rig.vm;
  const now = () => vm.timeS * 1000;
  const clock = drivenClock(now);
  const faults: FaultSettings = { rate: 0 };
  let events: TransportEvents | null = null;
  let current: FaultyTransport | null = null;
  let opens = 0;
  let written = '';
  let muted = false;

  const openTransport = async (): Promise<ByteTransport> => {
    const ev = new TransportEvents();
    events = ev;
    board.open();
    const raw: ByteTransport = {
      async write(bytes) {
        if (ev.isClosed) throw new Error('the port is closed');
        const out = options.toBoard ? options.toBoard(bytes) : bytes;
        for (const b of out) written += String.fromCharCode(b);
        board.write(out);
      },
      onData: (l) => ev.onData(l),
      onClose: (l) => ev.onClose(l),
      async close() {
        board.close();
        ev.emitClose(null);
      },
    };
    current = faultyTransport(raw, faults, (options.seed ?? 1) + opens++);
    return current;
  };

  const link = new SerialLinkConnection({
    kind: 'virtual-arduino',
    label: 'Virtual Arduino',
    openTransport,
    session: { clock, stallMs: options.stallMs ?? 1500 },
  });

  const run = async (ms: number, until?: () => boolean) => {
    const end = now() + ms;
    while (now() < end && !(until && until())) {
      vm.runMs(1);
      const out = board.takeOutput();
      if (out.length && events && !events.isClosed && !muted) events.emitData(out);
      clock.fireDue();
      await new Promise((r) => setImmediate(r));
    }
  };

  const settle = async <T>(p: Promise<T>, maxMs: number): Promise<T> => {
    let done = false;
    const q = p.finally(() => (done = true));
    q.catch(() => undefined);
    await run(maxMs, () => done);
    if (!done) throw new Error(`not settled within ${maxMs} ms of simulated time`);
    return q;
  };

  return {
    board,
    link,
    faults,
    transport: () => current,
    now,
    run,
    settle,
    unplug(reason = 'the USB cable was unplugged') {
      board.close();
      events?.emitClose(reason);
    },
    mute(on = true) {
      muted = on;
    },
    written: () => written,
    pulses: (j) => board.rig.pulses.history(board.rig.pins[j]!),
    clearPulses: () => board.rig.pulses.clear(),
  };
}
