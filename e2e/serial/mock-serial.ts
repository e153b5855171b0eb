/**
 * A mock of `navigator.serial` for the page, injected before any page script with
 * page.addInitScript. It behaves as Chrome's Web Serial does where the page could get it wrong
 * (field notes, section 4), with the fake Arm3R firmware (test-support/link/fake-firmware.ts) at the other
 * end of the cable:
 *
 * - `requestPort()` needs a user gesture (SecurityError otherwise) and records its filters;
 *   `getPorts()` lists granted ports; several boards (`ports`), identical ones included;
 * - `readable`/`writable` are null until `open()`; `open()` on an open port is InvalidStateError
 *   (`leftOpen`: a port an earlier teardown left open, until close()), on a busy or unplugged one
 *   NetworkError; `close()` rejects while a stream is locked;
 * - opening resets the board (DTR): the banner comes a little after `open()`; `setSignals` with
 *   DTR going from off to on resets it too (the Mega's reset capacitor), and with the fake's
 *   bootloader model (`firmware.bootloaderWaitMs`) a byte in the bootloader's wait keeps it there;
 * - replies arrive split across reads (random chunks of 1..maxChunk bytes);
 * - the firmware's 128-byte receive buffer drops bytes on overflow;
 * - unplug errors both streams and fires `disconnect`; replug is a new SerialPort with the same
 *   getInfo() and fires `connect`.
 *
 * The test controls and inspects it through `window.__serialMock` (see MockControl).
 */
import type { Page } from '@playwright/test';
import { createFakeFirmware, type FakeFirmwareOptions } from '../../test-support/link/fake-firmware';

/** One board on the desk: its USB ids and its firmware (default an Arduino Mega with Arm3R). */
export interface MockBoard {
  readonly info?: { usbVendorId: number; usbProductId: number };
  readonly firmware?: FakeFirmwareOptions;
  /** Granted at load (default: the `granted` option). */
  readonly granted?: boolean;
}

export interface MockSerialOptions {
  /** A port is already granted at load (getPorts() returns it). */
  readonly granted?: boolean;
  /** Several boards (default one, from `firmware`); the chooser returns the first not yet granted. */
  readonly boards?: readonly MockBoard[];
  /** The first board's port is open already, left so by a teardown that failed (InvalidStateError). */
  readonly leftOpen?: boolean;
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
  /** Each open(): options, time (ms since page start) and which board (index in `boards`). */
  opens: { baudRate: number; bufferSize: number; at: number; board: number }[];
  /** open() calls refused because the port was open already. */
  invalidState: number;
  closes: number;
  /** Each setSignals(), with the board and the time. */
  signals: { board: number; dtr?: boolean; rts?: boolean; at: number }[];
  /** The filters of each requestPort() (null: none). */
  filters: (number[] | null)[];
  /** Bytes each board's bootloader received (see FakeFirmwareOptions.bootloaderWaitMs). */
  bootloaderBytes: number[];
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
    invalidState: 0,
    closes: 0,
    signals: [],
    filters: [],
    bootloaderBytes: [],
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

  const boards: MockBoard[] = opts.boards?.length ? [...opts.boards] : [{ firmware: opts.firmware ?? {} }];

  class MockPort extends EventTarget {
    readable: ReadableStream<Uint8Array> | null = null;
    writable: WritableStream<Uint8Array> | null = null;
    plugged = true;
    fw: ReturnType<typeof createFakeFirmware> | null = null;
    /** Open, as far as open() is concerned (a port left open has no streams of ours). */
    isOpen = false;
    private dtr = false;
    private timer: ReturnType<typeof setInterval> | null = null;
    private ctrl: ReadableStreamDefaultController<Uint8Array> | null = null;
    private unanswered: number[] = [];
    private partial = 0;

    constructor(readonly board: number) {
      super();
    }

    getInfo() {
      return { ...(boards[this.board]!.info ?? INFO) };
    }

    async setSignals(s: { dataTerminalReady?: boolean; requestToSend?: boolean }) {
      if (!this.isOpen) throw new DOMException('The port is closed.', 'InvalidStateError');
      log.signals.push({
        board: this.board,
        ...(s.dataTerminalReady !== undefined ? { dtr: s.dataTerminalReady } : {}),
        ...(s.requestToSend !== undefined ? { rts: s.requestToSend } : {}),
        at: performance.now(),
      });
      if (s.dataTerminalReady === undefined) return;
      if (s.dataTerminalReady && !this.dtr) this.fw?.reset(performance.now());
      this.dtr = s.dataTerminalReady;
    }

    async open(o: { baudRate: number; bufferSize?: number }) {
      if (!o || !o.baudRate)
        throw new TypeError(
          "Failed to execute 'open' on 'SerialPort': required member baudRate is undefined.",
        );
      if (this.isOpen || this.readable || this.writable) {
        log.invalidState++;
        throw new DOMException('The port is already open.', 'InvalidStateError');
      }
      if (!this.plugged || busy) throw new DOMException('Failed to open serial port.', 'NetworkError');
      this.isOpen = true;
      this.dtr = true;
      const t0 = performance.now();
      log.opens.push({ baudRate: o.baudRate, bufferSize: o.bufferSize ?? 255, at: t0, board: this.board });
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
        boards[this.board]!.firmware ?? {},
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
      if (!this.isOpen) throw new DOMException('The port is already closed.', 'InvalidStateError');
      log.closes++;
      this.stop();
    }

    stop() {
      this.isOpen = false;
      this.dtr = false;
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
      this.isOpen = false;
      fire('disconnect', this);
    }
  }

  const ports = boards.map((_, i) => new MockPort(i));
  ports.forEach((p, i) => {
    if (boards[i]!.granted ?? opts.granted) granted.push(p);
  });
  if (opts.leftOpen) ports[0]!.isOpen = true;
  /** The board the tests act on (unplug, replug, reset, the log's firmware): the one opened last. */
  const latest = () => ports[log.opens.at(-1)?.board ?? 0]!;

  const api = Object.assign(serial, {
    async requestPort(o?: { filters?: { usbVendorId?: number }[] }) {
      log.requestPortCalls++;
      log.filters.push(o?.filters ? o.filters.map((f) => f.usbVendorId ?? -1) : null);
      const ua = (navigator as Navigator & { userActivation?: { isActive: boolean } }).userActivation;
      if (ua && !ua.isActive)
        throw new DOMException(
          'Failed to execute requestPort on Serial: Must be handling a user gesture to show a permission request.',
          'SecurityError',
        );
      if (opts.cancelChooser) throw new DOMException('No port selected by the user.', 'NotFoundError');
      const pick = ports.find((p) => p.plugged && !granted.includes(p)) ?? ports.find((p) => p.plugged);
      if (!pick) throw new DOMException('No port selected by the user.', 'NotFoundError');
      if (!granted.includes(pick)) granted.push(pick);
      return pick;
    },
    async getPorts() {
      return granted.filter((p) => p.plugged);
    },
  });
  Object.defineProperty(Navigator.prototype, 'serial', { configurable: true, get: () => api });

  const control = {
    log(): MockLog {
      const fw = latest().fw;
      return {
        ...log,
        bootloaderBytes: ports.map((p) => (p.fw ? p.fw.stats.bootloaderBytes : 0)),
        opens: log.opens.slice(),
        signals: log.signals.slice(),
        filters: log.filters.slice(),
        dropped: fw ? fw.stats.dropped : 0,
        setpoints: fw ? fw.stats.setpoints.map((s) => s.slice()) : [],
        received: fw ? fw.stats.received.slice() : [],
        state: fw ? fw.state().state : '',
      };
    },
    unplug() {
      latest().unplug();
    },
    /** Move the board's arm by hand (its servos off): the pots read these joint angles, 0.01 deg. */
    moveByHand(f: number[]): boolean {
      return latest().fw?.moveByHand(f) ?? false;
    },
    replug() {
      const old = latest();
      const back = new MockPort(old.board);
      ports[old.board] = back;
      if (granted.includes(old)) granted.push(back);
      fire('connect', back);
    },
    reset() {
      latest().fw?.reset(performance.now());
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
  moveByHand(f: number[]): boolean;
};

/** Reads the mock's log in the page. */
export function mockLog(page: Page): Promise<MockLog> {
  return page.evaluate(() => (window as unknown as { __serialMock: MockControl }).__serialMock.log());
}

export function mockDo(page: Page, what: 'unplug' | 'replug' | 'reset'): Promise<void> {
  return page.evaluate((w) => (window as unknown as { __serialMock: MockControl }).__serialMock[w](), what);
}

/** Moves the arm by hand (servos off) so its pots read `f` (joint angles, 0.01 deg); false if held. */
export function mockMoveByHand(page: Page, f: readonly number[]): Promise<boolean> {
  return page.evaluate(
    (to) => (window as unknown as { __serialMock: MockControl }).__serialMock.moveByHand(to),
    [...f],
  );
}

/** The lines the page wrote (real-time bytes removed). */
export function writtenLines(log: MockLog): string[] {
  return log.written
    .split('\n')
    .map((l) => l.replace(/^[?!~^]+/, ''))
    .filter(Boolean);
}
