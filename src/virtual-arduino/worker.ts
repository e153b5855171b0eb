/**
 * The Virtual Arduino's Web Worker: a VirtualBoard (board.ts) run in real time (pacer.ts) in
 * 10 ms slices, talking to the page by messages; a slice ends early once the board has answered
 * the host (VirtualBoard.runAnswering), so a host that asks and waits is not kept waiting for the
 * rest of a slice. The worker file itself
 * (web/connection/virtual-arduino.worker.ts) only calls `serveBoard(self)`; this module takes any
 * message port-like scope, so Node tests drive it with a fake one.
 *
 * Page -> worker (`ToBoard`): boot (the firmware's Intel HEX, optional EEPROM contents and
 * bootloader), open (the host's port, numbered) and close, signals (DTR, as Web Serial's setSignals: asserting
 * it resets the board into its bootloader), write (host bytes), reset (the board's reset button),
 * hand (the arm moved by hand while its servos are off; answered by hand, whether it moved).
 * Worker -> page (`FromBoard`): booted (with the time construction took), data (firmware bytes,
 * after each slice, with the board's simulated time and the number of the open they came out on), telemetry (10 Hz: LCD, servos, pulses, speed), eeprom (after the firmware
 * wrote it, so the page can keep calibration across visits), fatal (the simulation failed).
 */
import { VirtualBoard, type BoardTelemetry } from './board';
import { RealTimePacer, runRealTime } from './pacer';
import { realClock, type Clock } from '../clock';

export type ToBoard =
  | {
      readonly type: 'boot';
      /** The application's Intel HEX, or null for none (a board with only its bootloader). */
      readonly hex: string | null;
      readonly eeprom?: Uint8Array;
      /** The bootloader's Intel HEX: the board then starts from it after every reset. */
      readonly bootloader?: string;
    }
  /**
   * The host opens the port. `port` numbers the opens (default: the last one plus 1): the bytes
   * of each 'data' say which open they came out on, because a slice's bytes posted before the
   * worker saw this open may still be queued for the page when it arrives, and they are not the
   * new port's (on a real port, what the board sent before the open is gone).
   */
  | { readonly type: 'open'; readonly port?: number }
  | { readonly type: 'signals'; readonly dataTerminalReady: boolean }
  | { readonly type: 'close' }
  | { readonly type: 'write'; readonly bytes: Uint8Array }
  | { readonly type: 'reset' }
  /** A hand moves the arm (joints 1..3 to these servo angles, deg from centre): answered by 'hand'. */
  | { readonly type: 'hand'; readonly servoDeg: readonly number[] };

export interface SpeedFigures {
  /** Simulated MHz while running (cycles per busy wall-clock microsecond): the headroom. */
  readonly mhz: number;
  /** Simulated time over wall time in the last window (1.0 = keeping up with real time). */
  readonly realTime: number;
  /** Share of wall time the worker spent simulating in the last window. */
  readonly load: number;
  /** Wall-clock time dropped since boot because the simulation fell behind (ms). */
  readonly droppedMs: number;
}

export type FromBoard =
  | { readonly type: 'booted'; readonly ms: number }
  | { readonly type: 'data'; readonly bytes: Uint8Array; readonly simMs: number; readonly port: number }
  | { readonly type: 'telemetry'; readonly t: BoardTelemetry; readonly speed: SpeedFigures }
  | { readonly type: 'eeprom'; readonly bytes: Uint8Array }
  | { readonly type: 'fatal'; readonly message: string }
  /** Whether the hand could move the arm (not while the servos hold it). */
  | { readonly type: 'hand'; readonly moved: boolean };

/** What serveBoard needs of a worker's global scope. */
export interface BoardScope {
  postMessage(message: FromBoard, transfer?: Transferable[]): void;
  addEventListener(type: 'message', listener: (ev: { data: ToBoard }) => void): void;
}

export interface ServeOptions {
  /** The wall clock the board is paced to (default the real one). */
  readonly clock?: Clock;
  readonly sliceMs?: number;
  readonly telemetryMs?: number;
}

export function serveBoard(scope: BoardScope, options: ServeOptions = {}): void {
  const clock = options.clock ?? realClock;
  const now = () => clock.now();
  const telemetryMs = options.telemetryMs ?? 100;
  let board: VirtualBoard | null = null;
  let stop: (() => void) | null = null;
  const pacer = new RealTimePacer();
  let win = { at: now(), cycles: 0, busy: 0 };
  let speed: SpeedFigures = { mhz: 0, realTime: 0, load: 0, droppedMs: 0 };
  let lastTelemetry = 0;
  let eepromSent: Uint8Array | null = null;
  /** The number of the port's last open (0: never opened). */
  let port = 0;

  const post = (m: FromBoard, transfer?: Transferable[]) => scope.postMessage(m, transfer);
  const fail = (e: unknown) => {
    stop?.();
    stop = null;
    post({ type: 'fatal', message: e instanceof Error ? e.message : String(e) });
  };

  const afterSlice = (cycles: number, tookMs: number) => {
    if (!board) return;
    const out = board.takeOutput();
    if (out.length) post({ type: 'data', bytes: out, simMs: board.rig.vm.timeS * 1000, port }, [out.buffer]);
    win.cycles += cycles;
    win.busy += tookMs;
    const t = now();
    if (t - win.at >= 1000) {
      const wall = t - win.at;
      speed = {
        mhz: win.busy > 0 ? win.cycles / (win.busy * 1000) : 0,
        realTime: win.cycles / 16_000 / wall,
        load: win.busy / wall,
        droppedMs: pacer.droppedMs,
      };
      win = { at: t, cycles: 0, busy: 0 };
    }
    if (t - lastTelemetry >= telemetryMs) {
      lastTelemetry = t;
      post({ type: 'telemetry', t: board.telemetry(), speed });
      const ee = board.rig.vm.eeprom;
      if (eepromSent && !sameBytes(ee, eepromSent)) {
        eepromSent = ee.slice();
        post({ type: 'eeprom', bytes: ee.slice() });
      }
    }
  };

  scope.addEventListener('message', (ev) => {
    const m = ev.data;
    try {
      switch (m.type) {
        case 'boot': {
          stop?.();
          const t0 = now();
          board = new VirtualBoard(m.hex, {
            ...(m.eeprom ? { eeprom: m.eeprom } : {}),
            ...(m.bootloader ? { bootloader: m.bootloader } : {}),
          });
          eepromSent = board.rig.vm.eeprom.slice();
          post({ type: 'booted', ms: now() - t0 });
          const b = board;
          stop = runRealTime(
            {
              runCycles: (c) => {
                try {
                  return b.runAnswering(c);
                } catch (e) {
                  fail(e);
                  return c;
                }
              },
            },
            { clock, pacer, sliceMs: options.sliceMs ?? 10, onSlice: afterSlice },
          );
          return;
        }
        case 'open':
          port = m.port ?? port + 1;
          board?.open();
          return;
        case 'close':
          board?.close();
          return;
        case 'signals':
          board?.setSignals({ dataTerminalReady: m.dataTerminalReady });
          return;
        case 'write':
          board?.write(m.bytes);
          return;
        case 'reset':
          board?.pressReset();
          return;
        case 'hand':
          post({ type: 'hand', moved: board?.rig.moveByHand(m.servoDeg) ?? false });
          return;
      }
    } catch (e) {
      fail(e);
    }
  });
}

function sameBytes(a: Uint8Array, b: Uint8Array): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}
