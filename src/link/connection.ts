/**
 * SerialLinkConnection: the Connection the page drives when the arm is the Arm3R firmware at the
 * other end of a byte link (Web Serial to a real board, or the Virtual Arduino). The transport is
 * given as a function that opens it, so the same code path serves every link.
 *
 * Radians in the interface, 0.01 degree on the wire (units.ts). Status comes from the firmware's
 * status reports (polled at 5 Hz by the session): `C:` is the commanded pose, `F:` the measured
 * (potentiometer feedback) pose the page traces against the command.
 */
import type { ArmModel, JointVector } from '../arm/model';
import { outsideLimits } from '../arm/limits';
import type {
  CalibrationAccess,
  Connection,
  FirmwareInfo,
  LinkState,
  LinkStatus,
  MotionPlan,
  PenState,
  RunOptions,
  RunResult,
  SerialDetails,
} from '../connection/types';
import { ESTOP_MESSAGE } from '../connection/types';
import type { ByteTransport } from './transport';
import { LinkError, ProtocolSession, type SessionOptions, type SessionStats } from './session';
import { checkWireJoints, jointsToWire, type WireLimit } from './units';
import { boardCalibration } from './board-calibration';
import { linkStatusOf } from './link-status';
import {
  QUEUE_SLOTS,
  RX_BUFFER_BYTES,
  clearFault,
  commandBody,
  enable,
  getLimits,
  move,
  parseLimitData,
  penDown,
  penUp,
  type Banner,
  type StatusReport,
} from '../protocol';

export interface SerialLinkOptions {
  readonly kind: 'webserial' | 'virtual-arduino';
  readonly label: string;
  /** Opens the byte link; rejects with an Error whose message tells the user what to do. */
  readonly openTransport: () => Promise<ByteTransport>;
  readonly session?: SessionOptions;
  /** Speed of moveTo (`M`), 0.01 deg/s (default 6000 = 60 deg/s; capped by the board's vmax). */
  readonly moveSpeed?: number;
  /** The arm model the page plans for (see setArm); none: only the board's limits apply. */
  readonly arm?: ArmModel;
  /**
   * Resets the board as the host can (Web Serial: a DTR pulse through setSignals; the Virtual
   * Arduino: its reset line), for Reset board. None: the board cannot be reset from the page.
   */
  readonly resetBoard?: () => Promise<void>;
}

/**
 * The streamer (streamer.ts), fetched when a link first opens rather than with the page: a page
 * that never connects a board does not load it, and a run finds it loaded (a failed fetch is
 * tried again at the next open or run).
 */
let streamer: Promise<typeof import('./streamer')> | null = null;
const loadStreamer = () =>
  (streamer ??= import('./streamer').catch((e: unknown) => {
    streamer = null;
    throw e;
  }));

/** The default limits (docs/protocol.md 5.4), used until `$L` answers. */
const DEFAULT_LIMITS: readonly WireLimit[] = [
  { min: 0, max: 18000, vmax: 20000 },
  { min: -12000, max: 0, vmax: 20000 },
  { min: 0, max: 15000, vmax: 20000 },
];

export class SerialLinkConnection implements Connection {
  readonly kind: 'webserial' | 'virtual-arduino';
  readonly label: string;
  private readonly options: SerialLinkOptions;
  private session_: ProtocolSession | null = null;
  private phase: 'disconnected' | 'connecting' | 'ready' = 'disconnected';
  private report: StatusReport | null = null;
  private firmware: FirmwareInfo | null = null;
  private message: string | null = null;
  private localState: LinkState | null = null;
  private limits_: WireLimit[] = DEFAULT_LIMITS.map((l) => ({ ...l }));
  private runStop: AbortController | null = null;
  /** The streamed run on the board, to cancel when a new move replaces it (see replaceRun). */
  private running: { replace: AbortController; done: Promise<RunResult> } | null = null;
  private readonly listeners = new Set<(s: LinkStatus) => void>();
  private readonly statusListeners = new Set<(s: StatusReport) => void>();
  private readonly trafficListeners = new Set<(dir: 'in' | 'out', text: string) => void>();
  private snapshot: LinkStatus | null = null;
  private opening: Promise<void> | null = null;
  private arm: ArmModel | null;
  /** The next open pulses the board's reset before waiting for its banner (resetBoard). */
  private resetOnOpen = false;
  private openFailure_: LinkError | null = null;
  /** The servos' state as last switched (setServosEnabled), until the board's next report says. */
  private servos: boolean | null = null;
  /** A calibration was written or the defaults restored, and not saved since (until a reset). */
  private calibrationUnsaved = false;
  /** Ends an open still waiting for its transport (see doOpen), or null. */
  private endOpen: (() => void) | null = null;

  constructor(options: SerialLinkOptions) {
    this.options = options;
    this.kind = options.kind;
    this.label = options.label;
    this.arm = options.arm ?? null;
  }

  /**
   * The arm the page plans for: commands outside its joint limits are refused here, before a
   * byte is sent, as well as by the board's own limits (`$L`), which stay as the board has them.
   */
  setArm(arm: ArmModel): void {
    this.arm = arm;
  }

  /** Null when q is within the arm model's limits, else a message naming the joint and range. */
  private outsideArm(q: JointVector, what: string): string | null {
    const arm = this.arm;
    if (!arm) return null;
    return outsideLimits(arm, q, what);
  }

  /** The protocol session while open (for tests). */
  get session(): ProtocolSession | null {
    return this.session_;
  }

  /** What the serial panels and the console read (Connection.serial). */
  get serial(): SerialDetails {
    return this;
  }

  /** Bytes of sent lines not yet answered. */
  get unansweredBytes(): number {
    return this.session_?.unansweredBytes ?? 0;
  }

  get limits(): readonly WireLimit[] {
    return this.limits_;
  }

  get banner(): Banner | null {
    return this.session_?.banner ?? null;
  }

  get stats(): SessionStats | null {
    return this.session_ ? { ...this.session_.stats } : null;
  }

  get lastReport(): StatusReport | null {
    return this.report;
  }

  /** Every line on the wire (both ways), for the console. */
  onTraffic(listener: (dir: 'in' | 'out', text: string) => void): () => void {
    this.trafficListeners.add(listener);
    return () => this.trafficListeners.delete(listener);
  }

  open(): Promise<void> {
    if (this.phase === 'ready') return Promise.resolve();
    if (this.opening) return this.opening;
    this.opening = this.doOpen().finally(() => {
      this.opening = null;
    });
    return this.opening;
  }

  private async doOpen(): Promise<void> {
    void loadStreamer().catch(() => undefined);
    this.phase = 'connecting';
    this.message = null;
    this.report = null;
    this.emit();
    let transport: ByteTransport;
    const reset = this.resetOnOpen;
    this.resetOnOpen = false;
    // Opening the transport can wait on a person (the browser's port chooser) or never end (a
    // headless browser has no chooser): close() meanwhile ends the open at once, and a transport
    // that opens after all is closed again.
    const opened = this.options.openTransport();
    const closed = new Promise<never>((_, reject) => {
      this.endOpen = () => reject(new Error(`${this.label}: the connection was closed before it opened.`));
    });
    try {
      transport = await Promise.race([opened, closed]);
    } catch (e) {
      void opened.then(
        (t) => t.close().catch(() => undefined),
        () => undefined,
      );
      this.fail(e);
      throw e;
    } finally {
      this.endOpen = null;
    }
    if (reset) {
      try {
        await this.options.resetBoard?.();
      } catch (e) {
        await transport.close().catch(() => undefined);
        this.fail(e);
        throw e;
      }
    }
    const session = new ProtocolSession(
      transport,
      {
        status: (s) => this.onReport(s),
        alarm: (code, text) => {
          this.message = `Alarm ${code} (${text}): the board stopped the move and holds still. Clear the fault to move again.`;
          this.runStop?.abort(`the board raised alarm ${code} (${text}) and holds still`);
          this.emit();
        },
        message: (text) => {
          if (text.startsWith('stopped')) this.localState = 'stopped';
        },
        reset: (_banner, expected) => {
          this.message = expected
            ? 'The board was reset and has started again: the arm holds its start pose.'
            : 'The board reset by itself (its start-up banner arrived in the middle of the session): any move in progress was aborted and the arm holds its start pose. Check the servo power supply (a brown-out resets the board).';
          this.runStop?.abort(
            expected
              ? 'the board was reset (Reset board); the stream was aborted'
              : 'the board reset in the middle of the move (its banner arrived again); the stream was aborted',
          );
          this.localState = null;
          // The board starts from what it stored: what was not saved is gone.
          this.calibrationUnsaved = false;
          this.servos = null;
          this.emit();
          void this.fetchLimits().catch(() => undefined);
        },
        closed: (reason) => {
          this.runStop?.abort(`the link closed: ${reason}`);
          this.session_ = null;
          this.phase = 'disconnected';
          this.report = null;
          this.message = `Disconnected: ${reason}.`;
          this.emit();
        },
        traffic: (dir, text) => {
          for (const l of [...this.trafficListeners]) l(dir, text);
        },
      },
      this.options.session,
    );
    this.session_ = session;
    try {
      const banner = await session.start();
      this.firmware = {
        name: banner.name,
        version: banner.version,
        protocol: banner.protocol,
        capabilities: banner.capList,
      };
      await this.fetchLimits();
    } catch (e) {
      await session.close().catch(() => undefined);
      this.session_ = null;
      this.fail(e);
      throw e;
    }
    this.phase = 'ready';
    this.openFailure_ = null;
    session.poll();
    this.emit();
  }

  /** Whether Reset board can work on this link. */
  get canReset(): boolean {
    return this.options.resetBoard !== undefined;
  }

  /**
   * Reset board, for a hung board: a DTR pulse (SerialLinkOptions.resetBoard). While connected,
   * the session first stops writing (ProtocolSession.expectReset: no byte may reach the
   * bootloader's wait, or it stays there), any move ends, and the link resynchronises on the
   * banner; until it comes the state shows 'connecting'. While disconnected, the link is opened
   * and the board reset before the banner is awaited (for a board that opening does not reset).
   */
  async resetBoard(): Promise<void> {
    const pulse = this.options.resetBoard;
    if (!pulse)
      throw new Error(`${this.label} cannot be reset from the page: press the reset button on the board.`);
    const s = this.session_;
    if (!s || this.phase !== 'ready') {
      if (this.phase === 'connecting') return;
      this.resetOnOpen = true;
      return this.open();
    }
    const quiet = s.expectReset('the board was reset (Reset board)');
    this.runStop?.abort('the board was reset (Reset board); the stream was aborted');
    this.message = 'Resetting the board: waiting for it to start again (about 1 s)…';
    this.report = null;
    this.emit();
    await quiet;
    await pulse();
  }

  /**
   * Why the last open failed, when the board answered but not as this page's firmware: 'no-banner'
   * (with what was heard) or 'protocol' (with the board's banner), for the version handshake.
   * Null after a successful open or another kind of failure.
   */
  get openFailure(): LinkError | null {
    return this.openFailure_;
  }

  private fail(e: unknown): void {
    this.openFailure_ =
      e instanceof LinkError && (e.kind === 'no-banner' || e.kind === 'protocol') ? e : null;
    this.phase = 'disconnected';
    this.message = e instanceof Error ? e.message : String(e);
    this.emit();
  }

  /** Asks for `$L`; keeps the defaults if it fails, unless the session ended (then rejects). */
  private async fetchLimits(): Promise<void> {
    const s = this.session_;
    if (!s) return;
    const r = await s.send(commandBody(getLimits())).catch((e: unknown) => {
      // The board went silent (or the link closed) while opening: opening fails with why.
      if (!s.isOpen) throw e;
      return null;
    });
    if (!r?.ok) return;
    const got = new Set<number>();
    for (const d of r.data) {
      const l = parseLimitData(d);
      if (l) {
        this.limits_[l.joint - 1] = { min: l.min, max: l.max, vmax: l.vmax };
        got.add(l.joint);
      }
    }
    // The board's status reports are checked against its own limits once it has given all three.
    if (got.size === 3 && this.session_ === s) s.setJointLimits(this.limits_);
  }

  async close(): Promise<void> {
    this.endOpen?.();
    const s = this.session_;
    this.runStop?.abort('the link was closed');
    this.session_ = null;
    if (s) await s.close().catch(() => undefined);
    if (this.phase !== 'disconnected' || this.report) {
      this.phase = 'disconnected';
      this.report = null;
      this.emit();
    }
  }

  private requireSession(): ProtocolSession {
    if (!this.session_ || this.phase !== 'ready')
      throw new Error(`${this.label} is not connected: connect first.`);
    return this.session_;
  }

  private async command(body: string): Promise<readonly string[]> {
    const r = await this.requireSession().send(body);
    if (!r.ok && r.reply.kind === 'error') {
      const msg = `The board refused “${body}”: ${r.reply.text} (error ${r.reply.code}).`;
      this.message = msg;
      this.emit();
      throw new Error(msg);
    }
    return r.data;
  }

  /** `$E 1` / `$E 0`: servos on (a soft start at the measured pose) or off (limp). */
  async setServosEnabled(on: boolean): Promise<void> {
    await this.command(commandBody(enable(on)));
    this.servos = on;
    this.emit();
  }

  /** The board's calibration: `$C` (read, write), `$S` (save), `$R` (restore the defaults). */
  readonly calibration: CalibrationAccess = boardCalibration({
    command: (body) => this.command(body),
    changingLimits: (send) => this.changingLimits(send),
    changed: (unsaved) => {
      this.calibrationUnsaved = unsaved;
      this.emit();
    },
  });

  /**
   * Sends a line that changes the board's limits (`$L <j> ...`, `$R`): its reports are not
   * checked against the old ones meanwhile, and the new ones are asked for after it (queued
   * behind it, so before any move sent next).
   */
  private changingLimits<T>(send: () => Promise<T>): Promise<T> {
    this.requireSession().setJointLimits(null);
    const sent = send();
    void this.fetchLimits().catch(() => undefined);
    return sent;
  }

  async moveTo(q: JointVector): Promise<void> {
    this.requireSession();
    const a = jointsToWire(q);
    const bad = this.outsideArm(q, 'target') ?? checkWireJoints(a, this.limits_, 'target');
    if (bad) {
      this.message = bad;
      this.emit();
      throw new Error(bad);
    }
    await this.replaceRun('replaced by a new move');
    const vmax = Math.min(...this.limits_.map((l) => l.vmax));
    const speed = Math.max(1000, Math.min(vmax, Math.round(this.options.moveSpeed ?? 6000)));
    await this.command(commandBody(move(a, speed)));
  }

  async setPen(pen: PenState): Promise<void> {
    this.requireSession();
    await this.replaceRun('replaced by a pen move');
    await this.command(commandBody(pen === 'down' ? penDown() : penUp()));
  }

  /**
   * A new move replaces the streamed run, if one is on: its setpoints still queued on the board
   * are cancelled there (the streamer sends the cancel byte, 0x18, and waits until a status report
   * shows the board Idle with its queue empty, at most its cancelWaitMs), so the new move starts
   * from where the arm is instead of after the rest of the old stream. When the board did not
   * confirm, the new move is refused rather than queued behind setpoints that may still run.
   */
  private async replaceRun(reason: string): Promise<void> {
    const r = this.running;
    if (!r) return;
    r.replace.abort(reason);
    await r.done;
    const rep = this.report;
    if (this.session_ && rep && (rep.state === 'Run' || rep.state === 'Hold') && rep.q < this.queueSize) {
      const msg = `The new move was not sent: the board did not confirm that the previous move was cancelled (${rep.state}, ${this.queueSize - rep.q} setpoints queued). Press E-STOP if the arm still moves.`;
      this.message = msg;
      this.emit();
      throw new Error(msg);
    }
  }

  /** The board's setpoint queue size (`queue=` in the banner, bounded; QUEUE_SLOTS without one). */
  get queueSize(): number {
    return this.session_?.queueSize ?? QUEUE_SLOTS;
  }

  /** The board's receive buffer size (`rx=` in the banner, bounded; 128 without one). */
  get rxBytes(): number {
    return this.session_?.rxBytes ?? RX_BUFFER_BYTES;
  }

  async run(plan: MotionPlan, options: RunOptions = {}): Promise<RunResult> {
    const session = this.session_;
    if (!session || this.phase !== 'ready')
      return {
        completed: false,
        reason: `${this.label} is not connected`,
        stats: { linesSent: 0, rejected: 0, resent: 0 },
      };
    for (const [i, sp] of plan.setpoints.entries()) {
      const bad = this.outsideArm(sp.q, `setpoint ${i}`);
      if (bad) return { completed: false, reason: bad, stats: { linesSent: 0, rejected: 0, resent: 0 } };
    }
    let streamPlan: (typeof import('./streamer'))['streamPlan'];
    try {
      ({ streamPlan } = await loadStreamer());
    } catch (e) {
      return {
        completed: false,
        reason: `the page could not load its streaming code (${(e as Error).message}): reload the page`,
        stats: { linesSent: 0, rejected: 0, resent: 0 },
      };
    }
    try {
      await this.replaceRun('replaced by a new move');
    } catch (e) {
      return {
        completed: false,
        reason: (e as Error).message,
        stats: { linesSent: 0, rejected: 0, resent: 0 },
      };
    }
    if (this.session_ !== session || this.phase !== 'ready')
      return {
        completed: false,
        reason: `${this.label} is not connected`,
        stats: { linesSent: 0, rejected: 0, resent: 0 },
      };
    this.runStop?.abort('replaced by a new move');
    const stop = new AbortController();
    const replace = new AbortController();
    this.runStop = stop;
    this.localState = 'moving';
    this.message = null;
    this.emit();
    const ctx = {
      session,
      limits: this.limits_,
      queueSize: this.queueSize,
      onStatus: (l: (s: StatusReport) => void) => {
        this.statusListeners.add(l);
        return () => this.statusListeners.delete(l);
      },
      stop: stop.signal,
      replace: replace.signal,
    };
    const done = streamPlan(ctx, plan, options);
    const mine = { replace, done };
    this.running = mine;
    try {
      const result = await done;
      if (!result.completed && result.reason && !this.message && !replace.signal.aborted) {
        this.message = `The move did not finish: ${result.reason}.`;
      }
      return result;
    } finally {
      if (this.runStop === stop) this.runStop = null;
      if (this.running === mine) this.running = null;
      if (this.localState === 'moving') this.localState = null;
      this.emit();
    }
  }

  stop(): void {
    const s = this.session_;
    if (!s) return;
    s.realtime('^');
    this.runStop?.abort('stopped (e-stop)');
    this.localState = 'stopped';
    this.message = ESTOP_MESSAGE;
    this.emit();
  }

  hold(): void {
    this.session_?.realtime('!');
  }

  resume(): void {
    this.session_?.realtime('~');
  }

  async clearFault(): Promise<void> {
    await this.command(commandBody(clearFault()));
    this.localState = null;
    this.message = null;
    this.emit();
  }

  /**
   * A raw line from the console (only there: everything else goes through a typed method): sent
   * numbered like any other; its reply lines come back. What it changes that the connection
   * tracks (limits, the latch, calibration, servos) is read with src/protocol's parser.
   */
  readonly raw = async (line: string): Promise<readonly string[]> => {
    const text = line.trim();
    // The console's rules are fetched with its first line (the page's first load does without).
    const { consoleLineEffect, consoleLineError } = await import('./console-line');
    const refused = consoleLineError(text);
    if (refused) throw new Error(refused);
    const session = this.requireSession();
    const effect = consoleLineEffect(text);
    const r = await (effect.limits ? this.changingLimits(() => session.send(text)) : session.send(text));
    const reply =
      r.reply.kind === 'ok' ? `ok Q${r.reply.q} R${r.reply.r}` : `error:${r.reply.code} ${r.reply.text}`;
    if (r.ok) {
      if (effect.clearsFault) this.localState = null;
      if (effect.calibration) this.calibrationUnsaved = effect.calibration === 'unsaved';
      if (effect.servos !== null) this.servos = effect.servos;
      this.emit();
    }
    return [...r.data, reply];
  };

  status(): LinkStatus {
    this.snapshot ??= linkStatusOf({
      phase: this.phase,
      report: this.report,
      resetting: this.session_?.resetting ?? false,
      localState: this.localState,
      firmware: this.firmware,
      message: this.message,
      servos: this.servos,
      calibrationUnsaved: this.calibrationUnsaved,
    });
    return this.snapshot;
  }

  subscribe(listener: (status: LinkStatus) => void): () => void {
    this.listeners.add(listener);
    return () => {
      this.listeners.delete(listener);
    };
  }

  private onReport(s: StatusReport): void {
    this.report = s;
    // The board's word on its servos wins once it has reported (after the `$E` took effect).
    this.servos = null;
    // The firmware's word wins once it has caught up with what the host did.
    if (this.localState === 'stopped' && s.state === 'Stop') this.localState = null;
    // 'moving' lasts as long as the host streams the move: a board that runs its queue dry between
    // setpoints (a simulation slower than real time, a busy host) reports Idle mid-move, and the
    // page must not say "idle" then. Hold, Stop and Alarm still win (see status()).
    if (s.state === 'Alarm' && !this.message)
      this.message = `Alarm ${s.alarm}: the board holds still. Clear the fault to move again.`;
    for (const l of [...this.statusListeners]) l(s);
    this.emit();
  }

  private emit(): void {
    this.snapshot = null;
    const s = this.status();
    for (const l of [...this.listeners]) l(s);
  }
}

export { LinkError };
