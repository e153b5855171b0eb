/**
 * The one job runner: runs a job (src/app/job.ts's JobSpec) on a Connection, one at a time, and
 * drives the job's pure state machine (jobStep) with what the link reports. The page's App
 * (web/state/app.ts), the scripting API (through the App and the program sequencer,
 * ./program-runner.ts) and the command line (`arm3r run`, cli/program-run.ts) all run their jobs
 * here, so a step is done by the same rule everywhere. No DOM, no Node: time comes from the
 * injected Clock (src/clock.ts), so the runner runs on the wall clock in the page, on the board's
 * clock in the CLI and on simulated time in tests.
 *
 * When a job is done (one rule, for every action and every caller): the link has ACCEPTED the
 * command (the promise of Connection.run / moveTo / setPen resolved: the board's `ok`) AND the
 * link then REPORTS the motion finished, at the job's end:
 *
 * - a stream: Connection.run resolved completed (every setpoint executed, not only acknowledged);
 * - a slew: the link reports itself idle with its commanded joints at the target;
 * - the pen: the link reports the pen there and itself idle.
 *
 * Why not the `ok` alone (what the command line did before): the protocol (docs/protocol.md,
 * section 5) makes a pen change (`U`, `D`) and a move (`M`) setpoints in the board's queue. The
 * `ok` says the line was accepted and queued; the pen then takes its settle time (`$C 4`, 250 ms
 * on the MG995 defaults) and a slew its distance over the speed. A step counted done on the `ok`
 * lets the next step start while the pen is still moving: a stream's period change (`$P`) sent
 * then is refused by the board (error:27), and `await arm3r.pen('down')` would resolve with the
 * pen still up. Why not "idle" alone: a link that was idle before the command would count it
 * done before it even reached the board. The status is read after the acceptance, so what it
 * says reflects the command (a board's status report follows its `ok` on the same wire).
 *
 * One job at a time: starting one aborts the one running ("replaced by a new move"). hold(),
 * resume() and abort() act on the running job; estop() marks it stopped (the caller stops the
 * link). Listeners hear every start, change and end, in order, synchronously, before the job's
 * promise resolves: the App keeps its store, trace and playback that way.
 */
import type { JointVector } from '../arm/model';
import type { Clock } from '../clock';
import type { Connection, LinkStatus, RunProgress } from '../connection/types';
import {
  jobStep,
  newJobStatus,
  refusedJobStatus,
  startRefusal,
  type JobAction,
  type JobEvent,
  type JobSpec,
  type JobStatus,
} from './job';

/** How a job ended: ok, or the message the page shows (and the job's final status). */
export type JobResult =
  | { readonly ok: true; readonly job: JobStatus }
  | { readonly ok: false; readonly job: JobStatus | null; readonly message: string };

/** How an action ended on the link. */
export interface ActionEnd {
  readonly completed: boolean;
  readonly reason: string | null;
}

export type JobRunnerEvent =
  /** A job starts; `replaced` is the spec of the job it replaced, if any. */
  | {
      readonly type: 'start';
      readonly spec: JobSpec;
      readonly job: JobStatus;
      readonly replaced: JobSpec | null;
      readonly at: number;
    }
  /** The running job's status changed (progress, hold, resume, abort, e-stop). */
  | {
      readonly type: 'change';
      readonly spec: JobSpec;
      readonly job: JobStatus;
      readonly event: JobEvent;
      readonly at: number;
    }
  /** A job ended (or was refused before it started: `started` false). */
  | {
      readonly type: 'end';
      readonly spec: JobSpec;
      readonly result: JobResult;
      readonly started: boolean;
      readonly connection: Connection | null;
      readonly at: number;
    };

export interface JobRunnerOptions {
  /** The link jobs run on now (null: none connected). */
  readonly connection: () => Connection | null;
  readonly clock: Clock;
  /** Why a job may not start on this link now beyond its state (the App: the link is closing). */
  readonly refuse?: (c: Connection) => string | null;
  /** Told of an error no job's result carries (the pen lift after an abort failed). */
  readonly onError?: (e: unknown) => void;
}

/** The job running now. */
export interface ActiveJob {
  readonly spec: JobSpec;
  readonly status: JobStatus;
  /** Resolves with the job's result when it has ended. */
  readonly ended: Promise<JobResult>;
}

interface Running {
  readonly spec: JobSpec;
  status: JobStatus;
  readonly control: AbortController;
  readonly ended: Promise<JobResult>;
}

/** The commanded angles count as at the target within this (rad): the wire's 0.01 deg, rounded. */
const ARRIVED_RAD = 2e-4;

const messageOf = (e: unknown) => (e instanceof Error ? e.message : String(e));

export class JobRunner {
  readonly clock: Clock;
  private running: Running | null = null;
  /** Id of the last job started (or refused). */
  private seq = 0;
  private readonly listeners = new Set<(e: JobRunnerEvent) => void>();

  constructor(private readonly options: JobRunnerOptions) {
    this.clock = options.clock;
  }

  /** The job running now, or null. */
  get active(): ActiveJob | null {
    return this.running;
  }

  /** Hear every start, change and end; returns the unsubscribe function. */
  subscribe(listener: (e: JobRunnerEvent) => void): () => void {
    this.listeners.add(listener);
    return () => void this.listeners.delete(listener);
  }

  /**
   * Run a job: the one running is ended first (aborted: replaced by this one). Resolves when the
   * job has ended, with ok or the message the page shows; never rejects.
   */
  async run(spec: JobSpec): Promise<JobResult> {
    const id = ++this.seq;
    const replacing = this.running;
    if (replacing) await this.abort('replaced by a new move', { holdSlew: spec.action.type !== 'slew' });
    if (id !== this.seq) {
      // Another job was started while this one waited for the previous to end: it never runs.
      const job = { ...refusedJobStatus(id, spec, ''), phase: 'aborted' as const };
      return this.ended(
        spec,
        { ok: false, job, message: 'replaced by a new move before it started' },
        null,
        false,
      );
    }
    const c = this.options.connection();
    const refusal = c ? (this.options.refuse?.(c) ?? startRefusal(c.status().state)) : startRefusal(null);
    if (!c || refusal) {
      const message = refusal ?? 'No arm connected.';
      return this.ended(spec, { ok: false, job: refusedJobStatus(id, spec, message), message }, c, false);
    }
    const control = new AbortController();
    let resolveEnded!: (r: JobResult) => void;
    const ended = new Promise<JobResult>((r) => (resolveEnded = r));
    const a: Running = { spec, status: newJobStatus(id, spec), control, ended };
    this.running = a;
    this.emit({
      type: 'start',
      spec,
      job: a.status,
      replaced: replacing?.spec ?? null,
      at: this.clock.now(),
    });

    const end = await runAction(c, spec.action, control.signal, (p) => {
      if (this.running === a) this.dispatch(a, { type: 'progress', sent: p.sent, done: p.done });
    });
    if (a.status.phase === 'aborting' && spec.liftOnAbort && this.options.connection() === c) {
      // A writing job aborted lifts its pen where the arm holds, so the pen does not bleed.
      const st = c.status().state;
      if (st !== 'disconnected' && st !== 'stopped' && st !== 'fault')
        await c.setPen('up').catch((e: unknown) => this.options.onError?.(e));
    }
    a.status = jobStep(a.status, { type: 'end', ...end });
    this.running = null;
    const status = a.status;
    const result: JobResult =
      status.phase === 'done'
        ? { ok: true, job: status }
        : { ok: false, job: status, message: status.message ?? 'not completed' };
    this.ended(spec, result, c, true);
    resolveEnded(result);
    return result;
  }

  /** Feed hold of the running stream: true when it was held. */
  hold(): boolean {
    const a = this.running;
    if (!a || a.status.phase !== 'running' || a.spec.action.type !== 'stream') return false;
    this.options.connection()?.hold();
    this.dispatch(a, { type: 'hold' });
    return true;
  }

  /** Resume the held job: true when it was resumed. */
  resume(): boolean {
    const a = this.running;
    if (!a || a.status.phase !== 'held') return false;
    this.options.connection()?.resume();
    this.dispatch(a, { type: 'resume' });
    return true;
  }

  /**
   * Abort the running job (`reason` in plain words, or null for the user's abort): the arm comes to
   * rest where it is. A slew has nothing queued to cancel, so the arm is told to stay where it is
   * measured (unless `holdSlew` is false: the next job is a slew that moves it anyway). Resolves
   * when the job has ended.
   */
  async abort(reason: string | null = null, options: { holdSlew?: boolean } = {}): Promise<void> {
    const a = this.running;
    if (!a) return;
    const c = this.options.connection();
    if (a.status.phase === 'held') c?.resume();
    this.dispatch(a, { type: 'abort', ...(reason ? { reason } : {}) });
    a.control.abort(reason ?? 'cancelled');
    const m = c?.status().measured;
    if (a.spec.action.type === 'slew' && (options.holdSlew ?? true) && c && m)
      await c.moveTo(m).catch(() => undefined);
    await a.ended;
  }

  /** The e-stop ends the running job as stopped (the caller stops the link itself). */
  estop(): void {
    const a = this.running;
    if (a) this.dispatch(a, { type: 'estop' });
  }

  private dispatch(a: Running, e: JobEvent): void {
    const next = jobStep(a.status, e);
    if (next === a.status) return;
    a.status = next;
    this.emit({ type: 'change', spec: a.spec, job: next, event: e, at: this.clock.now() });
  }

  private ended(
    spec: JobSpec,
    result: JobResult,
    connection: Connection | null,
    started: boolean,
  ): JobResult {
    this.emit({ type: 'end', spec, result, started, connection, at: this.clock.now() });
    return result;
  }

  private emit(e: JobRunnerEvent): void {
    for (const l of [...this.listeners]) l(e);
  }
}

/**
 * Runs one action on the link and says how it ended, by the rule above: accepted, then reported
 * finished (or why it will not finish: stopped, a fault, the link closed, cancelled).
 */
export async function runAction(
  c: Connection,
  action: JobAction,
  signal: AbortSignal,
  onProgress: (p: RunProgress) => void,
): Promise<ActionEnd> {
  try {
    switch (action.type) {
      case 'stream': {
        const r = await c.run(action.plan, { signal, onProgress });
        return { completed: r.completed, reason: r.reason };
      }
      case 'slew':
        await c.moveTo(action.q);
        return await until(
          c,
          (s) => s.state === 'idle' && s.commanded !== null && near(s.commanded, action.q),
          signal,
        );
      case 'pen':
        await c.setPen(action.pen);
        return await until(c, (s) => s.pen === action.pen && s.state === 'idle', signal);
    }
  } catch (e) {
    return { completed: false, reason: messageOf(e) };
  }
}

/** Why a motion cannot go on in this link state, or null while it can. */
function endedBy(s: LinkStatus): string | null {
  switch (s.state) {
    case 'stopped':
      return 'stopped (e-stop)';
    case 'fault':
      return s.message ?? 'the board reports a fault';
    case 'disconnected':
      return s.message ?? 'the link closed';
    default:
      return null;
  }
}

const near = (a: JointVector, b: JointVector) => a.every((v, j) => Math.abs(v - b[j]!) <= ARRIVED_RAD);

/** Resolves when the link's status is `there`, or says why it will not get there. */
function until(c: Connection, there: (s: LinkStatus) => boolean, signal: AbortSignal): Promise<ActionEnd> {
  return new Promise((resolve) => {
    let unsubscribe = () => {};
    const finish = (end: ActionEnd) => {
      unsubscribe();
      signal.removeEventListener('abort', onAbort);
      resolve(end);
    };
    const check = (s: LinkStatus) => {
      const why = endedBy(s);
      if (why) finish({ completed: false, reason: why });
      else if (there(s)) finish({ completed: true, reason: null });
    };
    const onAbort = () => finish({ completed: false, reason: 'cancelled' });
    if (signal.aborted) return onAbort();
    signal.addEventListener('abort', onAbort);
    unsubscribe = c.subscribe(check);
    check(c.status());
  });
}
