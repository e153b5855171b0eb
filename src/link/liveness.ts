/**
 * The liveness of a protocol session, on its injected Clock: status polls, the stall watch and the
 * silence watch.
 *
 * - **Status**: `?` at `pollMs` (a few Hz) with one query outstanding; this also feeds the
 *   firmware's 1 s watchdog during a stream. A poll unanswered for 1000 ms is asked again.
 * - **Stall**: unanswered lines and no reply for `stallMs` (a reply lost to its CRC). The first poll
 *   of a stall goes after an LF (it ends a partial line that would swallow the `?`), and a status
 *   report showing an empty receive buffer settles it (the window's settleStall).
 * - **Silence**: the time of the last byte received (any byte, even of a line whose CRC fails) is
 *   kept (`lastByteAt`). A live board answers every poll, so bytes keep coming even on a noisy
 *   line. One watch covers everything that waits for the board: a run (`watchRun`), every
 *   unanswered line and, while polling, the idle link. When nothing has come for `silenceMs`, the
 *   session is told (`silent`), which ends it.
 */
import type { Clock, TimerHandle } from '../clock';
import type { StatusReport } from '../protocol';

export interface LivenessOptions {
  /** Status poll period, ms; 0 = no polling. */
  readonly pollMs: number;
  /** No reply for this long with lines unanswered = stalled, ms. */
  readonly stallMs: number;
  /** No byte at all for this long while something waits for the board = silent, ms; 0 = never. */
  readonly silenceMs: number;
}

export interface LivenessDeps {
  readonly clock: Clock;
  /** The session is ready (its banner seen, not closed). */
  ready(): boolean;
  /** The host reset the board and its banner has not come: nothing may be written. */
  resetting(): boolean;
  /** Writes real-time bytes (`?`, after an LF when asked). */
  write(text: string): void;
  /** The line window's state: lines written and unanswered, all pending, the last reply's time. */
  unanswered(): number;
  pendingLines(): number;
  lastReplyAt(): number;
  /** Nothing has come for `quietMs` while something waited: the session ends (see ProtocolSession). */
  silent(quietMs: number): void;
  /** The watch's own status request past half the limit (the session's probe, which calls ours). */
  probe(): void;
}

/** An unanswered poll is asked again after this long, ms (see poll). */
const POLL_RETRY_MS = 1000;

export class Liveness {
  private lastByteAt_: number;
  private statusOutstandingSince: number | null = null;
  /** The one LF of the current stall has been sent (see poll). */
  private stallLfSent = false;
  private pollTimer: TimerHandle = null;
  private watchTimer: TimerHandle = null;
  /** The silence count starts here at the earliest (watch start, a page stall, new work). */
  private quietFrom = 0;
  private lastCheck = 0;
  /** Runs covered by the silence watch (watchRun): each is told when the board went silent. */
  private readonly runs = new Set<(reason: string) => void>();
  private stopped = false;

  constructor(
    private readonly opts: LivenessOptions,
    private readonly deps: LivenessDeps,
  ) {
    if (!(opts.silenceMs >= 0)) throw new RangeError(`silenceMs must be 0 or more, got ${opts.silenceMs}`);
    this.lastByteAt_ = deps.clock.now();
  }

  /** When the last byte came from the board (the session's creation before any). */
  get lastByteAt(): number {
    return this.lastByteAt_;
  }

  get silenceMs(): number {
    return this.opts.silenceMs;
  }

  /** Is a run under the watch? */
  get running(): boolean {
    return this.runs.size > 0;
  }

  /** Bytes came from the board. */
  byte(): void {
    this.lastByteAt_ = this.deps.clock.now();
  }

  /** A status report came: the poll is answered. */
  statusArrived(): void {
    this.statusOutstandingSince = null;
  }

  /** A reply came (or a stall was settled): the next stall sends its LF again. */
  replied(): void {
    this.stallLfSent = false;
  }

  /** The board reset: no poll is outstanding any more. */
  reset(): void {
    this.statusOutstandingSince = null;
  }

  /** Does this status report settle a stall (lines unanswered too long, the receive buffer empty)? */
  settlesStall(s: StatusReport, rxBytes: number): boolean {
    if (!this.deps.unanswered() || this.deps.clock.now() - this.deps.lastReplyAt() < this.opts.stallMs)
      return false;
    return s.r >= rxBytes; // else the firmware still holds bytes (a line waiting for the queue)
  }

  /** Asks for a status report now (unless one is outstanding). */
  poll(): void {
    if (!this.deps.ready() || this.deps.resetting()) return;
    const now = this.deps.clock.now();
    if (this.statusOutstandingSince !== null && now - this.statusOutstandingSince < POLL_RETRY_MS) return;
    // Real-time bytes count only at a line start, so a partial line in the firmware swallows every
    // '?': one left by a line end lost to noise (stalled with lines unanswered), or one begun by a
    // '?' that noise turned into a printable character (the last poll went unanswered). An LF
    // first ends it (an empty line is ignored; a partial one gets its error reply): once per
    // stall, and after each unanswered poll.
    const lostPoll = this.statusOutstandingSince !== null;
    const stalled = this.deps.unanswered() > 0 && now - this.deps.lastReplyAt() >= this.opts.stallMs;
    this.statusOutstandingSince = now;
    this.deps.write((stalled && !this.stallLfSent) || lostPoll ? '\n?' : '?');
    if (stalled) this.stallLfSent = true;
  }

  /** Asks for a status report now even if one is outstanding, after an LF (see ProtocolSession.probe). */
  probe(): void {
    if (!this.deps.ready() || this.deps.resetting()) return;
    this.statusOutstandingSince ??= this.deps.clock.now();
    this.deps.write('\n?');
  }

  /** See ProtocolSession.watchRun. */
  watchRun(onSilent: (reason: string) => void): () => void {
    this.beginWatched();
    const f = (reason: string) => onSilent(reason);
    this.runs.add(f);
    return () => void this.runs.delete(f);
  }

  /** Ends every run under the watch with `reason`. */
  endRuns(reason: string): void {
    for (const r of [...this.runs]) r(reason);
    this.runs.clear();
  }

  /** New work after nothing was watched (no polling): its silence counts from now, not before. */
  beginWatched(): void {
    if (!this.watched()) this.quietFrom = Math.max(this.quietFrom, this.deps.clock.now());
  }

  /** Polls every `pollMs` from now until stop(). */
  startPolling(): void {
    if (!this.opts.pollMs) return;
    const loop = () => {
      if (this.stopped || !this.deps.ready()) return;
      this.poll();
      this.pollTimer = this.deps.clock.setTimeout(loop, this.opts.pollMs);
    };
    loop();
  }

  /**
   * The silence watch, from `ready` to the end: every `tick` it compares the time since the last
   * byte (or since `quietFrom`) with `silenceMs`. Past half the limit each check also asks for a
   * status report itself (`\n?`), in case noise swallowed the polls: a live board then gets
   * several more chances to answer, a dead one changes nothing. A check that runs far later than
   * asked means this page itself was stalled (a busy main thread, a throttled background tab):
   * bytes may be waiting undelivered, so the count restarts there instead of blaming the board.
   */
  startWatch(): void {
    const limit = this.opts.silenceMs;
    if (!limit) return;
    const clock = this.deps.clock;
    const tick = Math.max(20, Math.min(250, limit / 8));
    const now0 = clock.now();
    this.quietFrom = Math.max(this.quietFrom, now0);
    this.lastCheck = now0;
    const check = () => {
      this.watchTimer = null;
      if (this.stopped || !this.deps.ready()) return;
      const t = clock.now();
      if (t - this.lastCheck > tick + limit / 2) this.quietFrom = t;
      this.lastCheck = t;
      if (!this.watched() || this.deps.resetting()) this.quietFrom = t;
      else {
        const quiet = t - Math.max(this.lastByteAt_, this.quietFrom);
        if (quiet >= limit) {
          this.deps.silent(quiet);
          return;
        }
        if (quiet >= limit / 2) this.deps.probe();
      }
      this.watchTimer = clock.setTimeout(check, tick);
    };
    this.watchTimer = clock.setTimeout(check, tick);
  }

  /** Stops the polls and the watch; the runs are let go. */
  stop(): void {
    this.stopped = true;
    if (this.pollTimer !== null) this.deps.clock.clearTimeout(this.pollTimer);
    if (this.watchTimer !== null) this.deps.clock.clearTimeout(this.watchTimer);
    this.runs.clear();
  }

  /** Is anything waiting for the board (so that its silence matters)? */
  private watched(): boolean {
    return this.opts.pollMs > 0 || this.runs.size > 0 || this.deps.pendingLines() > 0;
  }
}
