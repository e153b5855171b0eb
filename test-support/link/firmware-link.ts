/**
 * A ByteTransport wired to the real Arm3R firmware (the ATmega2560 build of firmware/, run in
 * avr8js on the board desk, src/virtual-arduino/desk.ts), for the Node tests of src/link. Time is
 * the board's: `clock` and `now()` read its simulated clock, and `run(ms)` steps the CPU 1 ms at a
 * time, delivering the bytes and firing the host's due timers in between, so a test is the same
 * on a quiet machine and a busy one.
 *
 * Like a real cable it carries only bytes: the board's replies reach the host in chunks of
 * `chunk` bytes (split replies), hooks damage or drop them on the way (per write to the board,
 * per line to the host), `unplug()` pulls the cable and `reset()` presses the board's reset
 * button. What the board heard and said is kept on its side of the hooks (`board`), so a test
 * checks what the firmware itself took, not what the host thinks it sent.
 */
import { TransportEvents, type ByteTransport } from '../../src/link/transport';
import type { DrivenClock } from '../../src/driven-clock';
import { BoardDesk } from '../../src/virtual-arduino/desk';
import type { ArmRig, RigOptions } from '../../src/virtual-arduino/rig';
import { bootloaderHex } from '../flash/flash-bench';

export interface FirmwareLinkOptions {
  /** Largest chunk the host receives at once (default 7: replies arrive split). */
  readonly chunk?: number;
  /** Rewrites host -> board bytes (damage on the wire); return the bytes to deliver. */
  readonly toBoard?: (bytes: Uint8Array, writeIndex: number) => Uint8Array;
  /** Rewrites board -> host lines (each with its '\n'; damage on the wire), with the line's index. */
  readonly toHost?: (line: Uint8Array, lineIndex: number) => Uint8Array;
  /** The board's bytes reach the host only from this board time (ms) on: a late banner. */
  readonly holdUntilMs?: number;
  /**
   * The host has not opened the port yet: what the board sends is lost until `openPort()` (as a
   * closed serial port's is). Default false: the port is open from power-on.
   */
  readonly portClosed?: boolean;
  /** The Mega's real bootloader before the firmware: every reset then waits in it first. */
  readonly bootloader?: boolean;
  readonly rig?: RigOptions;
}

/** A status report as the board sent it. */
export interface BoardStatus {
  readonly state: string;
  /** Commanded angles, 0.01 deg. */
  readonly c: number[];
  /** Setpoints in its queue (32 less the free slots it reports). */
  readonly queued: number;
  /** The line number it expects next. */
  readonly next: number;
}

/** The board's side of the cable. */
export interface BoardSide {
  readonly rig: ArmRig;
  /** The lines it received (after toBoard), real-time bytes removed, in order. */
  heard(): string[];
  /** Every line it sent (before toHost), its CRC removed, in order. */
  said(): string[];
  /** Its replies' `ok N<n>`s mapped back to the lines heard: each numbered line it accepted, once, in order. */
  accepted(): string[];
  /** The setpoints (S lines) it accepted, as [a1, a2, a3, pen] (0.01 deg). */
  setpoints(): number[][];
  /** The board times (ms) at which it sent its banner: each start of the firmware. */
  starts(): number[];
  /** The board times (ms) of the host's writes it heard, one per write. */
  heardAt(): number[];
  /** Its state now: asks it with '?' on its own (the reply is not passed to the host). */
  status(): Promise<BoardStatus>;
  /** The last status report it sent (to the host's polls or to status()), or null. */
  lastStatus(): BoardStatus | null;
}

export interface FirmwareLink {
  readonly transport: ByteTransport;
  readonly board: BoardSide;
  /** The board's clock, for the host's session. */
  readonly clock: DrivenClock;
  /** The board's time, ms. */
  now(): number;
  /**
   * Runs the board for `ms` (or until `until()`), 1 ms at a time, the host's work (its promises
   * and due timers) done between steps; `each()` is called after every step.
   */
  run(ms: number, opts?: { until?: () => boolean; each?: () => void }): Promise<void>;
  /** Runs until `p` settles (at most `maxMs`, else throws) and returns its value. */
  settle<T>(p: Promise<T>, maxMs?: number): Promise<T>;
  /** Everything the host wrote, as text. */
  written(): string;
  /** The lines the host wrote (real-time bytes, the cancel 0x18 too, dropped), split at line ends. */
  writtenLines(): string[];
  unplug(reason?: string): void;
  /** The host opens the port (see portClosed); the board's bytes reach it from now on. */
  openPort(): void;
  /** From now on the board's bytes reach the host only from board time `ms` on (a slow start). */
  holdUntil(ms: number): void;
  /** The reset button (or a brown-out): the firmware starts again, the cable stays. */
  reset(): void;
}

/** The host-written text's lines, real-time bytes (? ! ~ ^ and the cancel 0x18) removed. */
export function linesOf(text: string): string[] {
  return (
    text
      // eslint-disable-next-line no-control-regex -- the cancel byte, 0x18
      .replace(/(^|\n)[?!~^\x18]+/g, '$1')
      .split('\n')
      // eslint-disable-next-line no-control-regex -- the cancel byte, 0x18
      .map((l) => l.replace(/^[?!~^\x18]+/, ''))
      .filter(Boolean)
  );
}

const STATUS = /^<(\w+)\|C:(-?\d+),(-?\d+),(-?\d+)\|.*\|Q:(\d+)\|.*\|N:(\d+)\|/;

export function firmwareLink(hex: string, options: FirmwareLinkOptions = {}): FirmwareLink {
  // The desk's board, clock and step loop; the cable is this file's own (deliver below): it
  // reads the board's UART itself, so the port is open from power-on and hooks see every line.
  const desk = new BoardDesk(hex, {
    ...(options.bootloader ? { bootloader: bootloaderHex() } : {}),
    ...(options.rig ? { rig: options.rig } : {}),
    deliver: () => deliver(),
  });
  const rig = desk.board.rig;
  const vm = rig.vm;
  const now = () => desk.now();
  const clock = desk.clock;
  const events = new TransportEvents();
  const chunk = options.chunk ?? 7;
  let open = true;
  let portOpen = !options.portClosed;
  let out = '';
  let writes = 0;
  let lineIndex = 0;
  let toHost: number[] = [];
  let line: number[] = [];
  let heardText = '';
  const said: string[] = [];
  const okNs: number[] = [];
  let swallow: ((s: BoardStatus) => void)[] = [];
  let last: BoardStatus | null = null;
  let holdUntil = options.holdUntilMs ?? 0;
  const starts: number[] = [];
  const heardAt: number[] = [];

  const onLine = (bytes: number[]) => {
    const text = String.fromCharCode(...bytes)
      .replace(/\r?\n$/, '')
      .replace(/\*[0-9A-F]{4}$/, '');
    said.push(text);
    if (text.startsWith('Arm3R ')) starts.push(now());
    const ok = /^ok N(\d+)/.exec(text);
    if (ok) okNs.push(Number(ok[1]));
    const st = STATUS.exec(text);
    if (st) {
      last = {
        state: st[1]!,
        c: [+st[2]!, +st[3]!, +st[4]!],
        queued: 32 - Number(st[5]),
        next: Number(st[6]),
      };
      if (swallow.length) return swallow.shift()!(last);
    }
    const raw = Uint8Array.from(bytes);
    const b = options.toHost ? options.toHost(raw, lineIndex++) : raw;
    for (const x of b) toHost.push(x);
  };
  vm.serial.onByte((b) => {
    line.push(b);
    if (b === 10) {
      const l = line;
      line = [];
      onLine(l);
    }
  });

  const deliver = () => {
    if (!portOpen) toHost = [];
    if (!open || !toHost.length || now() < holdUntil) return;
    const all = toHost;
    toHost = [];
    for (let i = 0; i < all.length; i += chunk) events.emitData(Uint8Array.from(all.slice(i, i + chunk)));
  };

  const run: FirmwareLink['run'] = (ms, opts = {}) => desk.run(ms, opts);

  const transport: ByteTransport = {
    async write(bytes) {
      if (!open) throw new Error('the port is closed');
      for (const b of bytes) out += String.fromCharCode(b);
      const d = options.toBoard ? options.toBoard(bytes, writes++) : bytes;
      for (const b of d) heardText += String.fromCharCode(b);
      heardAt.push(now());
      vm.serial.write(d);
    },
    onData: (l) => events.onData(l),
    onClose: (l) => events.onClose(l),
    async close() {
      open = false;
      events.emitClose(null);
    },
  };

  const heard = () => linesOf(heardText);
  const accepted = () => {
    const byN = new Map<number, string>();
    for (const l of heard()) {
      const m = /^N(\d+) (.*)\*[0-9A-F]{4}$/.exec(l);
      if (m) byN.set(Number(m[1]), m[2]!);
    }
    const seen = new Set<number>();
    const got: string[] = [];
    for (const n of okNs) {
      if (seen.has(n)) continue;
      seen.add(n);
      got.push(byN.get(n) ?? `N${n} (not heard)`);
    }
    return got;
  };

  return {
    transport,
    clock,
    now,
    run,
    settle: (p, maxMs = 30_000) => desk.settle(p, maxMs),
    board: {
      rig,
      heard,
      said: () => said.slice(),
      accepted,
      setpoints: () =>
        accepted()
          .filter((l) => l.startsWith('S '))
          .map((l) => l.split(' ').slice(1, 5).map(Number)),
      lastStatus: () => last,
      starts: () => starts.slice(),
      heardAt: () => heardAt.slice(),
      async status() {
        let got: BoardStatus | null = null;
        swallow.push((s) => (got = s));
        vm.serial.write('?');
        await run(200, { until: () => got !== null });
        if (!got) {
          swallow = [];
          throw new Error('the board did not answer ? within 200 ms');
        }
        return got;
      },
    },
    written: () => out,
    writtenLines: () => linesOf(out),
    unplug(reason = 'the USB cable was unplugged') {
      open = false;
      events.emitClose(reason);
    },
    openPort() {
      portOpen = true;
    },
    holdUntil(ms) {
      holdUntil = ms;
    },
    reset() {
      vm.reset('external');
      line = [];
    },
  };
}
