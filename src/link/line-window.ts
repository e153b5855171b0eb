/**
 * The line window of a protocol session (docs/protocol.md section 2): numbering, the receive
 * budget, resend and acceptance. It holds the lines a session sends, in three lists:
 *
 * - `waiting`: not written yet (or to be written again);
 * - `inflight`: written and unanswered, their bytes (line end included) within the board's
 *   receive buffer (`rx`), so the firmware never drops a byte for want of room;
 * - `retry`: rejected with a transmission error (1..9), or stalled, to be written again in order
 *   once every line before them is answered.
 *
 * `ok N<n>` accepts n and every line before it (their replies were lost: rule 3); a command error
 * (20+) rejects that line only; a transmission error names the line the firmware expects, which
 * and all after it go again. It writes nothing itself: `write` is the session's (which decides
 * whether anything may be written now, see `canSend`).
 */
import { DATA_BYTES_MAX, DATA_LINES_MAX, frameLine, type Reply, type StatusReport } from '../protocol';
import type { Clock } from '../clock';
import { LinkError, type LineReply, type SessionStats } from './link-error';

interface Entry {
  n: number;
  body: string;
  framed: string;
  bytes: number;
  data: string[];
  /** Bytes of `data` (the cap: DATA_BYTES_MAX). */
  dataBytes: number;
  sent: boolean;
  /** Who sent it (the streamer), so its unsent lines can be cancelled and others kept. */
  owner: object | undefined;
  /**
   * Cancelled after it was written (cancelUnsent): it ran or is answered as it stands, but is
   * never written again; if it comes back for a resend it rejects with LinkError('cancelled').
   */
  cancelled?: string;
  resolve(r: LineReply): void;
  reject(e: Error): void;
}

/** A line still pending, for messages (the silence watch names the oldest). */
export interface PendingLine {
  readonly n: number;
  readonly body: string;
}

export interface LineWindowDeps {
  readonly clock: Clock;
  readonly stats: SessionStats;
  /** The board's receive buffer size now (its banner's `rx=`). */
  rxBytes(): number;
  /** May lines be written now (the session ready, not resetting)? */
  canSend(): boolean;
  /** Writes one framed line (the session adds the line end and its traffic record). */
  write(framed: string): void;
  /** The last status report, for the q and r of a line accepted without its reply. */
  lastStatus(): StatusReport | null;
}

export class LineWindow {
  private nextN = 0;
  private waiting: Entry[] = [];
  private inflight: Entry[] = [];
  private inflightBytes = 0;
  private retry: Entry[] = [];
  private resending = false;
  /** When the last reply came (or the first line went out after none was unanswered). */
  private lastReplyAt_ = 0;

  constructor(private readonly deps: LineWindowDeps) {}

  /** Bytes of sent lines not yet answered. */
  get unansweredBytes(): number {
    return this.inflightBytes;
  }

  /** Every line not yet answered or dropped: waiting, written, or to be written again. */
  get size(): number {
    return this.waiting.length + this.inflight.length + this.retry.length;
  }

  /** Lines written and not answered. */
  get unanswered(): number {
    return this.inflight.length;
  }

  get lastReplyAt(): number {
    return this.lastReplyAt_;
  }

  /** Every pending line, in number order. */
  pending(): PendingLine[] {
    return [...this.inflight, ...this.retry, ...this.waiting].sort((a, b) => a.n - b.n);
  }

  /**
   * Is this `expected next` impossible for the lines in hand, meaning the board reset (its banner
   * lost)? The firmware expects N0 while N0 was answered long ago and none of ours is N0.
   */
  expectsN0AfterReset(next: number, resend: boolean): boolean {
    if (next !== 0 || this.nextN <= 1) return false;
    return resend
      ? this.inflight.every((e) => e.n > 0) && this.retry.every((e) => e.n > 0)
      : ![...this.inflight, ...this.retry, ...this.waiting].some((e) => e.n === 0);
  }

  /** Numbers the line, queues it and writes what the budget allows. */
  send(body: string, owner?: object): Promise<LineReply> {
    return new Promise<LineReply>((resolve, reject) => {
      const n = this.nextN++;
      const framed = frameLine(n, body);
      this.waiting.push({
        n,
        body,
        framed,
        bytes: framed.length + 1,
        data: [],
        dataBytes: 0,
        sent: false,
        owner,
        resolve,
        reject,
      });
      this.pump();
    });
  }

  /** See ProtocolSession.cancelUnsent. */
  cancelUnsent(reason: string, owner?: object): number {
    for (const e of [...this.inflight, ...this.retry])
      if (owner === undefined || e.owner === owner) e.cancelled ??= reason;
    if (!this.waiting.length) return 0;
    const start = this.waiting[0]!.n;
    const dropped = this.waiting.filter((e) => owner === undefined || e.owner === owner);
    if (!dropped.length) return 0;
    this.waiting = this.waiting.filter((e) => !dropped.includes(e));
    this.renumber(start);
    for (const e of dropped) e.reject(new LinkError('cancelled', reason));
    this.pump();
    return dropped.length;
  }

  /** Writes waiting lines while their bytes fit the receive budget (one always goes). */
  pump(): void {
    if (!this.deps.canSend() || this.resending) return;
    const rx = this.deps.rxBytes();
    while (this.waiting.length) {
      const e = this.waiting[0]!;
      if (this.inflight.length && this.inflightBytes + e.bytes > rx) break;
      this.waiting.shift();
      if (e.sent) this.deps.stats.resent++;
      e.sent = true;
      this.deps.stats.linesSent++;
      if (this.inflight.length === 0) this.lastReplyAt_ = this.deps.clock.now();
      this.inflight.push(e);
      this.inflightBytes += e.bytes;
      this.deps.write(e.framed);
    }
  }

  /**
   * A `[MSG:...]` line: kept with the oldest unanswered line's reply up to the caps (messages are
   * pushed, as many as the host's real-time bytes ask for, so not counted as its data).
   */
  message(line: string): void {
    const e = this.inflight[0];
    if (e && e.data.length < DATA_LINES_MAX && e.dataBytes + line.length <= DATA_BYTES_MAX) {
      e.data.push(line);
      e.dataBytes += line.length;
    }
  }

  /**
   * A data line (`[TAG:...]`) for the oldest unanswered line; the reason it is impossible (more
   * than any command prints) or null.
   */
  data(line: string): string | null {
    const e = this.inflight[0];
    if (!e) return null;
    const count = e.data.filter((d) => !d.startsWith('[MSG:')).length + 1;
    if (count > DATA_LINES_MAX || e.dataBytes + line.length > DATA_BYTES_MAX)
      return (
        `${count > DATA_LINES_MAX ? `${count} data lines` : `${e.dataBytes + line.length} bytes of data lines`} ` +
        `before the reply to \`${e.body}\` (allowed: at most ${DATA_LINES_MAX} lines and ${DATA_BYTES_MAX} bytes; no command prints more than 10)`
      );
    e.data.push(line);
    e.dataBytes += line.length;
    return null;
  }

  /** `ok N<n>`: n and every line before it are accepted. */
  ok(r: Extract<Reply, { kind: 'ok' }>): void {
    if (r.n === null) return;
    this.lastReplyAt_ = this.deps.clock.now();
    const e = this.inflight.find((x) => x.n === r.n);
    if (!e) return;
    this.acceptBelow(r.n);
    this.take(e);
    e.resolve({ ok: true, line: e.framed, reply: r, data: e.data });
    this.afterReply();
  }

  /**
   * `error:<code> N<n>`: a command error rejects line n (accepting those before it); a
   * transmission error puts the oldest unanswered line and every one after it up for resending.
   * The session has already checked it for a reset (expectsN0AfterReset).
   */
  error(r: Extract<Reply, { kind: 'error' }>): void {
    if (r.n === null) return;
    this.lastReplyAt_ = this.deps.clock.now();
    this.deps.stats.rejected++;
    if (r.resend) {
      this.acceptBelow(r.n);
      const e = this.inflight[0];
      if (!e) return;
      // This reply answers the oldest unanswered line; it and all after it go again.
      this.take(e);
      this.retry.push(e);
      this.resending = true;
      this.afterReply();
      return;
    }
    const e = this.inflight.find((x) => x.n === r.n);
    if (!e) return;
    this.acceptBelow(r.n);
    this.take(e);
    e.resolve({ ok: false, line: e.framed, reply: r, data: e.data });
    this.afterReply();
  }

  /**
   * A stalled window settled by a status report showing an empty receive buffer: lines below its
   * `N:` were accepted, the rest are resent.
   */
  settleStall(s: StatusReport): void {
    this.acceptBelow(s.next);
    this.retry.push(...this.inflight.splice(0));
    this.inflightBytes = 0;
    this.resending = true;
    this.lastReplyAt_ = this.deps.clock.now();
    this.afterReply();
  }

  /** Every pending line fails with `err` (or its own error), in number order when `sorted`. */
  failAll(err: Error | ((l: PendingLine) => Error), sorted = false): void {
    const all = [...this.inflight, ...this.retry, ...this.waiting];
    if (sorted) all.sort((a, b) => a.n - b.n);
    this.inflight = [];
    this.retry = [];
    this.waiting = [];
    this.inflightBytes = 0;
    this.resending = false;
    for (const e of all) e.reject(typeof err === 'function' ? err(e) : err);
  }

  /** Numbering starts again at N0 (the board reset). */
  restart(): void {
    this.nextN = 0;
  }

  private renumber(start: number): void {
    this.waiting.forEach((e, i) => {
      e.n = start + i;
      e.framed = frameLine(e.n, e.body);
      e.bytes = e.framed.length + 1;
    });
    this.nextN = start + this.waiting.length;
  }

  private take(e: Entry): void {
    const i = this.inflight.indexOf(e);
    if (i >= 0) {
      this.inflight.splice(i, 1);
      this.inflightBytes -= e.bytes;
    }
  }

  /** Accept every unanswered line numbered below n (their replies were lost: rule 3). */
  private acceptBelow(n: number): void {
    while (this.inflight.length && this.inflight[0]!.n < n) {
      const e = this.inflight[0]!;
      this.take(e);
      const st = this.deps.lastStatus();
      e.resolve({
        ok: true,
        line: e.framed,
        reply: { kind: 'ok', n: e.n, q: st?.q ?? 0, r: st?.r ?? 0 },
        data: e.data,
        inferred: true,
      });
    }
  }

  private afterReply(): void {
    if (this.resending && this.inflight.length === 0) {
      this.retry.sort((a, b) => a.n - b.n);
      const dead = this.retry.filter((e) => e.cancelled !== undefined);
      if (dead.length) {
        // Cancelled lines are not written again. None of these lines was executed (each was
        // rejected with a transmission error, or never written), so the rest are renumbered
        // from the line the firmware expects, the first of the resend list.
        const start = this.retry[0]!.n;
        this.waiting = [...this.retry.filter((e) => e.cancelled === undefined), ...this.waiting];
        this.renumber(start);
        this.retry = [];
        this.resending = false;
        for (const e of dead) e.reject(new LinkError('cancelled', e.cancelled!));
      } else {
        this.waiting.unshift(...this.retry.splice(0));
        this.resending = false;
      }
    }
    this.pump();
  }
}
