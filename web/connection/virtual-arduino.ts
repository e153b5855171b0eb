/**
 * The Virtual Arduino connection: the Arm3R firmware (the very image flashed to a real Mega,
 * shipped with the page as firmware/arm3r.hex) running in avr8js in a Web Worker, paced to real
 * time, on a simulated arm: servo models on the output pins, potentiometers on the ADC. Its UART0
 * is a ByteTransport given to src/link's SerialLinkConnection, so the page drives it through the
 * same protocol code as a board on Web Serial and cannot tell them apart.
 *
 * One board per page (`virtualArduino`): it powers up on the first connect and keeps running, as
 * a board on the desk does. Connect opens the port (DTR resets the board, except on the first
 * open after power-on); Disconnect closes it; the board runs on (a stream cut off meets the
 * firmware's watchdog). The EEPROM (calibration) is kept in localStorage across visits.
 *
 * The board has the Mega's real bootloader (web/public/firmware/bootloader/, GPL-2.0, unmodified
 * beside our MIT code): every reset starts it, it waits 0.83 s for a host, then starts the
 * firmware; `pulseDtr()` resets it as Web Serial's setSignals does, and src/flash's flashImage
 * installs a new program through it, as on a real board (web/flash/). What it writes lasts until
 * the page closes.
 *
 * Tests reach the board through `wrapTransport` (fault injection) and the e2e build's
 * `window.__arm3rVirtual` (web/test-hooks/virtual-arduino.ts); neither is in the production build.
 */
import type { ArmModel } from '../../src/arm';
import { SerialLinkConnection } from '../../src/link/connection';
import type { ConnectionEntry } from '../state/connections';
import { BoardClock } from '../../src/virtual-arduino/board-clock';
import { realClock } from '../../src/clock';
import { TransportEvents, type ByteTransport } from '../../src/link/transport';
import type { BoardTelemetry } from '../../src/virtual-arduino/board';
import type { FromBoard, SpeedFigures, ToBoard } from '../../src/virtual-arduino/worker';

export const VIRTUAL_LABEL = 'Virtual Arduino (real firmware, no board)';
const EEPROM_KEY = 'arm3r.virtual-arduino.eeprom';

export interface VirtualTelemetry {
  readonly board: BoardTelemetry;
  readonly speed: SpeedFigures;
}

export interface VirtualTimings {
  /** Fetching the firmware image (ms). */
  readonly fetchMs: number | null;
  /** Building the simulated board in the worker (ms). */
  readonly bootMs: number | null;
  /** From the first connect to the worker running (ms). */
  readonly startMs: number | null;
}

/** Why this browser cannot run the Virtual Arduino, or null when it can. */
export function virtualArduinoUnavailable(): string | null {
  if (typeof Worker === 'undefined')
    return 'This browser cannot run Web Workers, which the Virtual Arduino needs; use the simulated arm.';
  return null;
}

function loadEeprom(): Uint8Array | undefined {
  try {
    const s = localStorage.getItem(EEPROM_KEY);
    if (!s) return undefined;
    const bin = atob(s);
    return Uint8Array.from(bin, (c) => c.charCodeAt(0));
  } catch {
    return undefined;
  }
}

function saveEeprom(bytes: Uint8Array): void {
  try {
    let s = '';
    for (const b of bytes) s += String.fromCharCode(b);
    localStorage.setItem(EEPROM_KEY, btoa(s));
  } catch {
    // storage full or disabled: calibration lasts until the page closes
  }
}

export class VirtualArduino {
  /** The board's simulated clock, for the link's session and streamer. */
  readonly clock = new BoardClock();
  /**
   * The board's time as last reported, for the flasher: its timeouts are shorter than a worker
   * slice on a busy machine, so it must not run on between reports (board-clock.ts).
   */
  readonly flashClock = new BoardClock(realClock, 0);
  private worker: Worker | null = null;
  private booting: Promise<Worker> | null = null;
  private events: TransportEvents | null = null;
  private telemetry_: VirtualTelemetry | null = null;
  private readonly listeners = new Set<(t: VirtualTelemetry) => void>();
  private timings_: { fetchMs: number | null; bootMs: number | null; startMs: number | null } = {
    fetchMs: null,
    bootMs: null,
    startMs: null,
  };
  /**
   * A seam for tests: every transport opened passes through it (the e2e build's test hooks put
   * a fault-injecting transport here). Null in the page: the link talks to the worker directly.
   */
  wrapTransport: ((raw: ByteTransport) => ByteTransport) | null = null;
  /** Whether the next power-up has an erased application (see eraseProgram). */
  private erased = false;
  /** The number of the port's last open (the worker tags its bytes with it), and how many there were. */
  private port = 0;
  private opens = 0;
  /** moveByHand's callers waiting for the worker's answer, in order. */
  private readonly handReplies: ((moved: boolean) => void)[] = [];

  /**
   * @param hexUrl the firmware the board has when it powers up
   * @param bootloaderUrl the bootloader's Intel HEX, or null for a board without one
   */
  constructor(
    private readonly hexUrl: string,
    private readonly bootloaderUrl: string | null = null,
  ) {}

  get telemetry(): VirtualTelemetry | null {
    return this.telemetry_;
  }

  get timings(): VirtualTimings {
    return { ...this.timings_ };
  }

  get running(): boolean {
    return this.worker !== null;
  }

  onTelemetry(l: (t: VirtualTelemetry) => void): () => void {
    this.listeners.add(l);
    return () => this.listeners.delete(l);
  }

  private post(m: ToBoard, transfer?: Transferable[]): void {
    this.worker?.postMessage(m, transfer ?? []);
  }

  /** Powers the board up (once): fetch the image, start the worker, boot the firmware. */
  private start(): Promise<Worker> {
    if (this.worker) return Promise.resolve(this.worker);
    if (this.booting) return this.booting;
    this.booting = (async () => {
      const t0 = performance.now();
      const [hex, bootloader] = await Promise.all([
        this.erased ? null : fetchImage(this.hexUrl, 'firmware image'),
        this.bootloaderUrl === null ? null : fetchImage(this.bootloaderUrl, 'bootloader'),
      ]);
      this.timings_.fetchMs = performance.now() - t0;
      const w = new Worker(new URL('./virtual-arduino.worker.ts', import.meta.url), {
        type: 'module',
        name: 'virtual-arduino',
      });
      await new Promise<void>((resolve, reject) => {
        const onMessage = (ev: MessageEvent<FromBoard>) => this.onMessage(ev.data, resolve, reject);
        w.addEventListener('message', onMessage);
        w.addEventListener('error', (ev) => {
          const msg = `The Virtual Arduino stopped: ${ev.message || 'its worker failed to start'}.`;
          reject(new Error(msg));
          this.died(msg);
        });
        const eeprom = loadEeprom();
        w.postMessage({
          type: 'boot',
          hex,
          ...(eeprom ? { eeprom } : {}),
          ...(bootloader !== null ? { bootloader } : {}),
        } satisfies ToBoard);
      });
      this.worker = w;
      this.timings_.startMs = performance.now() - t0;
      performance.mark('arm3r:virtual-arduino:running');
      return w;
    })().finally(() => {
      this.booting = null;
    });
    return this.booting;
  }

  private onMessage(m: FromBoard, booted: () => void, failed: (e: Error) => void): void {
    switch (m.type) {
      case 'booted':
        this.clock.restart();
        this.flashClock.restart();
        this.timings_.bootMs = m.ms;
        booted();
        return;
      case 'data':
        this.clock.sync(m.simMs);
        // Bytes sent before the port's last open (still queued when it came) are not this
        // port's: a real port starts empty, and a banner from before would be taken as this
        // open's, answered while the board resets into its bootloader, and hold it there.
        if (m.port === this.port) this.events?.emitData(m.bytes);
        // After the bytes: they came out by then, so a timeout due by then must not fire first.
        this.flashClock.sync(m.simMs);
        return;
      case 'telemetry':
        this.clock.sync(m.t.timeS * 1000, m.speed.realTime);
        this.flashClock.sync(m.t.timeS * 1000);
        this.telemetry_ = { board: m.t, speed: m.speed };
        for (const l of [...this.listeners]) l(this.telemetry_);
        return;
      case 'hand':
        this.handReplies.shift()?.(m.moved);
        return;
      case 'eeprom':
        saveEeprom(m.bytes);
        return;
      case 'fatal': {
        const msg = `The Virtual Arduino's simulation failed (${m.message}); connect again to restart it.`;
        failed(new Error(msg));
        this.kill(msg);
        return;
      }
    }
  }

  private died(reason: string): void {
    this.worker?.terminate();
    this.worker = null;
    this.telemetry_ = null;
    const ev = this.events;
    this.events = null;
    ev?.emitClose(reason);
  }

  /** Opens the board's port: a ByteTransport over the worker (through `wrapTransport`, if set). */
  async openTransport(): Promise<ByteTransport> {
    await this.start();
    this.events?.emitClose('another connection opened the Virtual Arduino');
    const events = new TransportEvents();
    this.events = events;
    this.port = ++this.opens;
    this.post({ type: 'open', port: this.port });
    const raw: ByteTransport = {
      write: async (bytes) => {
        if (events.isClosed || !this.worker) throw new Error('the Virtual Arduino is not connected');
        const copy = bytes.slice();
        this.post({ type: 'write', bytes: copy }, [copy.buffer]);
      },
      onData: (l) => events.onData(l),
      onClose: (l) => events.onClose(l),
      close: async () => {
        if (this.events === events) {
          this.post({ type: 'close' });
          this.events = null;
        }
        events.emitClose(null);
      },
    };
    return this.wrapTransport ? this.wrapTransport(raw) : raw;
  }

  /**
   * Pulls the cable out: the page's link closes; the board runs on (its watchdog will hold). The
   * reason is the whole message the page shows (once, in the alert bar: the panel reports it).
   */
  unplug(reason = UNPLUGGED): void {
    const ev = this.events;
    if (!ev) return;
    this.post({ type: 'close' });
    this.events = null;
    ev.emitClose(reason);
  }

  /** Ends the simulation (the worker is terminated); the next connect powers a new board up. */
  kill(reason = 'the Virtual Arduino was switched off (its worker ended)'): void {
    this.died(reason);
  }

  /** The board's reset button: the firmware restarts; the port stays open. */
  pressReset(): void {
    this.post({ type: 'reset' });
  }

  /**
   * Switches the board off and makes the next one a board with only its bootloader (as a Mega
   * comes from the shop, or after a failed install): the next connect powers it up, and Install
   * puts Arm3R firmware on it. The EEPROM (calibration) stays.
   */
  eraseProgram(): void {
    this.erased = true;
    this.kill('the Virtual Arduino was switched off to erase its program');
  }

  /** After a flash: Arm3R's firmware is on the board again (a later power-up has it too). */
  rememberProgram(kind: 'arm3r' | 'other'): void {
    if (kind === 'arm3r') this.erased = false;
  }

  /**
   * DTR off and on, as Web Serial's `setSignals` does through a real Mega's reset capacitor: the
   * board restarts into its bootloader (while the port is open). The flasher's `reset`.
   */
  /**
   * A hand moves the arm (joints 1..3 to these servo angles, degrees from centre) while its
   * servos are off: resolves whether it moved (not while they hold it). For tests.
   */
  moveByHand(servoDeg: readonly number[]): Promise<boolean> {
    if (!this.worker) return Promise.resolve(false);
    return new Promise((resolve) => {
      this.handReplies.push(resolve);
      this.post({ type: 'hand', servoDeg: [...servoDeg] });
    });
  }

  async pulseDtr(): Promise<void> {
    this.post({ type: 'signals', dataTerminalReady: false });
    this.post({ type: 'signals', dataTerminalReady: true });
  }
}

async function fetchImage(url: string, what: string): Promise<string> {
  try {
    const r = await fetch(url);
    if (!r.ok) throw new Error(`HTTP ${r.status}`);
    return await r.text();
  } catch (e) {
    throw new Error(
      `The Virtual Arduino could not load its ${what} (${url}: ${e instanceof Error ? e.message : String(e)}). Reload the page; if it persists, rebuild with npm run build.`,
      { cause: e },
    );
  }
}

const pageUrl = (path: string) =>
  new URL(path, typeof document !== 'undefined' ? document.baseURI : 'http://localhost/').href;

/** The page's Arm3R firmware image (what Install writes, and what the Virtual Arduino starts with). */
export const ARM3R_HEX_URL = pageUrl('firmware/arm3r.hex');

export const virtualArduino = new VirtualArduino(
  ARM3R_HEX_URL,
  pageUrl('firmware/bootloader/stk500boot_v2_mega2560.hex'),
);

/** A Connection to the Virtual Arduino, through the same protocol session as Web Serial. */
export function createVirtualArduinoConnection(
  board: VirtualArduino = virtualArduino,
  arm?: ArmModel,
): SerialLinkConnection {
  return new SerialLinkConnection({
    kind: 'virtual-arduino',
    label: VIRTUAL_LABEL,
    ...(arm ? { arm } : {}),
    openTransport: () => board.openTransport(),
    session: { clock: board.clock },
  });
}

/** Why the link closed when the Virtual Arduino's cable is pulled, and what to do. */
export const UNPLUGGED =
  'the Virtual Arduino’s cable was unplugged (any move stops; the board runs on): press Connect to plug it back in';

export const VIRTUAL_ID = 'virtual-arduino';

/** The connection menu's entry for the Virtual Arduino. */
export const virtualArduinoEntry: ConnectionEntry = {
  id: VIRTUAL_ID,
  label: VIRTUAL_LABEL,
  unavailable: virtualArduinoUnavailable,
  create: ({ arm }) => createVirtualArduinoConnection(virtualArduino, arm),
};
