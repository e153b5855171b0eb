/**
 * The protocol session: one conversation with the Arm3R firmware over a ByteTransport
 * (docs/protocol.md). It owns the transport's only reader (a LineSplitter) and its only writer
 * (a queue: one write at a time, in order), and is a facade over three parts with one job each,
 * to which it routes every line received:
 *
 * - the line window (line-window.ts): numbering, the receive budget, resend and acceptance;
 * - liveness (liveness.ts): status polls, the stall and silence watch, on the injected Clock;
 * - the board lifecycle (board-lifecycle.ts): banner, probe, the board's sizes and limits, the
 *   host's reset and the bootloader's wait.
 *
 * Together they implement the host's side of the rules:
 *
 * - **Banner**: `start()` waits for `Arm3R <version> proto:<p> caps:...` (opening resets the
 *   board). If none comes within `bannerTimeoutMs` (a board that did not reset), it asks with
 *   `$I` once, then fails with a message saying what was (or was not) heard. A different
 *   protocol number is refused. Then it starts numbering with `N0 $I`.
 * - **Lines**: every line it sends is `N<n> <body>*<crc16>`; exactly one reply each. `ok N<n>`
 *   acknowledges n and every line before it; a command error (20+) rejects that line only.
 * - **Flow control**: the bytes of sent-but-unanswered lines (line end included) stay within the
 *   firmware's receive buffer (`rx=` in the banner, 128). Real-time bytes are not counted.
 * - **Resend**: a transmission error (1..9) says which line the firmware expects; that line and
 *   every line sent after it are resent, in order, once all of them have been answered. If a
 *   reply is lost (its CRC failed) and the conversation stalls, a status report showing an empty
 *   receive buffer settles it: lines below its `N:` were accepted, the rest are resent.
 * - **Status**: `?` at `pollMs` (a few Hz) with one query outstanding; this also feeds the
 *   firmware's 1 s watchdog during a stream.
 * - **Silence**: the time of the last byte received (any byte, even of a line whose CRC fails) is
 *   kept (`lastByteAt`). A live board answers every poll, so bytes keep coming even on a noisy
 *   line, however long a line waits for a queue slot. One silence watch (see `watchRun`) covers
 *   everything that waits for the board: a run (the streamer), every unanswered command line
 *   (`M`, `U`/`D`, `$X`, calibration, console lines) and, while polling, the idle link (the polls
 *   are unanswered). When nothing has come for `silenceMs`, the run ends, every pending line
 *   rejects with a LinkError('timeout') naming it, and the session is abandoned (`abandon()`:
 *   the stop byte, nothing after it, the link closed with the reason).
 * - **Impossible reports**: a line whose CRC is right and whose numbers fit their C types can
 *   still be one the board cannot send: a status commanding a joint outside its limits (`$L`,
 *   once known; else the range `$L` takes), free queue slots or receive bytes above the sizes its
 *   banner gave, more data lines before a reply than any command prints (DATA_LINES_MAX,
 *   DATA_BYTES_MAX). What such a board says about the arm cannot be trusted, so nothing of it is
 *   shown or acted on: the session is abandoned as for silence (the stop byte, nothing after it,
 *   the link closed), every pending line fails with a LinkError('bad-report') and the reason
 *   names the field, the value and what is allowed (see `fault`).
 * - **Reset**: a banner in mid-session (or `error:3` expecting N0 after higher numbers) means the
 *   board reset: every queued and unanswered line fails with a LinkError('reset') and numbering
 *   restarts with `N0 $I`.
 * - **The bootloader's wait**: after a reset a Mega 2560's bootloader listens for a programmer
 *   for about 0.83 s before it starts the firmware, and any byte in that time keeps it there
 *   (until 5 s pass without one; see `BOOT_WAIT_MS`). So when the host resets the board itself
 *   (`expectReset`, the page's Reset board) the session writes nothing at all, polls and probes
 *   included, until the banner, and the silence watch does not count that time.
 */
import type { ByteTransport } from './transport';
import { asciiBytes } from './transport';
import { LineSplitter } from './lines';
import {
  okFault,
  statusFault,
  parseBanner,
  parseReply,
  REALTIME,
  type Banner,
  type RealtimeByte,
  type StatusReport,
} from '../protocol';
import { realClock, type Clock } from '../clock';
import { BoardLifecycle, INFO } from './board-lifecycle';
import { LineWindow, type PendingLine } from './line-window';
import { Liveness } from './liveness';
import { LinkError, type LineReply, type SessionStats } from './link-error';

export { LinkError, type LinkErrorKind, type LineReply, type SessionStats } from './link-error';

/**
 * What a Mega 2560 does after a reset before the Arm3R firmware speaks, measured on the real
 * bootloader (stk500boot_v2_mega2560, what every Mega and its clones ship) and our firmware in
 * avr8js: the bootloader waits 834.8 ms for a programmer (docs/flashing.md), then starts the
 * firmware, whose banner is its first act (836 ms after the reset in all). A byte from the host in
 * that wait makes the bootloader stay and listen until 5 s have passed without one (measured: a
 * `?` 300 ms after the reset delays the banner to 5.3 s), so the host keeps quiet until the
 * banner, or for the whole wait when none comes.
 */
export const BOOT_WAIT_MS = 835;

/**
 * How long a session waits for the banner after a reset before it asks with `$I` (opening the
 * port, `expectReset`): the bootloader's wait plus the firmware's start (0.84 s) with room for a
 * clone's slower USB adapter and a busy page: 3 s. Past it, silence means the board runs
 * something else or nothing (an empty board, another sketch): the page offers to install Arm3R.
 */
export const BANNER_TIMEOUT_MS = 3000;

export interface SessionOptions {
  /** Where the session's timers run (default the wall clock). */
  readonly clock?: Clock;
  /** Wait for the boot banner this long before asking with `$I` (default BANNER_TIMEOUT_MS, 3000 ms). */
  readonly bannerTimeoutMs?: number;
  /** Then wait this long for the `$I` answer (default 1000 ms). */
  readonly probeTimeoutMs?: number;
  /** Status poll period (default 200 ms = 5 Hz); 0 = no polling. */
  readonly pollMs?: number;
  /** No reply for this long with lines unanswered = stalled (default 1500 ms). */
  readonly stallMs?: number;
  /**
   * No byte at all from the board for this long while a move runs, a command waits for its reply,
   * or (when polling) the link is idle = the board stopped answering (firmware hung, USB-serial
   * adapter stuck, TX wire off): the run ends, the commands fail, the session is abandoned (see
   * `watchRun`). Default 3000 ms, 0 = never. Why 3 s: a live board answers each poll (`pollMs`, 200 ms) within
   * a few ms, even when noise garbles the reply, but a poll lost on its way (noise made its `?` an
   * ordinary character) is asked again only after 1000 ms (see poll): one lost poll leaves a gap
   * of about 1.2 s, two in a row about 2.2 s. Under 1% byte noise the fault tests' runs (seeds
   * 1..7) showed gaps up to 2.0 s. Past half the limit the watch also asks itself (`probe`, every
   * check), so a live board gets several more chances; 3 s clears all that with a margin (and a
   * page whose timers a background tab slows to 1 Hz), while a dead board is still reported
   * within about 3 s. Keep it well above `pollMs` and that 1000 ms.
   */
  readonly silenceMs?: number;
}

export interface SessionEvents {
  status?(s: StatusReport): void;
  message?(text: string): void;
  alarm?(code: number, text: string): void;
  /**
   * The board reset mid-session (the banner was seen again); `expected` when the host reset it
   * (expectReset, the page's Reset board).
   */
  reset?(banner: Banner | null, expected: boolean): void;
  closed?(reason: string): void;
  /** Every line on the wire, both ways (for a console): 'out' as sent, 'in' as received. */
  traffic?(dir: 'in' | 'out', text: string): void;
}

type Phase = 'new' | 'banner' | 'ready' | 'closed';

/**
 * The session: the transport's one reader and one writer, and the facade over its three parts
 * (the line window, liveness, the board lifecycle), which it routes each received line to.
 */
export class ProtocolSession {
  readonly stats: SessionStats = { linesSent: 0, rejected: 0, resent: 0, corrupt: 0 };
  /** The session's time source (its timers, `lastByteAt`); the streamer's clock too. */
  readonly clock: Clock;
  private readonly splitter: LineSplitter;
  private phase: Phase = 'new';
  private lastStatus_: StatusReport | null = null;
  private writeChain: Promise<void> = Promise.resolve();
  private readonly unsubscribe: (() => void)[] = [];
  private closeReason: string | null = null;
  private readonly window: LineWindow;
  private readonly liveness: Liveness;
  private readonly board: BoardLifecycle;

  constructor(
    private readonly transport: ByteTransport,
    private readonly events: SessionEvents = {},
    options: SessionOptions = {},
  ) {
    const clock = options.clock ?? realClock;
    this.clock = clock;
    this.board = new BoardLifecycle(
      {
        bannerTimeoutMs: options.bannerTimeoutMs ?? BANNER_TIMEOUT_MS,
        probeTimeoutMs: options.probeTimeoutMs ?? 1000,
      },
      {
        clock,
        write: (text, evenResetting) => this.writeRaw(text, false, evenResetting),
        abandon: (reason) => this.abandon(reason),
        closed: () => this.phase === 'closed',
      },
    );
    this.window = new LineWindow({
      clock,
      stats: this.stats,
      rxBytes: () => this.board.rxBytes,
      canSend: () => this.phase === 'ready' && !this.board.resetting,
      write: (framed) => {
        this.events.traffic?.('out', framed);
        this.writeRaw(framed + '\n');
      },
      lastStatus: () => this.lastStatus_,
    });
    this.liveness = new Liveness(
      {
        pollMs: options.pollMs ?? 200,
        stallMs: options.stallMs ?? 1500,
        silenceMs: options.silenceMs ?? 3000,
      },
      {
        clock,
        ready: () => this.phase === 'ready',
        resetting: () => this.board.resetting,
        write: (text) => this.writeRaw(text),
        unanswered: () => this.window.unanswered,
        pendingLines: () => this.window.size,
        lastReplyAt: () => this.window.lastReplyAt,
        silent: (quiet) => this.silent(quiet),
        probe: () => this.probe(),
      },
    );
    this.splitter = new LineSplitter((l) => this.onLine(l));
    this.unsubscribe.push(
      transport.onData((b) => {
        if (b.length) this.liveness.byte();
        this.splitter.push(b);
      }),
    );
    this.unsubscribe.push(transport.onClose((r) => this.onTransportClosed(r ?? 'the link was closed')));
  }

  get banner(): Banner | null {
    return this.board.banner;
  }

  get lastStatus(): StatusReport | null {
    return this.lastStatus_;
  }

  /**
   * When the last byte came from the board, on the session's clock: any byte, even one of a line
   * dropped for its CRC (the board is alive, the line is noisy). The session's creation before any.
   */
  get lastByteAt(): number {
    return this.liveness.lastByteAt;
  }

  /** The silence limit (SessionOptions.silenceMs): 0 = no silence watch. */
  get silenceMs(): number {
    return this.liveness.silenceMs;
  }

  get isOpen(): boolean {
    return this.phase !== 'closed';
  }

  /** The board's setpoint queue size: the banner's `queue=` (1..255), else QUEUE_SLOTS. */
  get queueSize(): number {
    return this.board.queueSize;
  }

  /** The board's receive buffer size: the banner's `rx=` (32..255), else 128. */
  get rxBytes(): number {
    return this.board.rxBytes;
  }

  /**
   * The board's joint limits as its `$L` reported them (0.01 degree), which its status reports'
   * commanded angles are then checked against; null while they are not known (before `$L` has
   * answered, while a `$L` or `$R` that may change them is under way, after a reset).
   */
  setJointLimits(limits: readonly { readonly min: number; readonly max: number }[] | null): void {
    this.board.setJointLimits(limits);
  }

  /** Bytes of sent lines not yet answered (for tests and the status panel). */
  get unansweredBytes(): number {
    return this.window.unansweredBytes;
  }

  get queuedLines(): number {
    return this.window.size;
  }

  /** Waits for the banner, checks the protocol, starts numbering (`N0 $I`) and polling. */
  async start(): Promise<Banner> {
    if (this.phase !== 'new') throw new Error('the session was already started');
    this.phase = 'banner';
    const banner = await this.board.awaitBanner(
      () => this.closeReason,
      (e) => this.window.failAll(e),
    );
    this.phase = 'ready';
    this.liveness.startWatch();
    await this.send(INFO);
    this.liveness.startPolling();
    return banner;
  }

  /**
   * Sends one command line (numbered and checksummed here) and resolves with its reply, `ok`
   * or a command error; transmission errors are resent internally. Rejects with a LinkError when
   * the link closes, the board resets or the line is cancelled.
   */
  send(body: string, owner?: object): Promise<LineReply> {
    if (this.phase === 'closed')
      return Promise.reject(new LinkError('closed', this.closeReason ?? 'the link is closed'));
    if (/[\r\n]/.test(body)) return Promise.reject(new Error('a command line cannot contain a line end'));
    this.liveness.beginWatched();
    return this.window.send(body, owner);
  }

  /**
   * Drops lines waiting to be written (of `owner` only, when given); they reject with
   * LinkError('cancelled'). Returns how many. The lines kept are renumbered so the sequence has
   * no gap: everything waiting was either never written or rejected unexecuted (a transmission
   * error), so a new number is safe. Lines already written (unanswered, or in the resend list
   * while earlier ones are still unanswered) cannot be taken back: they are marked so that they
   * are never written again (a transmission error then rejects them instead of resending them,
   * and the lines after them are renumbered), so at most the window already on the wire runs.
   */
  cancelUnsent(reason = 'cancelled', owner?: object): number {
    return this.window.cancelUnsent(reason, owner);
  }

  /**
   * A real-time byte: `?` status, `!` hold, `~` resume, `^` stop, cancel (0x18). The stop and the
   * cancel go after an LF (`\n^`, `\n\x18`): real-time bytes count only at a line start, and the
   * LF ends a partial line left by a line end lost to noise (an empty line is ignored).
   */
  realtime(cmd: RealtimeByte): void {
    if (this.phase === 'closed' || this.phase === 'new' || this.board.resetting) return;
    this.writeRaw(cmd === REALTIME.stop || cmd === REALTIME.cancel ? '\n' + cmd : cmd);
  }

  /** Asks for a status report now (unless one is outstanding). */
  poll(): void {
    this.liveness.poll();
  }

  /**
   * Asks for a status report now even if one is outstanding, after an LF (which ends a partial
   * line that would swallow the `?`): for the silence watch, when the board has been quiet too
   * long. Harmless to a live board (an empty line is ignored).
   */
  probe(): void {
    this.liveness.probe();
  }

  /**
   * Puts a run (the streamer, between its first line and its end) under the session's silence
   * watch; returns the function that takes it off. When not one byte has come from the board for
   * `silenceMs` while the run is on, `onSilent` is called with the reason (it ends the run), then
   * the session is abandoned with that reason. The watch also covers unanswered command lines and
   * the idle link on its own; a run needs this because it also waits with nothing unanswered
   * (the queue draining) and its reason says "during the move".
   */
  watchRun(onSilent: (reason: string) => void): () => void {
    return this.liveness.watchRun(onSilent);
  }

  /**
   * The host is about to reset the board (a DTR pulse: the page's Reset board). Every queued and
   * unanswered line fails with LinkError('reset', reason) at once (a reset loses them), and from
   * now until the board's banner the session writes nothing, not even polls, so the bootloader's
   * wait (BOOT_WAIT_MS) passes untouched and the firmware starts; the silence watch does not
   * count that time. The banner then resynchronises as for any reset (`N0 $I`), reported as
   * `reset(banner, true)`. No banner within `bannerTimeoutMs`: it asks with `$I` once, and after
   * `probeTimeoutMs` more the board is given up (abandon, with a reason that says no firmware
   * started). Resolves when every byte queued before the call has been written: pulse then.
   */
  expectReset(reason = 'the board was reset'): Promise<void> {
    if (this.phase !== 'ready' || this.board.resetting) return this.writeChain.catch(() => undefined);
    this.window.failAll(new LinkError('reset', reason));
    this.window.restart();
    this.liveness.reset();
    this.board.expectReset();
    return this.writeChain.catch(() => undefined);
  }

  /** True between expectReset and the board's banner. */
  get resetting(): boolean {
    return this.board.resetting;
  }

  async close(): Promise<void> {
    if (this.phase === 'closed') return;
    this.shutdown('the link was closed');
    await this.writeChain.catch(() => undefined);
    await this.transport.close();
  }

  /**
   * Gives up on a board that stopped answering: writes the stop byte (`\n^`, docs/protocol.md 4:
   * harmless to a live board, it stops a half-alive one that still hears us), and nothing after
   * it (lines and polls still queued for writing are dropped), then ends the session as when the
   * link closes by itself: every line fails with LinkError('closed') and `closed(reason)` is
   * reported at once. The transport is closed `closeAfterMs` later, not at once: closing a port
   * can discard what is still on its way out (an adapter's buffer, a USB latency timer of up to
   * 16 ms), and a write not done by then (a stuck adapter) is not waited for.
   */
  abandon(reason: string, closeAfterMs = 250): void {
    if (this.phase === 'closed') return;
    if (this.phase !== 'new') this.writeRaw('\n^', true);
    this.shutdown(reason);
    this.clock.setTimeout(() => void this.transport.close().catch(() => undefined), closeAfterMs);
    this.events.closed?.(reason);
  }

  // ------------------------------------------------------------------ internals

  /**
   * Queues a write; once the session is closed only `evenClosed` ones (abandon's stop) go out,
   * and while the board resets (expectReset) only `evenResetting` ones (its `$I` probe).
   */
  private writeRaw(text: string, evenClosed = false, evenResetting = false): void {
    const bytes = asciiBytes(text);
    this.writeChain = this.writeChain
      .then(() =>
        (this.phase === 'closed' && !evenClosed) || (this.board.resetting && !evenResetting && !evenClosed)
          ? undefined
          : this.transport.write(bytes),
      )
      .catch((e: unknown) => {
        this.onTransportClosed(`writing to the board failed (${e instanceof Error ? e.message : String(e)})`);
      });
  }

  private onLine(line: string): void {
    let r = parseReply(line);
    this.events.traffic?.('in', line);
    // Bytes garbled by the reset (bootloader noise) may precede the banner on its line.
    const at = line.indexOf('Arm3R ');
    if (r.kind === 'corrupt' && at > 0) r = parseReply(line.slice(at));
    const early = this.phase === 'banner' || this.phase === 'new';
    if (r.kind === 'corrupt') {
      this.stats.corrupt++;
      if (early) this.board.heardCorrupt(line);
      return;
    }
    if (early) {
      this.board.hear(line, r);
      return;
    }
    if (this.phase !== 'ready') return;
    if (this.board.resetting && r.kind === 'data' && r.tag === 'INFO') {
      const b = parseBanner(r.text);
      if (b) {
        this.boardReset(b);
        return;
      }
    }
    if (this.board.resetting && r.kind !== 'banner') return; // the old firmware's last words
    const bad =
      r.kind === 'status'
        ? statusFault(r, this.board.bounds())
        : r.kind === 'ok'
          ? okFault(r, this.board.bounds())
          : null;
    if (bad) {
      this.fault(bad);
      return;
    }
    switch (r.kind) {
      case 'banner':
        this.boardReset(r);
        return;
      case 'status':
        this.liveness.statusArrived();
        this.lastStatus_ = r;
        // Expecting N0 after N0 was answered: the board reset and its banner was lost.
        if (this.window.expectsN0AfterReset(r.next, false)) {
          this.boardReset(null);
          return;
        }
        // A lost reply stalls the count; a status with an empty receive buffer settles it.
        if (this.liveness.settlesStall(r, this.board.rxBytes)) {
          this.liveness.replied();
          this.window.settleStall(r);
        }
        this.events.status?.(r);
        return;
      case 'alarm':
        this.events.alarm?.(r.code, r.text);
        return;
      case 'message':
        this.window.message(`[MSG:${r.text}]`);
        this.events.message?.(r.text);
        return;
      case 'data': {
        const impossible = this.window.data(`[${r.tag}:${r.text}]`);
        if (impossible) this.fault(impossible);
        return;
      }
      case 'ok':
        if (r.n !== null) this.liveness.replied();
        this.window.ok(r);
        return;
      case 'error':
        if (r.n === null) return;
        this.liveness.replied();
        // Expecting N0 while none of our unanswered lines is N0: the board reset and its banner was
        // lost (noise). Resending would only be rejected again.
        if (r.resend && this.window.expectsN0AfterReset(r.n, true)) {
          this.stats.rejected++;
          this.boardReset(null);
          return;
        }
        this.window.error(r);
        return;
      default:
        return;
    }
  }

  private boardReset(banner: Banner | null): void {
    const expected = this.board.reset(banner);
    this.window.failAll(new LinkError('reset', 'the board reset'));
    this.window.restart();
    this.liveness.reset();
    // Resynchronise: numbering starts again at N0 (before the listener sends anything).
    this.send(INFO).catch(() => undefined);
    this.events.reset?.(banner, expected);
  }

  /** The board went silent (see Liveness): end the runs, fail the lines, abandon the link. */
  private silent(quiet: number): void {
    const head = `the board stopped answering: nothing was received from it for ${(quiet / 1000).toFixed(1)} s`;
    const tail = 'check the USB cable and the board’s power, then connect again (that resets the board)';
    const pending = this.window.pending();
    const waitingFor = (e: PendingLine) => `${head} while waiting for the reply to \`${e.body}\``;
    const reason = this.liveness.running
      ? `${head} during the move. The move was abandoned and a stop was sent; ${tail}`
      : pending.length
        ? `${waitingFor(pending[0]!)}. A stop was sent and the link closed; ${tail}`
        : `${head} while idle (a live board answers every status poll). A stop was sent and the link closed; ${tail}`;
    this.giveUp(reason, (e) => new LinkError('timeout', `${waitingFor(e)}; ${tail}`));
  }

  /**
   * The board sent a line it cannot have sent (see the header, "Impossible reports"): `what`
   * names the field, the value and what is allowed. Nothing it says can be trusted any more, so
   * nothing more is sent but the stop byte, and the link closes (abandon), with a reason that
   * says so; connecting again resets the board.
   */
  private fault(what: string): void {
    const reason =
      `the board sent a report it cannot have sent (${what}), so its word about the arm cannot be trusted. ` +
      'A stop was sent, nothing more, and the link closed; connect again (that resets the board), and if it happens again, install the firmware again';
    this.giveUp(reason, () => new LinkError('bad-report', reason));
  }

  /** Ends the runs and fails every pending line (each with its error), then abandons the link. */
  private giveUp(reason: string, lineError: (e: PendingLine) => Error): void {
    this.liveness.endRuns(reason);
    this.window.failAll(lineError, true);
    this.abandon(reason);
  }

  private shutdown(reason: string): void {
    if (this.phase === 'closed') return;
    this.phase = 'closed';
    this.closeReason = reason;
    this.liveness.stop();
    this.board.shutdown();
    for (const u of this.unsubscribe.splice(0)) u();
    this.window.failAll(new LinkError('closed', reason));
  }

  private onTransportClosed(reason: string): void {
    if (this.phase === 'closed') return;
    this.shutdown(reason);
    this.events.closed?.(reason);
  }
}
