/**
 * A mock of `navigator.serial` for the page, injected before any page script with
 * page.addInitScript. It behaves as Chrome's Web Serial does where the page could get it wrong
 * (field notes, section 4), with the fake Arm3R firmware (test-support/link/fake-firmware.ts) at the other
 * end of the cable:
 *
 * - `requestPort()` needs a user gesture (SecurityError otherwise); `getPorts()` lists granted ports;
 * - `readable`/`writable` are null until `open()`; `open()` on an open port is InvalidStateError,
 *   on a busy or unplugged one NetworkError; `close()` rejects while a stream is locked;
 * - opening resets the board (DTR): the banner comes a little after `open()`;
 * - replies arrive split across reads (random chunks of 1..maxChunk bytes);
 * - the firmware's 128-byte receive buffer drops bytes on overflow;
 * - unplug errors both streams and fires `disconnect`; replug is a new SerialPort with the same
 *   getInfo() and fires `connect`.
 *
 * The test controls and inspects it through `window.__serialMock` (see MockControl).
 */
import type { Page } from '@playwright/test';
import { createFakeFirmware, type FakeFirmwareOptions } from '../../test-support/link/fake-firmware';

export interface MockSerialOptions {
  /** A port is already granted at load (getPorts() returns it). */
  readonly granted?: boolean;
  /** The user cancels the chooser (NotFoundError). */
  readonly cancelChooser?: boolean;
  /** open() fails as when another tab or program holds the port. */
  readonly busy?: boolean;
  /** Largest chunk per read (default 9). */
  readonly maxChunk?: number;
  readonly firmware?: FakeFirmwareOptions;
}

/** What the test reads back (window.__serialMock.log()). */
export interface MockLog {
  /** Every byte the page wrote, as text. */
  written: string;
  /** Each open(): options and time (ms since page start). */
  opens: { baudRate: number; bufferSize: number; at: number }[];
  /** When the banner was sent, per open. */
  bannerAt: number[];
  /** When the first byte was written after each open. */
  firstWriteAt: number[];
  requestPortCalls: number;
  /** Largest sum of unanswered line bytes (lines written minus replies), per the firmware's view. */
  maxUnanswered: number;
  /** The firmware's stats of the current board. */
  dropped: number;
  setpoints: number[][];
  received: string[];
  state: string;
}

export async function installMockSerial(page: Page, options: MockSerialOptions = {}): Promise<void> {
  const content = `(${mockMain.toString()})(${createFakeFirmware.toString()}, ${JSON.stringify(options)});`;
  await page.addInitScript({ content });
}

/** Runs in the page. Self-contained: it may use only its arguments and browser globals. */
function mockMain(createFw: typeof createFakeFirmware, opts: MockSerialOptions): void {
  const INFO = { usbVendorId: 0x2341, usbProductId: 0x0042 };
  const maxChunk = opts.maxChunk ?? 9;
  const log: MockLog = {
    written: '',
    opens: [],
    bannerAt: [],
    firstWriteAt: [],
    requestPortCalls: 0,
    maxUnanswered: 0,
    dropped: 0,
    setpoints: [],
    received: [],
    state: '',
  };
  let busy = !!opts.busy;
  const granted: MockPort[] = [];
  const serial = new EventTarget();

  const fire = (type: string, port: MockPort) => {
    const ev = new Event(type);
    Object.defineProperty(ev, 'target', { value: port });
    port.dispatchEvent(new Event(type));
    serial.dispatchEvent(ev);
  };

  class MockPort extends EventTarget {
    readable: ReadableStream<Uint8Array> | null = null;
    writable: WritableStream<Uint8Array> | null = null;
    plugged = true;
    fw: ReturnType<typeof createFakeFirmware> | null = null;
    private timer: ReturnType<typeof setInterval> | null = null;
    private ctrl: ReadableStreamDefaultController<Uint8Array> | null = null;
    private unanswered: number[] = [];
    private partial = 0;

    getInfo() {
      return { ...INFO };
    }

    async open(o: { baudRate: number; bufferSize?: number }) {
      if (!o || !o.baudRate)
        throw new TypeError(
          "Failed to execute 'open' on 'SerialPort': required member baudRate is undefined.",
        );
      if (this.readable || this.writable)
        throw new DOMException('The port is already open.', 'InvalidStateError');
      if (!this.plugged || busy) throw new DOMException('Failed to open serial port.', 'NetworkError');
      const t0 = performance.now();
      log.opens.push({ baudRate: o.baudRate, bufferSize: o.bufferSize ?? 255, at: t0 });
      const pending: number[] = [];
      let bannerSeen = false;
      const fw = createFw(
        t0,
        (bytes) => {
          let text = '';
          for (const b of bytes) text += String.fromCharCode(b);
          if (!bannerSeen && text.startsWith('Arm3R ')) {
            bannerSeen = true;
            log.bannerAt.push(performance.now());
          }
          if (/^(ok|error:)/.test(text)) this.unanswered.shift();
          for (const b of bytes) pending.push(b);
        },
        opts.firmware ?? {},
      );
      this.fw = fw;
      this.unanswered = [];
      this.partial = 0;
      let firstWrite = true;
      this.readable = new ReadableStream<Uint8Array>({
        start: (c) => {
          this.ctrl = c;
        },
        cancel: () => {
          this.ctrl = null;
        },
      });
      this.writable = new WritableStream<Uint8Array>({
        write: (chunk) => {
          if (!this.plugged) throw new DOMException('The device has been lost.', 'NetworkError');
          if (firstWrite) {
            firstWrite = false;
            log.firstWriteAt.push(performance.now());
          }
          let atStart = this.partial === 0;
          for (const b of chunk) {
            log.written += String.fromCharCode(b);
            // Count line bytes the way the host must (real-time bytes at a line start excluded).
            if (atStart && (b === 0x3f || b === 0x21 || b === 0x7e || b === 0x5e)) continue;
            if (b === 10 && this.partial === 0) continue;
            this.partial++;
            atStart = false;
            if (b === 10) {
              this.unanswered.push(this.partial);
              this.partial = 0;
              atStart = true;
              const sum = this.unanswered.reduce((a, v) => a + v, 0);
              log.maxUnanswered = Math.max(log.maxUnanswered, sum);
            }
          }
          fw.receive(chunk);
        },
      });
      this.timer = setInterval(() => {
        fw.advance(performance.now());
        while (pending.length && this.ctrl) {
          const n = 1 + Math.floor(Math.random() * maxChunk);
          this.ctrl.enqueue(Uint8Array.from(pending.splice(0, n)));
        }
      }, 3);
    }

    async close() {
      if (this.readable?.locked || this.writable?.locked)
        throw new TypeError("Failed to execute 'close' on 'SerialPort': Cannot cancel a locked stream");
      this.stop();
    }

    stop() {
      if (this.timer) clearInterval(this.timer);
      this.timer = null;
      this.readable = null;
      this.writable = null;
      this.ctrl = null;
    }

    unplug() {
      this.plugged = false;
      const err = new DOMException('The device has been lost.', 'NetworkError');
      try {
        this.ctrl?.error(err);
      } catch {
        // already errored
      }
      const w = this.writable;
      if (w && !w.locked) void w.abort(err).catch(() => undefined);
      if (this.timer) clearInterval(this.timer);
      this.timer = null;
      this.readable = null;
      this.writable = null;
      fire('disconnect', this);
    }
  }

  let current = new MockPort();
  if (opts.granted) granted.push(current);

  const api = Object.assign(serial, {
    async requestPort() {
      log.requestPortCalls++;
      const ua = (navigator as Navigator & { userActivation?: { isActive: boolean } }).userActivation;
      if (ua && !ua.isActive)
        throw new DOMException(
          'Failed to execute requestPort on Serial: Must be handling a user gesture to show a permission request.',
          'SecurityError',
        );
      if (opts.cancelChooser) throw new DOMException('No port selected by the user.', 'NotFoundError');
      if (!current.plugged) throw new DOMException('No port selected by the user.', 'NotFoundError');
      if (!granted.includes(current)) granted.push(current);
      return current;
    },
    async getPorts() {
      return granted.filter((p) => p.plugged);
    },
  });
  Object.defineProperty(Navigator.prototype, 'serial', { configurable: true, get: () => api });

  const control = {
    log(): MockLog {
      const fw = current.fw;
      return {
        ...log,
        dropped: fw ? fw.stats.dropped : 0,
        setpoints: fw ? fw.stats.setpoints.map((s) => s.slice()) : [],
        received: fw ? fw.stats.received.slice() : [],
        state: fw ? fw.state().state : '',
      };
    },
    unplug() {
      current.unplug();
    },
    replug() {
      const wasGranted = granted.includes(current);
      current = new MockPort();
      if (wasGranted) granted.push(current);
      fire('connect', current);
    },
    reset() {
      current.fw?.reset(performance.now());
    },
    setBusy(b: boolean) {
      busy = b;
    },
  };
  (window as unknown as { __serialMock: typeof control }).__serialMock = control;
}

export type MockControl = {
  log(): MockLog;
  unplug(): void;
  replug(): void;
  reset(): void;
  setBusy(b: boolean): void;
};

/** Reads the mock's log in the page. */
export function mockLog(page: Page): Promise<MockLog> {
  return page.evaluate(() => (window as unknown as { __serialMock: MockControl }).__serialMock.log());
}

export function mockDo(page: Page, what: 'unplug' | 'replug' | 'reset'): Promise<void> {
  return page.evaluate((w) => (window as unknown as { __serialMock: MockControl }).__serialMock[w](), what);
}

/** The lines the page wrote (real-time bytes removed). */
export function writtenLines(log: MockLog): string[] {
  return log.written
    .split('\n')
    .map((l) => l.replace(/^[?!~^]+/, ''))
    .filter(Boolean);
}
