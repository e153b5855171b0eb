/**
 * The page's link (src/link: SerialLinkConnection, ProtocolSession, streamer) against the real
 * Arm3R firmware on the board desk (src/virtual-arduino/desk.ts), on the board's clock, for the
 * fault-injection tests: the session's timers and the streamer's `now` read simulated time, and
 * `run()` steps the board 1 ms at a time, delivering the firmware's bytes and firing due timers
 * in between. Between the
 * link and the board sits a fault-injecting transport (fault-transport.ts), and the board's
 * servo pulses are recorded, so a test can check what the arm really did.
 */
import { SerialLinkConnection } from '../../src/link/connection';
import type { ByteTransport } from '../../src/link/transport';
import type { VirtualBoard } from '../../src/virtual-arduino/board';
import { BoardDesk } from '../../src/virtual-arduino/desk';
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
  const desk = new BoardDesk(hex, {
    rig: { history: true },
    ...(options.toBoard ? { toBoard: options.toBoard } : {}),
  });
  const board = desk.board;
  const now = () => desk.now();
  const faults: FaultSettings = { rate: 0 };
  let current: FaultyTransport | null = null;
  let opens = 0;

  const openTransport = async (): Promise<ByteTransport> => {
    current = faultyTransport(desk.openTransport(), faults, (options.seed ?? 1) + opens++);
    return current;
  };

  const link = new SerialLinkConnection({
    kind: 'virtual-arduino',
    label: 'Virtual Arduino',
    openTransport,
    session: { clock: desk.clock, stallMs: options.stallMs ?? 1500 },
  });

  return {
    board,
    link,
    faults,
    transport: () => current,
    now,
    run: (ms, until) => desk.run(ms, until ? { until } : {}),
    settle: (p, maxMs) => desk.settle(p, maxMs),
    unplug: (reason) => desk.unplug(reason),
    mute: (on) => desk.mute(on),
    written: () => desk.written(),
    pulses: (j) => board.rig.pulses.history(board.rig.pins[j]!),
    clearPulses: () => board.rig.pulses.clear(),
  };
}
