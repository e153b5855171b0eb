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
 * closing (unplugged) or the signal aborting ends the wait at once with a ClientError.
 */
import type { Clock } from '../clock';
import type { ByteTransport } from '../link/transport';
import { answerSize } from './commands';
import { encodeFrame, FRAME_OVERHEAD, FrameDecoder } from './frame';

export type ClientErrorKind = 'closed' | 'aborted' | 'no-answer';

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
  readonly stats: ClientStats = { sent: 0, resends: 0, damaged: 0, timeouts: 0, strays: 0, filler: 0 };
  private readonly clock: Clock;
  private readonly msPerByte: number;
  private readonly slackMs: number;
  private readonly decoder = new FrameDecoder();
  private seq = 0;
  /** When the bytes written so far will have left on the wire (clock ms), at the line's rate. */
  private wireFreeAt = 0;
  private waiting: Waiting | null = null;
  private ended: ClientError | null = null;
  private readonly unsubscribe: (() => void)[] = [];

  constructor(
    private readonly transport: ByteTransport,
    options: ClientOptions,
  ) {
    this.clock = options.clock;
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
    const frame = encodeFrame(seq, body);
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
    try {
      await this.transport.write(frame);
    } catch (e) {
      this.end(new ClientError('closed', e instanceof Error ? e.message : String(e)));
    }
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
    this.queue(bytes.length);
    try {
      await this.transport.write(bytes);
    } catch (e) {
      this.end(new ClientError('closed', e instanceof Error ? e.message : String(e)));
      throw this.ended;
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

  /** Counts `bytes` onto the wire; when they will have left (clock ms). */
  private queue(bytes: number): number {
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
