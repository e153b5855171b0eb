/**
 * The protocol session: one conversation with the Arm3R firmware over a ByteTransport
 * (docs/protocol.md). It owns the transport's only reader (a LineSplitter) and its only writer
 * (a queue: one write at a time, in order), and implements the host's side of the rules:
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
  DATA_BYTES_MAX,
  DATA_LINES_MAX,
  QUEUE_SLOTS,
  WIRE_RANGE,
  capSize,
  commandBody,
  info,
  okFault,
  statusFault,
  frameLine,
  parseBanner,
  PROTOCOL_VERSION,
  parseReply,
  REALTIME,
  type Banner,
  type RealtimeByte,
  type Reply,
  type StatusReport,
} from '../protocol';
import { realClock, type Clock } from '../clock';

/** `$I`: the probe and the first numbered line after a banner. */
const INFO = commandBody(info());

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

export type LinkErrorKind =
  'closed' | 'reset' | 'timeout' | 'cancelled' | 'protocol' | 'no-banner' | 'bad-report';

/**
 * A line that could not be answered (the link closed, the board reset, ...), or a session that
 * could not start: 'no-banner' (nothing announced itself as the Arm3R firmware: another sketch,
 * an empty board; `heard` holds what came instead) or 'protocol' (`banner` is the board's).
 * 'bad-report': the board sent a line it cannot have sent (ProtocolSession, "Impossible reports").
 */
export class LinkError extends Error {
  constructor(
    readonly kind: LinkErrorKind,
    message: string,
    readonly detail: { readonly banner?: Banner; readonly heard?: readonly string[] } = {},
  ) {
    super(message);
    this.name = 'LinkError';
  }
}

/** The answer to one line: `ok` or a command error, with the data lines printed before it. */
export interface LineReply {
  readonly ok: boolean;
  /** The numbered line as sent (without line end). */
  readonly line: string;
  readonly reply: Extract<Reply, { kind: 'ok' } | { kind: 'error' }>;
  /** `[...]` lines received before the reply (data and messages), without CRC. */
  readonly data: readonly string[];
  /**
   * True when the reply itself was lost and the line is known accepted from a later reply (rule 3)
   * or a status report; q and r are then the last status report's, not the reply's.
   */
  readonly inferred?: boolean;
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

export interface SessionStats {
  /** Lines written (first sends and resends). */
  linesSent: number;
  /** Error replies received (transmission and command). */
  rejected: number;
  /** Lines written again after a transmission error or a stall. */
  resent: number;
  /** Received lines dropped because their CRC was wrong. */
  corrupt: number;
}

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

type Phase = 'new' | 'banner' | 'ready' | 'closed';

export class ProtocolSession {
  readonly stats: SessionStats = { linesSent: 0, rejected: 0, resent: 0, corrupt: 0 };
  /** The session's time source (its timers, `lastByteAt`); the streamer's silence watch uses it. */
  readonly clock: Clock;
  private readonly opts: Required<Omit<SessionOptions, 'clock'>>;
  private readonly splitter: LineSplitter;
  private phase: Phase = 'new';
  private banner_: Banner | null = null;
  private rxSize = 128;
  private queueSize_ = QUEUE_SLOTS;
  /** The board's joint limits (`$L`), once the connection has them (setJointLimits). */
  private jointLimits: readonly { readonly min: number; readonly max: number }[] | null = null;
  private nextN = 0;
  private waiting: Entry[] = [];
  private inflight: Entry[] = [];
  private inflightBytes = 0;
  private retry: Entry[] = [];
  private resending = false;
  private writeChain: Promise<void> = Promise.resolve();
  private lastReplyAt = 0;
  /** The one LF of the current stall has been sent (see poll). */
  private stallLfSent = false;
  private statusOutstandingSince: number | null = null;
  private pollTimer: unknown = null;
  private lastStatus_: StatusReport | null = null;
  private earlyBanner: Banner | null = null;
  private bannerWaiter: ((b: Banner | null) => void) | null = null;
  private heard: string[] = [];
  private readonly unsubscribe: (() => void)[] = [];
  private closeReason: string | null = null;
  private lastByteAt_: number;
  /** Runs covered by the silence watch (watchRun): each is told when the board went silent. */
  private readonly runs = new Set<(reason: string) => void>();
  private watchTimer: unknown = null;
  /** The silence count starts here at the earliest (watch start, a page stall, new work). */
  private quietFrom = 0;
  private lastCheck = 0;
  /** The host reset the board (expectReset) and its banner has not come yet. */
  private resetWait: { timer: unknown; probed: boolean } | null = null;

  constructor(
    private readonly transport: ByteTransport,
    private readonly events: SessionEvents = {},
    options: SessionOptions = {},
  ) {
    this.clock = options.clock ?? realClock;
    this.opts = {
      bannerTimeoutMs: options.bannerTimeoutMs ?? BANNER_TIMEOUT_MS,
      probeTimeoutMs: options.probeTimeoutMs ?? 1000,
      pollMs: options.pollMs ?? 200,
      stallMs: options.stallMs ?? 1500,
      silenceMs: options.silenceMs ?? 3000,
    };
    if (!(this.opts.silenceMs >= 0))
      throw new RangeError(`silenceMs must be 0 or more, got ${this.opts.silenceMs}`);
    this.lastByteAt_ = this.clock.now();
    this.splitter = new LineSplitter((l) => this.onLine(l));
    this.unsubscribe.push(
      transport.onData((b) => {
        if (b.length) this.lastByteAt_ = this.clock.now();
        this.splitter.push(b);
      }),
    );
    this.unsubscribe.push(transport.onClose((r) => this.onTransportClosed(r ?? 'the link was closed')));
  }

  get banner(): Banner | null {
    return this.banner_;
  }

  get lastStatus(): StatusReport | null {
    return this.lastStatus_;
  }

  /**
   * When the last byte came from the board, on the session's clock: any byte, even one of a line
   * dropped for its CRC (the board is alive, the line is noisy). The session's creation before any.
   */
  get lastByteAt(): number {
    return this.lastByteAt_;
  }

  /** The silence limit (SessionOptions.silenceMs): 0 = no silence watch. */
  get silenceMs(): number {
    return this.opts.silenceMs;
  }

  get isOpen(): boolean {
    return this.phase !== 'closed';
  }

  /** The board's setpoint queue size: the banner's `queue=` (1..255), else QUEUE_SLOTS. */
  get queueSize(): number {
    return this.queueSize_;
  }

  /** The board's receive buffer size: the banner's `rx=` (32..255), else 128. */
  get rxBytes(): number {
    return this.rxSize;
  }

  /**
   * The board's joint limits as its `$L` reported them (0.01 degree), which its status reports'
   * commanded angles are then checked against; null while they are not known (before `$L` has
   * answered, while a `$L` or `$R` that may change them is under way, after a reset).
   */
  setJointLimits(limits: readonly { readonly min: number; readonly max: number }[] | null): void {
    this.jointLimits = limits ? limits.map((l) => ({ min: l.min, max: l.max })) : null;
  }

  /** Bytes of sent lines not yet answered (for tests and the status panel). */
  get unansweredBytes(): number {
    return this.inflightBytes;
  }

  get queuedLines(): number {
    return this.waiting.length + this.inflight.length + this.retry.length;
  }

  /** Waits for the banner, checks the protocol, starts numbering (`N0 $I`) and polling. */
  async start(): Promise<Banner> {
    if (this.phase !== 'new') throw new Error('the session was already started');
    this.phase = 'banner';
    let banner = await this.waitBanner(this.opts.bannerTimeoutMs);
    if (!banner && !this.closedNow()) {
      // A board that did not reset on open (or a banner lost to noise): ask.
      this.writeRaw(`\n${INFO}\n`);
      banner = await this.waitBanner(this.opts.probeTimeoutMs);
    }
    if (this.closedNow()) throw new LinkError('closed', this.closeReason ?? 'the link closed');
    if (!banner) {
      const total = ((this.opts.bannerTimeoutMs + this.opts.probeTimeoutMs) / 1000).toFixed(1);
      const heard = this.heard.filter((l) => l.trim()).slice(0, 2);
      const what = heard.length
        ? `it sent “${heard.join(' / ').slice(0, 80)}”, which is not the Arm3R firmware (or the baud rate is not 115200)`
        : 'nothing was received';
      this.failAll(new LinkError('no-banner', 'no banner'));
      throw new LinkError(
        'no-banner',
        `The board did not announce itself within ${total} s: ${what}. ` +
          'If it is a Mega 2560 without the Arm3R firmware (new, or running another sketch), install the firmware; else check that no other program (the Arduino IDE’s Serial Monitor) holds the port, then connect again.',
        { heard },
      );
    }
    if (banner.protocol !== PROTOCOL_VERSION) {
      throw new LinkError(
        'protocol',
        `The board runs ${banner.name} ${banner.version} speaking protocol ${banner.protocol}; this page speaks protocol ${PROTOCOL_VERSION}. ` +
          (banner.protocol < PROTOCOL_VERSION
            ? 'Its firmware is older than this page: update it (install the firmware this page ships).'
            : 'This page is older than the board’s firmware: open the Arm3R page that came with that firmware.'),
        { banner },
      );
    }
    this.adopt(banner);
    this.phase = 'ready';
    this.startWatch();
    await this.send(INFO);
    this.startPolling();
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
    this.beginWatched();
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
    for (const e of [...this.inflight, ...this.retry])
      if (owner === undefined || e.owner === owner) e.cancelled ??= reason;
    if (!this.waiting.length) return 0;
    const start = this.waiting[0]!.n;
    const dropped = this.waiting.filter((e) => owner === undefined || e.owner === owner);
    if (!dropped.length) return 0;
    this.waiting = this.waiting.filter((e) => !dropped.includes(e));
    this.waiting.forEach((e, i) => {
      e.n = start + i;
      e.framed = frameLine(e.n, e.body);
      e.bytes = e.framed.length + 1;
    });
    this.nextN = start + this.waiting.length;
    for (const e of dropped) e.reject(new LinkError('cancelled', reason));
    this.pump();
    return dropped.length;
  }

  /**
   * A real-time byte: `?` status, `!` hold, `~` resume, `^` stop, cancel (0x18). The stop and the
   * cancel go after an LF (`\n^`, `\n\x18`): real-time bytes count only at a line start, and the
   * LF ends a partial line left by a line end lost to noise (an empty line is ignored).
   */
  realtime(cmd: RealtimeByte): void {
    if (this.phase === 'closed' || this.phase === 'new' || this.resetWait) return;
    this.writeRaw(cmd === REALTIME.stop || cmd === REALTIME.cancel ? '\n' + cmd : cmd);
  }

  /** Asks for a status report now (unless one is outstanding). */
  poll(): void {
    if (this.phase !== 'ready' || this.resetWait) return;
    const now = this.clock.now();
    if (this.statusOutstandingSince !== null && now - this.statusOutstandingSince < 1000) return;
    // Real-time bytes count only at a line start, so a partial line in the firmware swallows every
    // '?': one left by a line end lost to noise (stalled with lines unanswered), or one begun by a
    // '?' that noise turned into a printable character (the last poll went unanswered). An LF
    // first ends it (an empty line is ignored; a partial one gets its error reply): once per
    // stall, and after each unanswered poll.
    const lostPoll = this.statusOutstandingSince !== null;
    const stalled = this.inflight.length > 0 && now - this.lastReplyAt >= this.opts.stallMs;
    this.statusOutstandingSince = now;
    this.writeRaw((stalled && !this.stallLfSent) || lostPoll ? '\n?' : '?');
    if (stalled) this.stallLfSent = true;
  }

  /**
   * Asks for a status report now even if one is outstanding, after an LF (which ends a partial
   * line that would swallow the `?`): for the silence watch, when the board has been quiet too
   * long. Harmless to a live board (an empty line is ignored).
   */
  probe(): void {
    if (this.phase !== 'ready' || this.resetWait) return;
    this.statusOutstandingSince ??= this.clock.now();
    this.writeRaw('\n?');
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
    this.beginWatched();
    const f = (reason: string) => onSilent(reason);
    this.runs.add(f);
    return () => void this.runs.delete(f);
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
    if (this.phase !== 'ready' || this.resetWait) return this.writeChain.catch(() => undefined);
    this.failAll(new LinkError('reset', reason));
    this.jointLimits = null;
    this.nextN = 0;
    this.statusOutstandingSince = null;
    const wait = { timer: null as unknown, probed: false };
    this.resetWait = wait;
    const overdue = () => {
      if (this.resetWait !== wait) return;
      if (!wait.probed) {
        wait.probed = true;
        this.writeRaw(`\n${INFO}\n`, false, true);
        wait.timer = this.clock.setTimeout(overdue, this.opts.probeTimeoutMs);
        return;
      }
      this.resetWait = null;
      const total = ((this.opts.bannerTimeoutMs + this.opts.probeTimeoutMs) / 1000).toFixed(1);
      this.abandon(
        `the board did not start again after the reset: no Arm3R banner within ${total} s (an empty board, or one running another program). Install the Arm3R firmware, or check the cable and connect again`,
      );
    };
    wait.timer = this.clock.setTimeout(overdue, this.opts.bannerTimeoutMs);
    return this.writeChain.catch(() => undefined);
  }

  /** True between expectReset and the board's banner. */
  get resetting(): boolean {
    return this.resetWait !== null;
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

  /** Read through a call so TypeScript does not narrow the phase across awaits. */
  private closedNow(): boolean {
    return this.phase === 'closed';
  }

  private adopt(banner: Banner): void {
    this.banner_ = banner;
    // The firmware reports free receive bytes as a uint8, so its buffer is at most 255 bytes.
    const rx = capSize(banner, 'rx', 32, WIRE_RANGE.u8[1]);
    this.rxSize = rx ?? 128;
    // Free slots are a uint8 too.
    this.queueSize_ = capSize(banner, 'queue', 1, WIRE_RANGE.u8[1]) ?? QUEUE_SLOTS;
  }

  private waitBanner(ms: number): Promise<Banner | null> {
    const early = this.earlyBanner;
    this.earlyBanner = null;
    if (early) return Promise.resolve(early);
    return new Promise((resolve) => {
      const t = this.clock.setTimeout(() => {
        this.bannerWaiter = null;
        resolve(null);
      }, ms);
      this.bannerWaiter = (b) => {
        this.clock.clearTimeout(t);
        this.bannerWaiter = null;
        resolve(b);
      };
      if (this.phase === 'closed') {
        this.clock.clearTimeout(t);
        resolve(null);
      }
    });
  }

  /**
   * Queues a write; once the session is closed only `evenClosed` ones (abandon's stop) go out,
   * and while the board resets (expectReset) only `evenResetting` ones (its `$I` probe).
   */
  private writeRaw(text: string, evenClosed = false, evenResetting = false): void {
    const bytes = asciiBytes(text);
    this.writeChain = this.writeChain
      .then(() =>
        (this.phase === 'closed' && !evenClosed) || (this.resetWait && !evenResetting && !evenClosed)
          ? undefined
          : this.transport.write(bytes),
      )
      .catch((e: unknown) => {
        this.onTransportClosed(`writing to the board failed (${e instanceof Error ? e.message : String(e)})`);
      });
  }

  private pump(): void {
    if (this.phase !== 'ready' || this.resending || this.resetWait) return;
    while (this.waiting.length) {
      const e = this.waiting[0]!;
      if (this.inflight.length && this.inflightBytes + e.bytes > this.rxSize) break;
      this.waiting.shift();
      if (e.sent) this.stats.resent++;
      e.sent = true;
      this.stats.linesSent++;
      if (this.inflight.length === 0) this.lastReplyAt = this.clock.now();
      this.inflight.push(e);
      this.inflightBytes += e.bytes;
      this.events.traffic?.('out', e.framed);
      this.writeRaw(e.framed + '\n');
    }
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
      const q = this.lastStatus_?.q ?? 0;
      const r = this.lastStatus_?.r ?? 0;
      e.resolve({
        ok: true,
        line: e.framed,
        reply: { kind: 'ok', n: e.n, q, r },
        data: e.data,
        inferred: true,
      });
    }
  }

  private onLine(line: string): void {
    let r = parseReply(line);
    this.events.traffic?.('in', line);
    // Bytes garbled by the reset (bootloader noise) may precede the banner on its line.
    const at = line.indexOf('Arm3R ');
    if (r.kind === 'corrupt' && at > 0) r = parseReply(line.slice(at));
    if (r.kind === 'corrupt') {
      this.stats.corrupt++;
      if (this.phase === 'banner' || this.phase === 'new') this.heard.push(line);
      return;
    }
    if (this.phase === 'banner' || this.phase === 'new') {
      const b = r.kind === 'banner' ? r : r.kind === 'data' && r.tag === 'INFO' ? parseBanner(r.text) : null;
      if (b) {
        if (this.bannerWaiter) this.bannerWaiter(b);
        else this.earlyBanner = b;
      } else this.heard.push(line);
      return;
    }
    if (this.phase !== 'ready') return;
    if (this.resetWait && r.kind === 'data' && r.tag === 'INFO') {
      const b = parseBanner(r.text);
      if (b) {
        this.boardReset(b);
        return;
      }
    }
    if (this.resetWait && r.kind !== 'banner') return; // the old firmware's last words
    const bounds = () => ({ queue: this.queueSize_, rx: this.rxSize, limits: this.jointLimits });
    const bad =
      r.kind === 'status' ? statusFault(r, bounds()) : r.kind === 'ok' ? okFault(r, bounds()) : null;
    if (bad) {
      this.fault(bad);
      return;
    }
    switch (r.kind) {
      case 'banner':
        this.boardReset(r);
        return;
      case 'status':
        this.statusOutstandingSince = null;
        this.lastStatus_ = r;
        // Expecting N0 after N0 was answered: the board reset and its banner was lost.
        if (
          r.next === 0 &&
          this.nextN > 1 &&
          ![...this.inflight, ...this.retry, ...this.waiting].some((e) => e.n === 0)
        ) {
          this.boardReset(null);
          return;
        }
        this.checkStall(r);
        this.events.status?.(r);
        return;
      case 'alarm':
        this.events.alarm?.(r.code, r.text);
        return;
      case 'message': {
        // Messages are pushed (hold, resume, ...), as many as the host's real-time bytes ask
        // for: kept with the reply up to the caps, not counted as the command's data.
        const e = this.inflight[0];
        const line = `[MSG:${r.text}]`;
        if (e && e.data.length < DATA_LINES_MAX && e.dataBytes + line.length <= DATA_BYTES_MAX) {
          e.data.push(line);
          e.dataBytes += line.length;
        }
        this.events.message?.(r.text);
        return;
      }
      case 'data': {
        const e = this.inflight[0];
        if (!e) return;
        const line = `[${r.tag}:${r.text}]`;
        const count = e.data.filter((d) => !d.startsWith('[MSG:')).length + 1;
        if (count > DATA_LINES_MAX || e.dataBytes + line.length > DATA_BYTES_MAX) {
          this.fault(
            `${count > DATA_LINES_MAX ? `${count} data lines` : `${e.dataBytes + line.length} bytes of data lines`} ` +
              `before the reply to \`${e.body}\` (allowed: at most ${DATA_LINES_MAX} lines and ${DATA_BYTES_MAX} bytes; no command prints more than 10)`,
          );
          return;
        }
        e.data.push(line);
        e.dataBytes += line.length;
        return;
      }
      case 'ok':
        this.onOk(r);
        return;
      case 'error':
        this.onError(r);
        return;
      default:
        return;
    }
  }

  private onOk(r: Extract<Reply, { kind: 'ok' }>): void {
    if (r.n === null) return; // not ours: every line this session sends is numbered
    this.lastReplyAt = this.clock.now();
    this.stallLfSent = false;
    const e = this.inflight.find((x) => x.n === r.n);
    if (!e) return;
    this.acceptBelow(r.n);
    this.take(e);
    e.resolve({ ok: true, line: e.framed, reply: r, data: e.data });
    this.afterReply();
  }

  private onError(r: Extract<Reply, { kind: 'error' }>): void {
    if (r.n === null) return;
    this.lastReplyAt = this.clock.now();
    this.stallLfSent = false;
    this.stats.rejected++;
    if (r.resend) {
      // Expecting N0 while none of our unanswered lines is N0: the board reset and its banner was
      // lost (noise). Resending would only be rejected again.
      if (
        r.n === 0 &&
        this.nextN > 1 &&
        this.inflight.every((e) => e.n > 0) &&
        this.retry.every((e) => e.n > 0)
      ) {
        this.boardReset(null);
        return;
      }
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
        this.waiting.forEach((e, i) => {
          e.n = start + i;
          e.framed = frameLine(e.n, e.body);
          e.bytes = e.framed.length + 1;
        });
        this.nextN = start + this.waiting.length;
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

  /** A lost reply stalls the count; a status with an empty receive buffer settles it. */
  private checkStall(s: StatusReport): void {
    if (!this.inflight.length || this.clock.now() - this.lastReplyAt < this.opts.stallMs) return;
    if (s.r < this.rxSize) return; // the firmware still holds bytes (a line waiting for the queue)
    this.acceptBelow(s.next);
    this.retry.push(...this.inflight.splice(0));
    this.inflightBytes = 0;
    this.resending = true;
    this.lastReplyAt = this.clock.now();
    this.stallLfSent = false;
    this.afterReply();
  }

  private boardReset(banner: Banner | null): void {
    const expected = this.resetWait !== null;
    if (this.resetWait) this.clock.clearTimeout(this.resetWait.timer);
    this.resetWait = null;
    if (banner) this.adopt(banner);
    // Settings not saved are gone with the reset: its limits are asked again (the connection).
    this.jointLimits = null;
    this.failAll(new LinkError('reset', 'the board reset'));
    this.nextN = 0;
    this.statusOutstandingSince = null;
    // Resynchronise: numbering starts again at N0 (before the listener sends anything).
    this.send(INFO).catch(() => undefined);
    this.events.reset?.(banner, expected);
  }

  private failAll(err: Error): void {
    const all = [...this.inflight, ...this.retry, ...this.waiting];
    this.inflight = [];
    this.retry = [];
    this.waiting = [];
    this.inflightBytes = 0;
    this.resending = false;
    for (const e of all) e.reject(err);
  }

  /** Is anything waiting for the board (so that its silence matters)? */
  private watched(): boolean {
    return (
      this.opts.pollMs > 0 ||
      this.runs.size > 0 ||
      this.inflight.length + this.retry.length + this.waiting.length > 0
    );
  }

  /** New work after nothing was watched (no polling): its silence counts from now, not before. */
  private beginWatched(): void {
    if (!this.watched()) this.quietFrom = Math.max(this.quietFrom, this.clock.now());
  }

  /**
   * The silence watch, from `ready` to the end: every `tick` it compares the time since the last
   * byte (or since `quietFrom`) with `silenceMs`. Past half the limit each check also asks for a
   * status report itself (`\n?`), in case noise swallowed the polls: a live board then gets
   * several more chances to answer, a dead one changes nothing. A check that runs far later than
   * asked means this page itself was stalled (a busy main thread, a throttled background tab):
   * bytes may be waiting undelivered, so the count restarts there instead of blaming the board.
   */
  private startWatch(): void {
    const limit = this.opts.silenceMs;
    if (!limit) return;
    const tick = Math.max(20, Math.min(250, limit / 8));
    const now0 = this.clock.now();
    this.quietFrom = Math.max(this.quietFrom, now0);
    this.lastCheck = now0;
    const check = () => {
      this.watchTimer = null;
      if (this.phase !== 'ready') return;
      const t = this.clock.now();
      if (t - this.lastCheck > tick + limit / 2) this.quietFrom = t;
      this.lastCheck = t;
      if (!this.watched() || this.resetWait) this.quietFrom = t;
      else {
        const quiet = t - Math.max(this.lastByteAt_, this.quietFrom);
        if (quiet >= limit) {
          this.silent(quiet);
          return;
        }
        if (quiet >= limit / 2) this.probe();
      }
      this.watchTimer = this.clock.setTimeout(check, tick);
    };
    this.watchTimer = this.clock.setTimeout(check, tick);
  }

  /** The board went silent (see startWatch): end the runs, fail the lines, abandon the link. */
  private silent(quiet: number): void {
    const head = `the board stopped answering: nothing was received from it for ${(quiet / 1000).toFixed(1)} s`;
    const tail = 'check the USB cable and the board’s power, then connect again (that resets the board)';
    const pending = [...this.inflight, ...this.retry, ...this.waiting].sort((a, b) => a.n - b.n);
    const waitingFor = (e: Entry) => `${head} while waiting for the reply to \`${e.body}\``;
    const reason = this.runs.size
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
  private giveUp(reason: string, lineError: (e: Entry) => Error): void {
    const pending = [...this.inflight, ...this.retry, ...this.waiting].sort((a, b) => a.n - b.n);
    for (const r of [...this.runs]) r(reason);
    this.runs.clear();
    this.inflight = [];
    this.retry = [];
    this.waiting = [];
    this.inflightBytes = 0;
    this.resending = false;
    for (const e of pending) e.reject(lineError(e));
    this.abandon(reason);
  }

  private startPolling(): void {
    if (!this.opts.pollMs) return;
    const loop = () => {
      if (this.phase !== 'ready') return;
      this.poll();
      this.pollTimer = this.clock.setTimeout(loop, this.opts.pollMs);
    };
    loop();
  }

  private shutdown(reason: string): void {
    if (this.phase === 'closed') return;
    this.phase = 'closed';
    this.closeReason = reason;
    if (this.pollTimer !== null) this.clock.clearTimeout(this.pollTimer);
    if (this.watchTimer !== null) this.clock.clearTimeout(this.watchTimer);
    if (this.resetWait) this.clock.clearTimeout(this.resetWait.timer);
    this.resetWait = null;
    this.runs.clear();
    this.bannerWaiter?.(null);
    for (const u of this.unsubscribe.splice(0)) u();
    this.failAll(new LinkError('closed', reason));
  }

  private onTransportClosed(reason: string): void {
    if (this.phase === 'closed') return;
    this.shutdown(reason);
    this.events.closed?.(reason);
  }
}
