/**
 * An STK500v2 client over any ByteTransport: one command at a time, each answered by a message
 * with the same sequence number (AVR068 section 3).
 *
 * - `exchange(body)` is one attempt: frame, send, wait. It ends with the answer, `damaged` (a
 *   message arrived but its checksum did not match) or `timeout`. The timeout is what the command
 *   needs on the wire at `baud` (10 bits a byte both ways), plus the board's work (`workMs`: a
 *   page erase and write), plus `slackMs` for USB and scheduling latency; while an answer is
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
  /** Attempts before giving up (default 5). */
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
}

interface Waiting {
  readonly seq: number;
  readonly cmd: number;
  readonly settle: (o: Outcome | ClientError) => void;
  timer: unknown;
  /** When the wait ends (clock ms). */
  deadline: number;
}

export class Stk500Client {
  readonly stats: ClientStats = { sent: 0, resends: 0, damaged: 0, timeouts: 0, strays: 0 };
  private readonly clock: Clock;
  private readonly msPerByte: number;
  private readonly slackMs: number;
  private readonly decoder = new FrameDecoder();
  private seq = 0;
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
    const budget =
      this.wireMs(frame.length) +
      (options.workMs ?? 0) +
      this.wireMs(answerSize(body) + FRAME_OVERHEAD) +
      this.slackMs;
    this.decoder.reset();
    const result = new Promise<Outcome | ClientError>((resolve) => {
      this.waiting = { seq, cmd: body[0]!, settle: resolve, timer: null, deadline: 0 };
    });
    this.arm(this.clock.now() + budget);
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

  /** `exchange` until an answer comes, at most `attempts` times; throws ClientError('no-answer'). */
  async command(body: Uint8Array, options: CommandOptions = {}): Promise<Uint8Array> {
    const attempts = options.attempts ?? 5;
    for (let i = 0; i < attempts; i++) {
      if (i > 0) this.stats.resends++;
      const r = await this.exchange(body, options);
      if (r.kind === 'answer') return r.body;
    }
    throw new ClientError(
      'no-answer',
      `no answer to command 0x${body[0]!.toString(16)} after ${attempts} tries`,
    );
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
      if (w && seq === w.seq && body[0] === w.cmd) this.settle({ kind: 'answer', body });
      else this.stats.strays++;
    }
    // An answer under way: wait for the bytes it announces rather than cut it off.
    if (this.waiting && this.decoder.inFrame) {
      this.arm(this.clock.now() + this.wireMs(this.decoder.remaining) + this.slackMs);
    }
  }
}
