/**
 * A mock of `navigator.serial` for the page, injected before any page script with
 * page.addInitScript. It behaves as Chrome's Web Serial does where the page could get it wrong
 * (field notes, section 4), with the real Arm3R firmware at the other end of each cable: the
 * shipped image after the Mega's real bootloader on a simulated Mega in a Web Worker, which the
 * e2e build's hooks hand it (web/test-hooks/serial-board.ts), so the page talks to the firmware
 * itself.
 *
 * - `requestPort()` needs a user gesture (SecurityError otherwise) and records its filters;
 *   `getPorts()` lists granted ports; several boards (`boards`), identical ones included;
 * - `readable`/`writable` are null until `open()`; `open()` on an open port is InvalidStateError
 *   (`leftOpen`: a port an earlier teardown left open, until close()), on a busy or unplugged one
 *   NetworkError; `close()` rejects while a stream is locked;
 * - opening resets the board (DTR), and so does `setSignals` with DTR going from off to on (the
 *   Mega's reset capacitor): its bootloader waits 0.83 s (a byte in that time keeps it there for
 *   5 s), then the firmware starts and sends its banner;
 * - replies arrive split across reads (random chunks of 1..maxChunk bytes);
 * - what overflows the firmware's 128-byte receive ring is lost, as on the board (the firmware's
 *   own behaviour: the mock passes every byte on at once, and the simulated UART at 115200 baud);
 * - unplug errors both streams and fires `disconnect`; replug is a new SerialPort with the same
 *   getInfo() and fires `connect`.
 *
 * An empty board is real too (`program: 'none'`: only the bootloader). What the real firmware
 * cannot be is scripted here, and named so: a board whose banner claims another version or
 * protocol (`claims`: the real firmware, its banner and $I rewritten on the way), another chip
 * (`signature`: the real bootloader, the signature in its answers rewritten on the way), and
 * another sketch (`scripted`: no simulated board at all).
 *
 * The test controls and inspects it through `window.__serialMock` (see MockControl).
 */
import type { Page } from '@playwright/test';
import { crc16 } from '../../src/protocol';
import type { SerialBoards, SimulatedBoard } from '../../web/test-hooks/serial-board';

/** One board on the desk: its USB ids and what it runs (default an Arduino Mega with Arm3R). */
export interface MockBoard {
  readonly info?: { usbVendorId: number; usbProductId: number };
  /** Granted at load (default: the `granted` option). */
  readonly granted?: boolean;
  /**
   * The real firmware, but its banner (and $I's copy of it) say this version and protocol: how
   * the page meets a board with an older or newer Arm3R.
   */
  readonly claims?: { readonly version: string; readonly protocol?: number };
  /** A board with only its bootloader (the real one; its application erased): an empty board. */
  readonly program?: 'none';
  /** False: a board without the bootloader (programmed over ISP): a reset starts its program at once. */
  readonly bootloader?: false;
  /** Scripted, no simulated board: another sketch (prints "Hello from my sketch" every 500 ms). */
  readonly scripted?: 'another-sketch';
  /**
   * Another chip (scripted: the simulated one is an ATmega2560): its bootloader answers the
   * STK500v2 signature reads with these three bytes, as a board with another AVR would. The mock
   * rewrites the signature byte of each READ_SIGNATURE answer on its way to the page (and the
   * message's checksum with it); everything else is the real bootloader's.
   */
  readonly signature?: readonly [number, number, number];
}

export interface MockSerialOptions {
  /** A port is already granted at load (getPorts() returns it). */
  readonly granted?: boolean;
  /** Several boards (default one: `board`); the chooser returns the first not yet granted. */
  readonly boards?: readonly MockBoard[];
  /** The board when there is one (default: Arm3R's real firmware). */
  readonly board?: MockBoard;
  /** The first board's port is open already, left so by a teardown that failed (InvalidStateError). */
  readonly leftOpen?: boolean;
  /** The user cancels the chooser (NotFoundError). */
  readonly cancelChooser?: boolean;
  /** open() fails as when another tab or program holds the port. */
  readonly busy?: boolean;
  /** Largest chunk per read (default 9). */
  readonly maxChunk?: number;
}

/** What the test reads back (window.__serialMock.log()). Times are ms since page start. */
export interface MockLog {
  /** Every byte the page wrote, as text. */
  written: string;
  /** When each write() came (one per chunk the page wrote). */
  writeAt: number[];
  /** Each open(): options, time and which board (index in `boards`). */
  opens: { baudRate: number; bufferSize: number; at: number; board: number }[];
  /** open() calls refused because the port was open already. */
  invalidState: number;
  closes: number;
  /** Each setSignals(), with the board and the time. */
  signals: { board: number; dtr?: boolean; rts?: boolean; at: number }[];
  /** The filters of each requestPort() (null: none). */
  filters: (number[] | null)[];
  /** When a banner was passed to the page, per banner. */
  bannerAt: number[];
  /** When the first byte was written after each open. */
  firstWriteAt: number[];
  requestPortCalls: number;
  /** Largest sum of unanswered line bytes (lines written minus replies read). */
  maxUnanswered: number;
  /** Every line the boards sent (their CRC removed), in order. */
  received: string[];
  /** The state in the last status report ('' before the first). */
  state: string;
}

export async function installMockSerial(page: Page, options: MockSerialOptions = {}): Promise<void> {
  const content = `(${mockMain.toString()})(${crc16.toString()}, ${JSON.stringify(options)});`;
  await page.addInitScript({ content });
}

/** Runs in the page. Self-contained: it may use only its arguments and browser globals. */
function mockMain(crc: typeof crc16, opts: MockSerialOptions): void {
  const INFO = { usbVendorId: 0x2341, usbProductId: 0x0042 };
  const maxChunk = opts.maxChunk ?? 9;
  const log: MockLog = {
    written: '',
    writeAt: [],
    opens: [],
    invalidState: 0,
    closes: 0,
    signals: [],
    filters: [],
    bannerAt: [],
    firstWriteAt: [],
    requestPortCalls: 0,
    maxUnanswered: 0,
    received: [],
    state: '',
  };
  let busy = !!opts.busy;
  const granted: MockPort[] = [];
  const serial = new EventTarget();
  // The boards arrive when the page's e2e hooks install (after this script, before any click).
  let hooks: SerialBoards | null = null;
  const hookWaiters: ((b: SerialBoards) => void)[] = [];
  const theHooks = (): Promise<SerialBoards> =>
    hooks ? Promise.resolve(hooks) : new Promise((resolve) => hookWaiters.push(resolve));

  const fire = (type: string, port: MockPort) => {
    const ev = new Event(type);
    Object.defineProperty(ev, 'target', { value: port });
    port.dispatchEvent(new Event(type));
    serial.dispatchEvent(ev);
  };

  const boards: MockBoard[] = opts.boards?.length ? [...opts.boards] : [opts.board ?? {}];

  /** A line as the board sends it, with the version `claims` says (its CRC made again). */
  const claimed = (line: string, c: NonNullable<MockBoard['claims']>): string => {
    const m = /^(\[INFO:)?Arm3R \S+ proto:\d+(.*?)(\*[0-9A-F]{4})?(\r?)$/.exec(line);
    if (!m) return line;
    const text = `${m[1] ?? ''}Arm3R ${c.version} proto:${c.protocol ?? 1}${m[2]}`;
    return m[3] ? `${text}*${crc(text).toString(16).toUpperCase().padStart(4, '0')}${m[4]}` : text + m[4];
  };

  /** A byte's place in an STK500v2 message: its index in the body (-1 in the header, `size` the checksum). */
  interface StkPlace {
    readonly at: number;
    /** The body's first byte (the command; -1 before it). */
    readonly cmd: number;
    readonly size: number;
  }
  const READ_SIGNATURE = 0x1b;
  /**
   * Follows one direction's STK500v2 messages byte by byte, as src/flash/frame.ts frames them
   * (1B, sequence, size high and low, 0E, body, XOR checksum): where each byte falls. Between
   * messages every byte is outside one until a start byte.
   */
  const stkReader = () => {
    let i = -1; // the byte's index from the start byte; -1 between messages
    let size = 0;
    let cmd = -1;
    return (b: number): StkPlace | null => {
      if (i < 0) {
        if (b !== 0x1b) return null;
        i = 0;
        cmd = -1;
        return { at: -1, cmd, size: 0 };
      }
      i++;
      if (i === 2) size = b << 8;
      if (i === 3) size |= b;
      if ((i === 3 && (size < 1 || size > 285)) || (i === 4 && b !== 0x0e)) i = -1;
      if (i < 5) return { at: -1, cmd, size };
      const at = i - 5;
      if (at === 0) cmd = b;
      if (at === size) i = -1;
      return { at, cmd, size };
    };
  };

  /** A scripted board's cable (no simulated board): another sketch's lines. */
  const scriptedCable = () => {
    let listener: ((b: Uint8Array) => void) | null = null;
    const timer = setInterval(() => listener?.(new TextEncoder().encode('Hello from my sketch\r\n')), 500);
    return {
      write: async () => undefined,
      onData: (l: (b: Uint8Array) => void) => {
        listener = l;
        return () => (listener = null);
      },
      onClose: () => () => undefined,
      close: async () => clearInterval(timer),
    };
  };

  class MockPort extends EventTarget {
    readable: ReadableStream<Uint8Array> | null = null;
    writable: WritableStream<Uint8Array> | null = null;
    plugged = true;
    /** Open, as far as open() is concerned (a port left open has no streams of ours). */
    isOpen = false;
    private dtr = false;
    private sim: SimulatedBoard | null = null;
    private cable: { close(): Promise<void> } | null = null;
    private ctrl: ReadableStreamDefaultController<Uint8Array> | null = null;
    private unanswered: number[] = [];
    private partial = 0;
    private line = '';
    /** STK500v2 messages each way, for `signature`: which byte the page asked for, and the answer. */
    private toBoardStk = stkReader();
    private toPageStk = stkReader();
    private sigIndex = 0;
    private sigChange = 0;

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
      if (s.dataTerminalReady && !this.dtr) this.sim?.dtrAsserted();
      this.dtr = s.dataTerminalReady;
    }

    /** The page asks the bootloader for signature byte `sigIndex` (READ_SIGNATURE: 1B 04 30 00 index 00). */
    private fromPage(b: number): void {
      const p = this.toBoardStk(b);
      if (p && p.cmd === READ_SIGNATURE && p.size === 6 && p.at === 4) this.sigIndex = b;
    }

    /**
     * The bootloader's answers as another chip's (`signature`): a READ_SIGNATURE answer is 1B 00
     * sig 00; its signature byte is replaced by the one asked for (as the bootloader does, byte 2
     * for any index above 1) and the checksum, an XOR of every byte, changed by as much.
     */
    private asChip(bytes: Uint8Array, sig: readonly number[]): Uint8Array {
      const out = Uint8Array.from(bytes);
      out.forEach((b, k) => {
        const p = this.toPageStk(b);
        if (!p || p.cmd !== READ_SIGNATURE || p.size !== 4) return;
        if (p.at === 2) {
          const says = sig[Math.min(this.sigIndex, 2)]!;
          this.sigChange = b ^ says;
          out[k] = says;
        } else if (p.at === 4) {
          out[k] = b ^ this.sigChange;
        }
      });
      return out;
    }

    /** Bytes from the board: logged line by line, passed on in random chunks. */
    private fromBoard(bytes: Uint8Array, claims: MockBoard['claims']): void {
      const out: number[] = claims ? [] : Array.from(bytes);
      for (const b of bytes) {
        if (b !== 10) {
          this.line += String.fromCharCode(b);
          continue;
        }
        const line = claims ? claimed(this.line, claims) : this.line;
        this.line = '';
        if (claims) for (const ch of line + '\n') out.push(ch.charCodeAt(0));
        const text = line.replace(/\*[0-9A-F]{4}\r?$/, '').replace(/\r$/, '');
        log.received.push(text);
        if (text.startsWith('Arm3R ')) log.bannerAt.push(performance.now());
        if (/^(ok|error:)/.test(text)) this.unanswered.shift();
        const st = /^<(\w+)\|/.exec(text);
        if (st) log.state = st[1]!;
      }
      let i = 0;
      while (i < out.length && this.ctrl) {
        const n = 1 + Math.floor(Math.random() * maxChunk);
        this.ctrl.enqueue(Uint8Array.from(out.slice(i, i + n)));
        i += n;
      }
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
      log.opens.push({
        baudRate: o.baudRate,
        bufferSize: o.bufferSize ?? 255,
        at: performance.now(),
        board: this.board,
      });
      const desk = boards[this.board]!;
      const h = await theHooks();
      let t: Awaited<ReturnType<SimulatedBoard['open']>>;
      if (desk.scripted) {
        this.sim = null;
        t = scriptedCable();
        h.scriptedOpened();
      } else {
        this.sim = h.board(this.board, {
          ...(desk.program ? { program: desk.program } : {}),
          ...(desk.bootloader === false ? { bootloader: false } : {}),
        });
        t = await this.sim.open();
      }
      this.cable = t;
      this.unanswered = [];
      this.partial = 0;
      this.line = '';
      this.toBoardStk = stkReader();
      this.toPageStk = stkReader();
      let firstWrite = true;
      this.readable = new ReadableStream<Uint8Array>({
        start: (c) => {
          this.ctrl = c;
        },
        cancel: () => {
          this.ctrl = null;
        },
      });
      t.onData((bytes) => {
        if (this.cable !== t) return;
        this.fromBoard(desk.signature ? this.asChip(bytes, desk.signature) : bytes, desk.claims);
      });
      this.writable = new WritableStream<Uint8Array>({
        write: async (chunk) => {
          if (!this.plugged) throw new DOMException('The device has been lost.', 'NetworkError');
          log.writeAt.push(performance.now());
          if (firstWrite) {
            firstWrite = false;
            log.firstWriteAt.push(performance.now());
          }
          let atStart = this.partial === 0;
          for (const b of chunk) {
            log.written += String.fromCharCode(b);
            if (desk.signature) this.fromPage(b);
            // Count line bytes the way the host must (real-time bytes at a line start excluded).
            if (atStart && (b === 0x3f || b === 0x21 || b === 0x7e || b === 0x5e || b === 0x18)) continue;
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
          await t.write(chunk);
        },
      });
    }

    async close() {
      if (this.readable?.locked || this.writable?.locked)
        throw new TypeError("Failed to execute 'close' on 'SerialPort': Cannot cancel a locked stream");
      if (!this.isOpen) throw new DOMException('The port is already closed.', 'InvalidStateError');
      log.closes++;
      this.stop();
    }

    /** The cable's end at the board: the board runs on, its port closed (its watchdog will hold). */
    private letGo(): void {
      void this.cable?.close();
      this.cable = null;
      this.readable = null;
      this.writable = null;
      this.ctrl = null;
      this.isOpen = false;
      this.dtr = false;
    }

    stop() {
      this.letGo();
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
      this.letGo();
      fire('disconnect', this);
    }

    pressReset() {
      this.sim?.pressReset();
    }

    moveByHand(f: number[]): Promise<boolean> {
      return this.sim ? this.sim.moveByHand(f) : Promise.resolve(false);
    }
  }

  const ports = boards.map((_, i) => new MockPort(i));
  ports.forEach((p, i) => {
    if (boards[i]!.granted ?? opts.granted) granted.push(p);
  });
  if (opts.leftOpen) ports[0]!.isOpen = true;
  /** The board the tests act on (unplug, replug, reset): the one opened last. */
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
      return {
        ...log,
        writeAt: log.writeAt.slice(),
        opens: log.opens.slice(),
        signals: log.signals.slice(),
        filters: log.filters.slice(),
        bannerAt: log.bannerAt.slice(),
        firstWriteAt: log.firstWriteAt.slice(),
        received: log.received.slice(),
      };
    },
    unplug() {
      latest().unplug();
    },
    /** Move the board's arm by hand (its servos off): the pots read these joint angles, 0.01 deg. */
    moveByHand(f: number[]): Promise<boolean> {
      return latest().moveByHand(f);
    },
    replug() {
      const old = latest();
      const back = new MockPort(old.board);
      ports[old.board] = back;
      if (granted.includes(old)) granted.push(back);
      fire('connect', back);
    },
    reset() {
      latest().pressReset();
    },
    setBusy(b: boolean) {
      busy = b;
    },
    attachBoards(b: SerialBoards) {
      hooks = b;
      for (const w of hookWaiters.splice(0)) w(b);
    },
  };
  (window as unknown as { __serialMock: typeof control }).__serialMock = control;
}

export type MockControl = {
  log(): MockLog;
  attachBoards(boards: SerialBoards): void;
  unplug(): void;
  replug(): void;
  reset(): void;
  setBusy(b: boolean): void;
  moveByHand(f: number[]): Promise<boolean>;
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
  return (
    log.written
      .split('\n')
      // eslint-disable-next-line no-control-regex -- the cancel byte, 0x18
      .map((l) => l.replace(/^[?!~^\x18]+/, ''))
      .filter(Boolean)
  );
}
