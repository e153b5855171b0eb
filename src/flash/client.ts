/**
 * An STK500v2 client over any ByteTransport: one command at a time, each answered by a message
 * with the same sequence number (AVR068 section 3).
 *
 * - `exchange(body)` is one attempt: frame, send, wait. It ends with the answer, `damaged` (a
 *   message arrived but its checksum did not match) or `timeout`. The timeout is what the command
 *   needs on the wire at `baud` (10 bits a byte both ways, after whatever was written before it
 *   is out), plus the board's work (`workMs`: a page erase and write), plus `slackMs` for USB
 *   and scheduling latency; while an answer is
 *   arriving it is extended to cover the bytes it still announces, so a slow host does not cut
 *   off an answer that is on its way.
 * - `command(body)` retries an exchange (up to `attempts`) and returns the answer; only for
 *   commands that mean the same when sent twice. Load-address-then-read/write (which move the
 *   bootloader's address) is retried as a pair by the caller.
 *
 * Timers run on the given clock, so tests drive it on the simulated board's time. The transport
 * closing (unplugged) or the signal aborting ends the wait at once with a ClientError; so does a
 * write the port has not finished `WRITE_GRACE_MS` after its bytes should have left ('stalled'):
 * every wait here has a bound.
 */
import { TIMED_OUT, within, type Clock } from '../clock';
import type { ByteTransport } from '../link/transport';
import { answerSize } from './commands';
import { encodeFrame, FRAME_OVERHEAD, FrameDecoder } from './frame';
import { monitorPadding } from './monitor';

export type ClientErrorKind = 'closed' | 'aborted' | 'no-answer' | 'stalled';

/**
 * How long past its wire time a write may take before the port counts as stuck (ms). A write
 * resolves when the port has taken the bytes (Web Serial) or sent them (Node's drain). A host
 * that stalls for a few seconds (a busy machine) recovers: the bootloader gives up after 5 s and
 * the flasher resets it (faults.test.ts, "a slow host"); a port that takes nothing for 10 s (a
 * wedged USB adapter or driver) will not recover by waiting.
 */
export const WRITE_GRACE_MS = 10_000;

export class ClientError extends Error {
  constructor(
    readonly kind: ClientErrorKind,
    message: string,
  ) {
    super(message);
    this.name = 'ClientError';
  }
}

export type Outcome =
  | { readonly kind: 'answer'; readonly body: Uint8Array }
  | { readonly kind: 'damaged' }
  | { readonly kind: 'timeout' };

export interface ClientOptions {
  readonly clock: Clock;
  /** The line's rate (default 115200, the Mega bootloader's). */
  readonly baud?: number;
  /** Allowance for latency on top of wire and work time, per exchange (default 50 ms). */
  readonly slackMs?: number;
  readonly signal?: AbortSignal;
}

export interface ExchangeOptions {
  /** Time the board spends acting on the command before it answers (ms). */
  readonly workMs?: number;
}

export interface CommandOptions extends ExchangeOptions {
  /** Attempts before giving up (default 10). */
  readonly attempts?: number;
}

export interface ClientStats {
  /** Messages sent, first attempts and resends together. */
  sent: number;
  resends: number;
  damaged: number;
  timeouts: number;
  /** Well-formed messages that answered nothing we were waiting for (late answers). */
  strays: number;
  /** Zero bytes sent to end a message the bootloader may be stuck in (see command()). */
  filler: number;
  /** Zero bytes sent before a message to keep it clear of the bootloader's `!!!` check (monitor.ts). */
  monitorPadding: number;
}

interface Waiting {
  readonly seq: number;
  readonly cmd: number;
  /** The message's body: the same bytes coming back are an echo, not an answer. */
  readonly body: Uint8Array;
  readonly settle: (o: Outcome | ClientError) => void;
  timer: unknown;
  /** When the wait ends (clock ms). */
  deadline: number;
}

export class Stk500Client {
  readonly stats: ClientStats = {
    sent: 0,
    resends: 0,
    damaged: 0,
    timeouts: 0,
    strays: 0,
    filler: 0,
    monitorPadding: 0,
  };
  private readonly clock: Clock;
  private readonly msPerByte: number;
  private readonly slackMs: number;
  private readonly decoder = new FrameDecoder();
  private seq = 0;
  /** When the bytes written so far will have left on the wire (clock ms), at the line's rate. */
  private wireFreeAt = 0;
  private waiting: Waiting | null = null;
  /** Bytes written since the board's last reset (or since we began, without one): monitor.ts. */
  private sinceReset = 0;
  /** Where the message the bootloader first answered began (bytes since the reset), once known. */
  private answeredFrom: number | null = null;
  /** Bytes that may still have been on the wire when the board was reset. */
  private earlyBytes = 0;
  /** Where the last message began (bytes since the reset). */
  private lastFrameAt = 0;
  private ended: ClientError | null = null;
  /** Resolves when the client ends (for waits that must not outlive it). */
  private readonly endedWait: Promise<void>;
  private resolveEnded: () => void = () => undefined;
  private readonly unsubscribe: (() => void)[] = [];

  constructor(
    private readonly transport: ByteTransport,
    options: ClientOptions,
  ) {
    this.clock = options.clock;
    this.endedWait = new Promise<void>((r) => (this.resolveEnded = r));
    this.msPerByte = 10_000 / (options.baud ?? 115200);
    this.slackMs = options.slackMs ?? 50;
    this.unsubscribe.push(transport.onData((b) => this.onData(b)));
    this.unsubscribe.push(
      transport.onClose((reason) => this.end(new ClientError('closed', reason ?? 'the port was closed'))),
    );
    const signal = options.signal;
    if (signal) {
      const onAbort = () => this.end(new ClientError('aborted', 'cancelled'));
      if (signal.aborted) onAbort();
      else {
        signal.addEventListener('abort', onAbort, { once: true });
        this.unsubscribe.push(() => signal.removeEventListener('abort', onAbort));
      }
    }
  }

  /** Wire time of `bytes` bytes at the line's rate (ms). */
  wireMs(bytes: number): number {
    return bytes * this.msPerByte;
  }

  /**
   * The board has just been reset: the bootloader's byte counter starts again from 0. Bytes we
   * wrote that may not have left yet may still reach it and be counted.
   */
  boardReset(): void {
    this.earlyBytes = Math.ceil(Math.max(0, this.wireFreeAt - this.clock.now()) / this.msPerByte);
    this.sinceReset = 0;
    this.answeredFrom = null;
  }

  /**
   * The last message was answered by a freshly started bootloader (its sign-on): every byte before
   * that message may have been lost on its way up, none after.
   */
  synced(): void {
    this.answeredFrom = this.lastFrameAt;
  }

  /** Throws the reason the client ended (unplugged, cancelled, stalled), if it has. */
  throwIfEnded(): void {
    if (this.ended) throw this.ended;
  }

  /** Stops listening to the transport (it stays open: the caller owns it). */
  dispose(): void {
    for (const u of this.unsubscribe.splice(0)) u();
    this.end(new ClientError('closed', 'the flasher has finished'));
  }

  /** One attempt: send `body`, wait for its answer. */
  async exchange(body: Uint8Array, options: ExchangeOptions = {}): Promise<Outcome> {
    if (this.ended) throw this.ended;
    if (this.waiting) throw new Error('Stk500Client: one command at a time');
    this.seq = (this.seq + 1) & 0xff;
    const seq = this.seq;
    const frame = this.guarded(encodeFrame(seq, body));
    // The answer can start once the message is out, behind anything written before it.
    const sent = this.queue(frame.length);
    const deadline =
      sent + (options.workMs ?? 0) + this.wireMs(answerSize(body) + FRAME_OVERHEAD) + this.slackMs;
    this.decoder.reset();
    const result = new Promise<Outcome | ClientError>((resolve) => {
      this.waiting = { seq, cmd: body[0]!, body, settle: resolve, timer: null, deadline: 0 };
    });
    this.arm(deadline);
    this.stats.sent++;
    await this.put(frame, sent);
    const r = await result;
    if (r instanceof ClientError) throw r;
    if (r.kind === 'damaged') this.stats.damaged++;
    if (r.kind === 'timeout') this.stats.timeouts++;
    return r;
  }

  /**
   * Sends bytes outside any message (filler: see flash.ts), without waiting for anything. Zeros
   * are never taken for a message start, and the bootloader's monitor wants '!'.
   */
  async sendRaw(bytes: Uint8Array): Promise<void> {
    if (this.ended) throw this.ended;
    await this.put(bytes, this.queue(bytes.length));
    if (this.ended) throw this.ended;
  }

  /**
   * Writes `bytes` (whose last byte leaves the wire at `out`, clock ms); a write that fails ends
   * the client ('closed'), one still pending WRITE_GRACE_MS after `out` ends it too ('stalled').
   */
  private async put(bytes: Uint8Array, out: number): Promise<void> {
    const bound = out - this.clock.now() + WRITE_GRACE_MS;
    try {
      // The client ending meanwhile (unplugged, cancelled) ends this wait too.
      const r = await within(this.clock, bound, Promise.race([this.transport.write(bytes), this.endedWait]));
      if (r === TIMED_OUT) {
        this.end(
          new ClientError(
            'stalled',
            `a write to the port did not finish within ${(bound / 1000).toFixed(1)} s`,
          ),
        );
      }
    } catch (e) {
      this.end(new ClientError('closed', e instanceof Error ? e.message : String(e)));
    }
  }

  /**
   * `exchange` until an answer comes, at most `attempts` times; throws ClientError('no-answer').
   * After each timeout it sends zeros before trying again: an unanswered message may have left
   * the bootloader inside a long one (a damaged size byte: one flipped bit of a page write's size
   * announces up to 33,034 bytes, and the bootloader does not check it against its buffer), and
   * zeros finish that message for it (they never start one). 300 bytes after the second timeout,
   * doubling up to 8 kB: 33.9 kB over the default ten attempts. A damaged answer is resent at once.
   */
  async command(body: Uint8Array, options: CommandOptions = {}): Promise<Uint8Array> {
    const attempts = options.attempts ?? 10;
    let filler = 0;
    for (let i = 0; i < attempts; i++) {
      if (i > 0) this.stats.resends++;
      const r = await this.exchange(body, options);
      if (r.kind === 'answer') return r.body;
      // The first retry is plain (most lost messages are just damaged); then filler.
      if (r.kind === 'timeout' && i >= 1 && i < attempts - 1) {
        filler = Math.min(filler ? filler * 2 : 300, 8192);
        this.stats.filler += filler;
        await this.sendRaw(new Uint8Array(filler));
      }
    }
    throw new ClientError(
      'no-answer',
      `no answer to command 0x${body[0]!.toString(16)} after ${attempts} tries`,
    );
  }

  /** The frame behind the zeros that keep it clear of the bootloader's monitor check, if any. */
  private guarded(frame: Uint8Array): Uint8Array {
    const pad = monitorPadding(
      {
        sent: this.sinceReset,
        unsure: this.answeredFrom ?? this.sinceReset,
        early: this.earlyBytes,
      },
      frame.length,
    );
    this.lastFrameAt = this.sinceReset + pad;
    if (pad === 0) return frame;
    this.stats.monitorPadding += pad;
    const out = new Uint8Array(pad + frame.length);
    out.set(frame, pad);
    return out;
  }

  /** Counts `bytes` onto the wire; when they will have left (clock ms). */
  private queue(bytes: number): number {
    this.sinceReset += bytes;
    this.wireFreeAt = Math.max(this.clock.now(), this.wireFreeAt) + this.wireMs(bytes);
    return this.wireFreeAt;
  }

  /** Moves the end of the wait to `deadline` (clock ms), if that is later. */
  private arm(deadline: number): void {
    const w = this.waiting;
    if (!w || deadline <= w.deadline) return;
    w.deadline = deadline;
    if (w.timer !== null) this.clock.clearTimeout(w.timer);
    w.timer = this.clock.setTimeout(() => this.settle({ kind: 'timeout' }), deadline - this.clock.now());
  }

  private settle(o: Outcome | ClientError): void {
    const w = this.waiting;
    if (!w) return;
    this.waiting = null;
    if (w.timer !== null) this.clock.clearTimeout(w.timer);
    w.settle(o);
  }

  private end(e: ClientError): void {
    this.ended ??= e;
    this.resolveEnded();
    this.settle(this.ended);
  }

  private onData(bytes: Uint8Array): void {
    for (const e of this.decoder.push(bytes)) {
      const w = this.waiting;
      if (e.kind === 'bad-checksum') {
        // Most likely our answer with a damaged byte (it may be a late one: resending is safe).
        if (w) this.settle({ kind: 'damaged' });
        continue;
      }
      const { seq, body } = e.frame;
      // A board running a serial echo sends our own message back: that is no answer.
      const echo = w !== null && sameBytes(body, w.body);
      if (w && seq === w.seq && body[0] === w.cmd && !echo) this.settle({ kind: 'answer', body });
      else this.stats.strays++;
    }
    // An answer under way: wait for the bytes it announces rather than cut it off.
    if (this.waiting && this.decoder.inFrame) {
      this.arm(this.clock.now() + this.wireMs(this.decoder.remaining) + this.slackMs);
    }
  }
}

function sameBytes(a: Uint8Array, b: Uint8Array): boolean {
  return a.length === b.length && a.every((x, i) => x === b[i]);
}
