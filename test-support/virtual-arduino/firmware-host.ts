/**
 * A minimal host for the Arm3R protocol (docs/protocol.md), speaking to a VirtualMega: for the
 * firmware-in-the-loop tests and the figures in bench/. It frames lines (`N<n> <cmd>*<crc>`,
 * CRC-16/CCITT-FALSE), checks the CRC on every reply, and keeps the unanswered bytes within the
 * firmware's 128-byte receive buffer (protocol section 6). It is not the page's codec (that is
 * src/protocol, shared with the firmware by test vectors); it is small on purpose, so a test's
 * expectations read straight from the protocol document.
 */
import type { VirtualMega } from '../../src/virtual-arduino/virtual-mega';

/** CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final XOR. "123456789" -> 0x29B1. */
export function crc16(text: string): number {
  let crc = 0xffff;
  for (let i = 0; i < text.length; i++) {
    crc ^= (text.charCodeAt(i) & 0xff) << 8;
    for (let b = 0; b < 8; b++) crc = crc & 0x8000 ? ((crc << 1) ^ 0x1021) & 0xffff : (crc << 1) & 0xffff;
  }
  return crc;
}

const hex4 = (n: number) => n.toString(16).toUpperCase().padStart(4, '0');

/** `N<n> <cmd>*<crc>` (or `<cmd>*<crc>` without a number), without the line end. */
export function frameLine(cmd: string, n: number | null): string {
  const body = n === null ? cmd : `N${n} ${cmd}`;
  return `${body}*${hex4(crc16(body))}`;
}

export interface Reply {
  /** The line without its `*<crc>` suffix. */
  readonly text: string;
  /** Whether the suffix was present and right. */
  readonly crcOk: boolean;
  /** CPU cycle at which its last byte reached the host. */
  readonly cycle: number;
}

/** Splits `text*CRC` and checks it. */
export function parseReply(line: string, cycle: number): Reply {
  const star = line.lastIndexOf('*');
  if (star < 0 || line.length - star !== 5) return { text: line, crcOk: false, cycle };
  const text = line.slice(0, star);
  return { text, crcOk: line.slice(star + 1) === hex4(crc16(text)), cycle };
}

export interface Status {
  readonly state: string;
  readonly commanded: number[];
  readonly feedback: number[];
  readonly pen: number;
  readonly queueFree: number;
  readonly rxFree: number;
  readonly next: number;
  readonly enabled: number;
  readonly alarm: number;
}

/** Parses `<State|C:a,b,c|F:..|P:p|Q:q|R:r|N:n|E:e|A:a>`; null if it is not a status report. */
export function parseStatus(text: string): Status | null {
  const m = /^<(\w+)\|(.*)>$/.exec(text);
  if (!m) return null;
  const f = new Map(
    m[2]!.split('|').map((kv) => [kv.slice(0, kv.indexOf(':')), kv.slice(kv.indexOf(':') + 1)]),
  );
  const nums = (k: string) => (f.get(k) ?? '').split(',').map(Number);
  const num = (k: string) => Number(f.get(k));
  return {
    state: m[1]!,
    commanded: nums('C'),
    feedback: nums('F'),
    pen: num('P'),
    queueFree: num('Q'),
    rxFree: num('R'),
    next: num('N'),
    enabled: num('E'),
    alarm: num('A'),
  };
}

/** Protocol section 6: the unanswered bytes the host may have outstanding. */
export const RX_BUFFER_BYTES = 128;

interface Pending {
  readonly n: number | null;
  readonly bytes: number;
  readonly sentCycle: number;
  resolve?: (r: Reply) => void;
}

export class FirmwareHost {
  /** Every reply received, in order. */
  readonly replies: Reply[] = [];
  /** Replies with a wrong or missing CRC (none expected on a clean link). */
  badCrc = 0;
  private next = 0;
  private readonly inFlight: Pending[] = [];
  private outstandingBytes = 0;
  private readonly listeners: ((r: Reply) => void)[] = [];

  constructor(readonly vm: VirtualMega) {
    vm.serial.onLine((line, cycle) => this.onLine(line, cycle));
  }

  private onLine(line: string, cycle: number): void {
    if (line === '') return;
    const r = parseReply(line, cycle);
    if (!r.crcOk) this.badCrc++;
    this.replies.push(r);
    if (/^(ok|error:)/.test(r.text)) {
      const p = this.inFlight.shift();
      if (p) {
        this.outstandingBytes -= p.bytes;
        p.resolve?.(r);
      }
    }
    for (const l of this.listeners) l(r);
  }

  onReply(fn: (r: Reply) => void): () => void {
    this.listeners.push(fn);
    return () => {
      const i = this.listeners.indexOf(fn);
      if (i >= 0) this.listeners.splice(i, 1);
    };
  }

  /** Bytes of lines sent and not yet answered. */
  get unanswered(): number {
    return this.outstandingBytes;
  }

  get linesInFlight(): number {
    return this.inFlight.length;
  }

  /** The line number the next numbered line gets. */
  get nextNumber(): number {
    return this.next;
  }

  /** Whether a line of `cmd` fits in the receive buffer now. */
  fits(cmd: string, numbered = true): boolean {
    const len = frameLine(cmd, numbered ? this.next : null).length + 1;
    return this.outstandingBytes + len <= RX_BUFFER_BYTES;
  }

  /**
   * Sends one command line (numbered and checksummed unless `numbered` is false), without waiting.
   * The callback gets its `ok`/`error:` reply. Throws if it would overrun the receive buffer.
   */
  send(cmd: string, onReply?: (r: Reply) => void, numbered = true): number | null {
    const n = numbered ? this.next++ : null;
    const line = frameLine(cmd, n) + '\n';
    if (this.outstandingBytes + line.length > RX_BUFFER_BYTES) {
      throw new Error(
        `sending ${JSON.stringify(line)} would put ${this.outstandingBytes + line.length} bytes in flight (max ${RX_BUFFER_BYTES})`,
      );
    }
    this.outstandingBytes += line.length;
    this.inFlight.push({
      n,
      bytes: line.length,
      sentCycle: this.vm.cycles,
      ...(onReply ? { resolve: onReply } : {}),
    });
    this.vm.serial.write(line);
    return n;
  }

  /**
   * Forgets lines in flight and restarts numbering at 0 (after the board reset: their replies
   * will never come). Returns how many lines were in flight.
   */
  resynchronise(): number {
    const n = this.inFlight.length;
    this.inFlight.length = 0;
    this.outstandingBytes = 0;
    this.next = 0;
    return n;
  }

  /** Sends a raw string (a person typing, a real-time byte), outside the line accounting. */
  raw(text: string): void {
    this.vm.serial.write(text);
  }

  /** Sends `cmd` and runs until its reply; returns it with the data lines received before it. */
  command(cmd: string, maxMs = 2000, numbered = true): { reply: Reply; data: Reply[] } {
    const from = this.replies.length;
    let reply: Reply | null = null;
    this.send(cmd, (r) => (reply = r), numbered);
    if (!this.vm.runUntil(() => reply !== null, maxMs)) {
      throw new Error(
        `no reply to ${JSON.stringify(cmd)} within ${maxMs} ms; got ${JSON.stringify(this.replies.slice(from).map((r) => r.text))}`,
      );
    }
    const all = this.replies.slice(from);
    return { reply: reply!, data: all.slice(0, all.indexOf(reply!)) };
  }

  /** `command`, and throws unless the reply is `ok`. */
  ok(cmd: string, maxMs = 2000): Reply {
    const { reply } = this.command(cmd, maxMs);
    if (!reply.text.startsWith('ok')) throw new Error(`${cmd} -> ${reply.text}`);
    return reply;
  }

  /** Sends `?` and runs until the status report arrives. */
  status(maxMs = 200): Status {
    let s: Status | null = null;
    const off = this.onReply((r) => {
      s ??= parseStatus(r.text);
    });
    this.raw('?');
    const got = this.vm.runUntil(() => s !== null, maxMs);
    off();
    if (!got) throw new Error(`no status report within ${maxMs} ms`);
    return s!;
  }

  /** Runs until a reply satisfies `match`; returns it (throws after `maxMs`). */
  waitFor(match: (r: Reply) => boolean, maxMs: number): Reply {
    let hit: Reply | null = this.replies.find(match) ?? null;
    const off = this.onReply((r) => {
      if (!hit && match(r)) hit = r;
    });
    const got = this.vm.runUntil(() => hit !== null, maxMs);
    off();
    if (!got)
      throw new Error(
        `nothing matching within ${maxMs} ms; last replies ${JSON.stringify(this.replies.slice(-5).map((r) => r.text))}`,
      );
    return hit!;
  }

  /**
   * Streams `commands` as fast as flow control allows (protocol section 6: at most 128 unanswered
   * bytes; a motion line that finds the queue full is answered when a slot frees), running the
   * board in steps of `stepUs`. Returns when every line is answered or after `maxMs`.
   */
  stream(commands: readonly string[], maxMs: number, stepUs = 100, onStep?: () => void): StreamResult {
    const vm = this.vm;
    const start = vm.cycles;
    let sent = 0;
    let bytes = 0;
    let ok = 0;
    const errors: string[] = [];
    let lastReply = start;
    const end = start + (maxMs * vm.freqHz) / 1000;
    const step = Math.round((stepUs * vm.freqHz) / 1e6);
    while ((sent < commands.length || this.linesInFlight > 0) && vm.cycles < end) {
      while (sent < commands.length && this.fits(commands[sent]!)) {
        bytes += frameLine(commands[sent]!, this.nextNumber).length + 1;
        this.send(commands[sent]!, (r) => {
          lastReply = r.cycle;
          if (r.text.startsWith('ok')) ok++;
          else errors.push(r.text);
        });
        sent++;
      }
      vm.runCycles(step);
      onStep?.();
    }
    const seconds = (lastReply - start) / vm.freqHz;
    return { sent, ok, errors, bytes, seconds, linesPerS: ok / seconds, bytesPerS: bytes / seconds };
  }
}

export interface StreamResult {
  readonly sent: number;
  readonly ok: number;
  readonly errors: readonly string[];
  /** Bytes written, line ends included. */
  readonly bytes: number;
  /** From the first line written to the last reply. */
  readonly seconds: number;
  readonly linesPerS: number;
  readonly bytesPerS: number;
}
