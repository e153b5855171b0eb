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
 * Tests reach the board through `wrapTransport` (fault injection) and the e2e build's
 * `window.__arm3rVirtual` (web/test-hooks/virtual-arduino.ts); neither is in the production build.
 */
import type { ArmModel } from '../../src/arm';
import { SerialLinkConnection } from '../../src/link/connection';
import type { ConnectionEntry } from '../state/connections';
import { BoardClock } from '../../src/virtual-arduino/board-clock';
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

  constructor(private readonly hexUrl: string) {}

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
      let hex: string;
      try {
        const r = await fetch(this.hexUrl);
        if (!r.ok) throw new Error(`HTTP ${r.status}`);
        hex = await r.text();
      } catch (e) {
        throw new Error(
          `The Virtual Arduino could not load the firmware image (${this.hexUrl}: ${e instanceof Error ? e.message : String(e)}). Reload the page; if it persists, rebuild with npm run build.`,
          { cause: e },
        );
      }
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
        w.postMessage({ type: 'boot', hex, ...(eeprom ? { eeprom } : {}) } satisfies ToBoard);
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
        this.timings_.bootMs = m.ms;
        booted();
        return;
      case 'data':
        this.clock.sync(m.simMs);
        this.events?.emitData(m.bytes);
        return;
      case 'telemetry':
        this.clock.sync(m.t.timeS * 1000, m.speed.realTime);
        this.telemetry_ = { board: m.t, speed: m.speed };
        for (const l of [...this.listeners]) l(this.telemetry_);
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
    this.post({ type: 'open' });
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

  /** Pulls the cable out: the page's link closes; the board runs on (its watchdog will hold). */
  unplug(reason = 'the Virtual Arduino’s cable was unplugged'): void {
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
}

export const virtualArduino = new VirtualArduino(
  new URL('firmware/arm3r.hex', typeof document !== 'undefined' ? document.baseURI : 'http://localhost/')
    .href,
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
    now: () => board.clock.now(),
  });
}

export const VIRTUAL_ID = 'virtual-arduino';

/** The connection menu's entry for the Virtual Arduino. */
export const virtualArduinoEntry: ConnectionEntry = {
  id: VIRTUAL_ID,
  label: VIRTUAL_LABEL,
  unavailable: virtualArduinoUnavailable,
  create: ({ arm }) => createVirtualArduinoConnection(virtualArduino, arm),
};
