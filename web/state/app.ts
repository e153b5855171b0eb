/**
 * The page's one state store and the actions that change it. Views and panels read the store and
 * call actions; only this file talks to the Connection (through the interface, never knowing
 * which link it is), itself and through the job runner it holds (src/app/job-runner.ts). The
 * maths is in src/: IK and planning come from src/app/plan.ts.
 *
 * Everything that moves the arm is a job (src/app/job.ts: a planned move, a via path, writing, a
 * paper example, a joint slew, the pen), started here with run(spec) or one of the actions built
 * on it (go, play, moveJoints, home, setPen), run by the job runner (the same one `arm3r run`
 * uses). `state.job` is the one place that says what runs: its kind, progress and phase. One job
 * runs at a time: starting one ends the one running (it is aborted, "replaced by a new move").
 * hold(), resume() and abort() act on the running job; stop() is the e-stop. The trace (the
 * followed pen path, and the ink where the pen was down) is recorded here only
 * (src/app/job-trace.ts).
 *
 * Every job action returns a promise of a JobResult that resolves when the arm has done it (or
 * the job ended otherwise); a result that is not ok carries the message the page shows. The
 * promise itself never rejects: a scripting API wraps it as `if (!r.ok) throw new Error(r.message)`.
 */
import { PAPER, type ArmModel, type JointVector, type Pose } from '../../src/arm';
import { createStore, type Store } from '../../src/app/store';
import type { MoveRequest, PathPoint, PlanFailure } from '../../src/app/plan';
import { DEFAULT_MOVE } from '../../src/app/move';
import {
  columnsMotionPlan,
  sampleColumnsAt,
  type ColumnMove,
  type ColumnPlanResult,
} from '../../src/app/move-columns';
import type { PlanRequest } from '../../src/app/move-service';
import { startRefusal, timeAt, type JobKind, type JobSpec, type JobStatus } from '../../src/app/job';
import { JobRunner, type JobResult, type JobRunnerEvent } from '../../src/app/job-runner';
import type { ProgramPlanning, ProgramRunner } from '../../src/app/program-runner';
import { realClock, type Clock } from '../../src/clock';
import { NO_INK, TraceRecorder, type Ink } from '../../src/app/job-trace';
import { solve, type ElbowPreference } from '../../src/kinematics';
import type { Connection, LinkStatus, PenState } from '../../src/connection/types';
import { emptyProgram } from '../../src/program/validate';
import type { Program } from '../../src/program/types';
import type { FontId } from '../../src/writing/font';
import { simulatedEntry, type ConnectionEntry } from './connections';
import { MovePlanner } from './move-planner';

export type PlaybackState = 'idle' | 'playing' | 'paused';

export interface Playback {
  /** Trajectory time shown (s). */
  readonly t: number;
  readonly state: PlaybackState;
  /** Playback speed factor (1 = real time). */
  readonly speed: number;
}

export type TargetCheck =
  { readonly ok: true; readonly q: JointVector } | { readonly ok: false; readonly message: string };

export interface AppState {
  readonly arm: ArmModel;
  /** Id of the connection in use (see connections.ts). */
  readonly connectionId: string;
  readonly link: LinkStatus;
  /** Followed joint angles: where the arm is (measured), rad. */
  readonly q: JointVector;
  /** What the arm is told now (rad), or null when unknown. */
  readonly commanded: JointVector | null;
  /** The target pen pose (cm, rad) and whether/how it can be reached. */
  readonly target: Pose;
  readonly elbow: ElbowPreference;
  readonly targetCheck: TargetCheck;
  /** Trajectory panel settings. */
  readonly settings: MoveRequest;
  /** Via points (pen poses) of a multi-segment move. */
  readonly vias: readonly Pose[];
  /** The program in the Program panel (validated: src/program), saved with the settings. */
  readonly program: Program;
  /** The Writing panel's font, saved with the settings. */
  readonly writingFont: FontId;
  /**
   * The planned move (preview or about to play), or null: planned in a worker (move-planner.ts),
   * its samples in columns (src/app/move-columns.ts).
   */
  readonly plan: ColumnMove | null;
  /** Why the last planning failed (plain words), or null. */
  readonly planMessage: string | null;
  /** The same failure in full (its field, the servo check, the shortest duration that fits), or null. */
  readonly planFailure: PlanFailure | null;
  readonly playback: Playback;
  /** Pen path (cm) followed during the last job (measured). */
  readonly trace: readonly PathPoint[];
  /** Where the pen was down: the commanded (executed setpoints) and the measured ink, cm. */
  readonly ink: Ink;
  /** The job running, or the last one (what it is, its progress and phase), or null. */
  readonly job: JobStatus | null;
  /** Errors to show in the page (newest last). */
  readonly errors: readonly string[];
}

export interface PanelSpec {
  /** Unique id; the panel's element gets id `panel-${id}`. */
  readonly id: string;
  readonly title: string;
  /**
   * The panel's content, or how to get it: a panel folded at start can leave its code out of the
   * page's first load (a dynamic import), fetched the first time it is opened.
   */
  readonly body: HTMLElement | LazyPanelBody;
  /** Open at start (default true). */
  readonly open?: boolean;
  /** Position among the panels, ascending (pose 10, joints 20, trajectory 30, via 35). */
  readonly order?: number;
}

/** A panel body built when its panel is first opened; it gets the panel's element. */
export interface LazyPanelBody {
  readonly load: (details: HTMLDetailsElement) => Promise<HTMLElement>;
}

/**
 * The body element of a panel: the given one, or for a lazy body a placeholder replaced by the
 * loaded one when the panel is first opened (at once if it starts open). A failed load says so in
 * the panel and is tried again at the next opening.
 */
function panelBody(details: HTMLDetailsElement, body: HTMLElement | LazyPanelBody): HTMLElement {
  if (body instanceof HTMLElement) {
    body.classList.add('panel-body');
    return body;
  }
  const holder = document.createElement('div');
  holder.className = 'panel-body';
  holder.setAttribute('aria-busy', 'true');
  holder.textContent = 'Loading…';
  let loading = false;
  const load = (): void => {
    if (!details.open || loading || !holder.isConnected) return;
    loading = true;
    body.load(details).then(
      (el) => {
        el.classList.add('panel-body');
        holder.replaceWith(el);
        details.removeEventListener('toggle', load);
      },
      (e: unknown) => {
        loading = false;
        holder.textContent = `This panel could not be loaded (${e instanceof Error ? e.message : String(e)}). Close and open it to try again, or reload the page.`;
      },
    );
  };
  details.addEventListener('toggle', load);
  queueMicrotask(load);
  return holder;
}

const DISCONNECTED: LinkStatus = {
  state: 'disconnected',
  commanded: null,
  measured: null,
  pen: 'up',
  queueFree: null,
  firmware: null,
  message: null,
};

const same = (a: JointVector, b: JointVector, tol = 1e-9) => a.every((v, i) => Math.abs(v - b[i]!) <= tol);

export type { JobResult };

/** Options of the move actions (go, play): what the job is called in the page. */
export interface MoveJobOptions {
  readonly kind?: Extract<JobKind, 'move' | 'via' | 'example'>;
  readonly label?: string;
}

export class App {
  readonly store: Store<AppState>;
  private connection_: Connection | null = null;
  private unsubscribeLink: (() => void) | null = null;
  private pendingStatus: LinkStatus | null = null;
  private readonly linkListeners = new Set<(s: LinkStatus) => void>();
  /** Counts connect and disconnect requests, so a connect overtaken by a later request gives up. */
  private linkRequests = 0;
  /** Links being closed (their job ending first): no new job starts on them. */
  private readonly closing = new Set<Connection>();
  private readonly recorder: TraceRecorder;
  /**
   * Runs every job (src/app/job-runner.ts: the one runner, the CLI's too). The App hears its
   * events and keeps the store, the trace and the playback from them.
   */
  readonly jobs: JobRunner;
  /** The page's one program sequencer, once asked for (see programs()). */
  private programs_: Promise<ProgramRunner<ColumnMove>> | null = null;
  private programsLoaded: ProgramRunner<ColumnMove> | null = null;
  private readonly programPlanner: ProgramPlanning<ColumnMove> | undefined;
  /** The move shown in the trajectory panel that the running job plays, if any. */
  private activeMove: ColumnMove | null = null;
  /** The active job's status or playback time changed since the store last heard. */
  private jobDirty = false;
  private readonly panelHost: HTMLElement | null;
  /** The connection menu, in order (web/main.ts lists them). */
  readonly connections: readonly ConnectionEntry[];
  /** Plans the Move panel's moves off the main thread. */
  readonly movePlanner = new MovePlanner();
  /**
   * Counts plans asked for and moves shown otherwise (setPlan, a new arm): an answer is shown
   * only when nothing newer was asked for or shown meanwhile.
   */
  private planSeq = 0;
  /** The last plan asked for, until it is shown (or dropped). */
  private planShownP: Promise<unknown> = Promise.resolve();

  constructor(
    options: {
      arm?: ArmModel;
      panelHost?: HTMLElement | null;
      /** The links the page offers (default: the simulated arm only). */
      connections?: readonly ConnectionEntry[];
      /** The jobs' time (default the wall clock; tests pass simulated time). */
      clock?: Clock;
      /** Where programs are checked and compiled (default the page's worker, ./program-planner.ts). */
      programPlanner?: ProgramPlanning<ColumnMove>;
    } = {},
  ) {
    this.connections = options.connections ?? [simulatedEntry];
    const arm = options.arm ?? PAPER;
    const target: Pose = { x: 12, y: 10, phi: Math.PI / 2 };
    this.store = createStore<AppState>({
      arm,
      connectionId: '',
      link: DISCONNECTED,
      q: arm.home,
      commanded: null,
      target,
      elbow: 'nearest',
      targetCheck: this.check(arm, target, 'nearest', arm.home),
      settings: DEFAULT_MOVE,
      vias: [],
      program: emptyProgram(),
      writingFont: 'arm3r',
      plan: null,
      planMessage: null,
      planFailure: null,
      playback: { t: 0, state: 'idle', speed: 1 },
      trace: [],
      ink: NO_INK,
      job: null,
      errors: [],
    });
    this.recorder = new TraceRecorder(arm);
    this.panelHost = options.panelHost ?? null;
    this.jobs = new JobRunner({
      connection: () => this.connection_,
      clock: options.clock ?? realClock,
      // A link being closed takes no new job (its job is ending first).
      refuse: (c) => (this.closing.has(c) ? startRefusal(null) : null),
      onError: (e) => this.reportError(e),
    });
    this.jobs.subscribe((e) => this.onJob(e));
    this.programPlanner = options.programPlanner;
  }

  get state(): AppState {
    return this.store.get();
  }

  get connection(): Connection | null {
    return this.connection_;
  }

  /**
   * The page's one program sequencer (src/app/program-runner.ts, built in ./programs.ts): the
   * Program panel's and the scripting API's, on one planner worker. Loaded when first asked for,
   * so it is not in the page's first load; the same instance every time.
   */
  programs(): Promise<ProgramRunner<ColumnMove>> {
    return (this.programs_ ??= import('./programs').then(
      (m) => (this.programsLoaded = m.pageProgramRunner(this, this.programPlanner)),
    ));
  }

  /** The page's program sequencer if programs() has loaded it, else null (no program ran yet). */
  get loadedPrograms(): ProgramRunner<ColumnMove> | null {
    return this.programsLoaded;
  }

  // ---------------------------------------------------------------- panels

  /** Put a panel in the controls column (a <details> with the title as its summary). */
  mountPanel(spec: PanelSpec): HTMLDetailsElement {
    const details = document.createElement('details');
    details.className = 'panel';
    details.id = `panel-${spec.id}`;
    details.open = spec.open ?? true;
    details.dataset.order = String(spec.order ?? 100);
    const summary = document.createElement('summary');
    const h = document.createElement('h2');
    h.textContent = spec.title;
    summary.appendChild(h);
    details.append(summary, panelBody(details, spec.body));
    const host = this.panelHost;
    if (host) {
      const after = [...host.querySelectorAll<HTMLElement>(':scope > .panel')].find(
        (p) => Number(p.dataset.order) > (spec.order ?? 100),
      );
      host.insertBefore(details, after ?? null);
    }
    return details;
  }

  // ---------------------------------------------------------------- errors

  reportError(e: unknown): void {
    const msg = e instanceof Error ? e.message : String(e);
    this.store.set((s) => ({ errors: [...s.errors.slice(-4), msg] }));
  }

  dismissErrors(): void {
    this.store.set({ errors: [] });
  }

  // ---------------------------------------------------------------- connection

  /** Switch to the connection with this id (closing the current one) and open it. */
  async connect(id: string): Promise<void> {
    const entry = this.connections.find((e) => e.id === id);
    if (!entry) throw new Error(`no connection called “${id}”`);
    const why = entry.unavailable?.() ?? null;
    if (why) throw new Error(why);
    const asked = ++this.linkRequests;
    await this.closeLink();
    // Disconnect (or another connect) was asked for meanwhile: it wins.
    if (asked !== this.linkRequests) return;
    const c = entry.create({ arm: this.state.arm });
    this.connection_ = c;
    this.unsubscribeLink = c.subscribe((s) => this.onStatus(s));
    this.store.set({ connectionId: id });
    try {
      await c.open();
    } catch (e) {
      // Disconnected (or another link chosen) while opening: the open's failure is not news.
      if (this.connection_ === c) this.reportError(e);
    }
    // The user may have disconnected while it opened: its status is no longer the page's.
    if (this.connection_ !== c) return;
    this.onStatus(c.status());
    this.flush();
  }

  async disconnect(): Promise<void> {
    this.linkRequests++;
    await this.closeLink();
  }

  private async closeLink(): Promise<void> {
    const c = this.connection_;
    if (!c) return;
    // The job running ends first, as Abort ends it: a stream's setpoints still queued on the board
    // are cancelled there (the cancel byte, confirmed by the board's next report, at most about a
    // second), a slew is told to stay where the arm is, a writing job lifts its pen; only then is
    // the port closed. Closed first, a board runs the setpoints it holds on until its watchdog
    // notices the silence (up to a second of motion no one is watching). Meanwhile no new job
    // starts on this link (run() refuses it).
    this.closing.add(c);
    try {
      await this.jobs.abort('the link was closed');
    } finally {
      this.closing.delete(c);
    }
    if (this.connection_ === c) {
      this.unsubscribeLink?.();
      this.unsubscribeLink = null;
      this.connection_ = null;
      // A status the link reported before it was let go is not applied at the next frame: it
      // would show the closed link as idle again.
      this.pendingStatus = null;
    }
    await c.close();
    if (this.connection_) return;
    this.store.set((s) => ({
      link: DISCONNECTED,
      commanded: null,
      playback: { ...s.playback, state: 'idle' },
    }));
  }

  /** E-stop: the arm holds still now and the link latches until clearFault(). Never throws. */
  stop(): void {
    this.jobs.estop();
    this.connection_?.stop();
    this.store.set((s) => ({ playback: { ...s.playback, state: 'idle' } }));
  }

  async clearFault(): Promise<void> {
    await this.connection_?.clearFault();
  }

  /**
   * The link in use's status now (the store has it once a frame): what it last reported, or
   * disconnected when there is none.
   */
  get liveLink(): LinkStatus {
    return this.connection_?.status() ?? DISCONNECTED;
  }

  /**
   * Every status the link in use reports, as it comes (the store applies them once a frame), for
   * waits that must not miss one (the scripting API's clear()); returns the unsubscribe function.
   */
  onLinkStatus(listener: (s: LinkStatus) => void): () => void {
    this.linkListeners.add(listener);
    return () => void this.linkListeners.delete(listener);
  }

  private onStatus(s: LinkStatus): void {
    this.pendingStatus = s;
    for (const l of [...this.linkListeners]) l(s);
    this.recorder.sample(s, this.jobs.active !== null || s.state === 'moving' || s.state === 'hold');
  }

  /**
   * Once per frame: apply the latest link status, the trace and ink, and the running job's
   * progress to the store (the link may report at 100 Hz; the page redraws at the display's rate).
   */
  tick(): void {
    this.flush();
  }

  private flush(): void {
    const s = this.pendingStatus;
    const patch: { -readonly [K in keyof AppState]?: AppState[K] } = {};
    if (s) {
      this.pendingStatus = null;
      patch.link = s;
      if (s.measured && !same(s.measured, this.state.q)) patch.q = s.measured;
      patch.commanded = s.commanded;
      if (s.message && s.message !== this.state.link.message && s.state === 'stopped')
        patch.errors = [...this.state.errors, s.message];
    }
    const path = this.recorder.takePath();
    if (path) patch.trace = path;
    const ink = this.recorder.takeInk();
    if (ink) patch.ink = ink;
    const a = this.jobs.active;
    if (this.jobDirty && a) {
      this.jobDirty = false;
      patch.job = a.status;
      const timing = a.spec.timing;
      if (timing && a.spec.action.type === 'stream' && this.activeMove === this.state.plan) {
        const t = timeAt(timing, a.spec.action.plan.periodS, a.status.done);
        if (t !== this.state.playback.t) patch.playback = { ...this.state.playback, t };
      }
    }
    this.store.set(patch);
  }

  /**
   * Where the next job starts from: where the arm is told to be (the link's commanded joints, as
   * fresh as its last report), or where it is measured when the link does not say. A servo goes to
   * its command, so a plan from there continues it without a step; a plan from the measured joints
   * (potentiometers read to a count of their ADC, 0.26° on the Virtual Arduino) would re-command
   * the reading's error with each wait or pen step, and an arm that should hold still creeps.
   */
  planStart(): JointVector {
    return this.connection_?.status().commanded ?? this.state.q;
  }

  // ---------------------------------------------------------------- arm and target

  setArm(arm: ArmModel): void {
    void this.jobs.abort('the arm model changed');
    this.connection_?.setArm(arm);
    this.recorder.setArm(arm);
    this.recorder.takePath();
    this.recorder.takeInk();
    const s = this.state;
    // A plan for the old arm still being made is not shown.
    this.planSeq++;
    this.store.set({
      arm,
      plan: null,
      planMessage: null,
      planFailure: null,
      trace: [],
      ink: NO_INK,
      targetCheck: this.check(arm, s.target, s.elbow, s.q),
      playback: { ...s.playback, t: 0, state: 'idle' },
    });
  }

  private check(arm: ArmModel, target: Pose, elbow: ElbowPreference, current: JointVector): TargetCheck {
    try {
      // A chosen elbow is honoured or refused with why, never swapped for the other.
      const r = solve(arm, target, { current, prefer: elbow, strictElbow: elbow !== 'nearest' });
      return r.ok ? { ok: true, q: r.q } : { ok: false, message: r.message };
    } catch (e) {
      return { ok: false, message: e instanceof Error ? e.message : String(e) };
    }
  }

  /**
   * Set the target pen pose; solves IK at once. With `preview` (default) also re-plans the move
   * from the current pose so the views and plots show it (not played).
   */
  setTarget(target: Pose, options: { preview?: boolean } = {}): TargetCheck {
    const s = this.state;
    const targetCheck = this.check(s.arm, target, s.elbow, s.q);
    this.store.set({ target, targetCheck });
    if (options.preview ?? true) this.preview();
    return targetCheck;
  }

  setElbow(elbow: ElbowPreference): void {
    this.store.set({ elbow });
    this.setTarget(this.state.target);
  }

  setSettings(patch: Partial<MoveRequest>): void {
    this.store.set((s) => ({ settings: { ...s.settings, ...patch } }));
    if (this.state.playback.state === 'idle') this.preview();
  }

  /**
   * Stretch to fit: apply the shortest duration at which the refused move fits (the planner found
   * it by planning again, `planFailure.shortest`). False when there is none to apply.
   */
  stretchToFit(): boolean {
    const T = this.state.planFailure?.shortest;
    if (T === undefined) return false;
    this.setSettings({ duration: T });
    return true;
  }

  setVias(vias: readonly Pose[]): void {
    this.store.set({ vias });
  }

  /** Replace the program (already validated: parseProgram or the edits of src/program). */
  setProgram(program: Program): void {
    this.store.set({ program });
  }

  /** The Writing panel's font (the panel shows it; the settings keep it). */
  setWritingFont(writingFont: FontId): void {
    if (writingFont !== this.state.writingFont) this.store.set({ writingFont });
  }

  /**
   * Plan from the current pose to the target (not played), unless a move is playing. Resolves with
   * null when a newer plan was asked for before this one was made (it is then not shown).
   */
  preview(): Promise<ColumnPlanResult | null> {
    if (this.state.playback.state !== 'idle') return Promise.resolve(null);
    return this.planShown(this.poseRequest(), true);
  }

  /** Plan from the current pose to the target and show it; resolves with the result. */
  async plan(): Promise<ColumnPlanResult> {
    return (await this.planShown(this.poseRequest()))!;
  }

  /** Plan from the current pose through the via points (the last via point is the goal). */
  async planVias(): Promise<ColumnPlanResult> {
    const s = this.state;
    const r = await this.planShown({
      kind: 'vias',
      arm: s.arm,
      from: s.q,
      vias: s.vias,
      elbow: s.elbow,
      settings: s.settings,
    });
    return r!;
  }

  /** Plan a joint move from the current pose to q (with these settings) and show it. */
  async planJoints(q: JointVector, settings: MoveRequest = this.state.settings): Promise<ColumnPlanResult> {
    const s = this.state;
    return (await this.planShown({ kind: 'joints', arm: s.arm, from: s.q, to: q, settings }))!;
  }

  private poseRequest(): PlanRequest {
    const s = this.state;
    return { kind: 'pose', arm: s.arm, from: s.q, target: s.target, elbow: s.elbow, settings: s.settings };
  }

  /**
   * Plans the request in the worker and shows the answer, unless something newer was asked for
   * or shown meanwhile (a preview is also not shown once a move plays).
   */
  private planShown(request: PlanRequest, preview = false): Promise<ColumnPlanResult | null> {
    const seq = ++this.planSeq;
    const shown = this.movePlanner.plan(request, { preview }).then((r) => {
      if (r && seq === this.planSeq && (!preview || this.state.playback.state === 'idle')) this.applyPlan(r);
      return r;
    });
    this.planShownP = shown;
    return shown;
  }

  /** Resolves once the plan asked for last (a preview too) is shown, or dropped for a newer one. */
  async planned(): Promise<void> {
    for (let p = this.planShownP; ; p = this.planShownP) {
      await p;
      if (p === this.planShownP) return;
    }
  }

  /** Show a move planned elsewhere (the examples panel, a program's step); it plays from its own start pose. */
  setPlan(move: ColumnMove | null): void {
    this.planSeq++;
    this.store.set((s) => ({
      plan: move,
      planMessage: null,
      planFailure: null,
      playback: { ...s.playback, t: 0, state: 'idle' },
    }));
  }

  private applyPlan(r: ColumnPlanResult): void {
    this.store.set((s) =>
      r.ok
        ? {
            plan: r.move,
            planMessage: null,
            planFailure: null,
            playback: { ...s.playback, t: 0, state: 'idle' },
          }
        : {
            plan: null,
            planMessage: r.message,
            planFailure: r,
            playback: { ...s.playback, t: 0, state: 'idle' },
          },
    );
  }

  // ---------------------------------------------------------------- jobs

  /**
   * Run a job (on the one job runner, src/app/job-runner.ts): the one running is ended first
   * (aborted: replaced by this one). Resolves when the job has ended, with ok or the message the
   * page shows; a failure is also shown in the page's alert bar (an abort or an e-stop is not: the
   * e-stop says so itself).
   */
  run(spec: JobSpec): Promise<JobResult> {
    return this.jobs.run(spec);
  }

  /** What the page does as the runner reports a job: the store, the trace, the playback, errors. */
  private onJob(e: JobRunnerEvent): void {
    switch (e.type) {
      case 'start': {
        const spec = e.spec;
        this.activeMove = spec.timing ? this.state.plan : null;
        const continuePath = spec.action.type === 'slew' && e.replaced?.action.type === 'slew';
        this.recorder.startJob(spec.action.type === 'stream' ? spec.action.plan : null, {
          ...(spec.freshInk ? { freshInk: true } : {}),
          continuePath,
        });
        this.store.set((st) => ({
          job: e.job,
          ...(spec.timing
            ? { playback: { ...st.playback, t: spec.timing.fromT, state: 'playing' as const } }
            : {}),
        }));
        this.flush();
        return;
      }
      case 'change':
        // Progress comes at the link's rate: applied to the store once a frame (tick).
        if (e.event.type === 'progress') {
          this.jobDirty = true;
          this.recorder.progress(e.job.done);
        } else this.store.set({ job: e.job });
        return;
      case 'end':
        return this.onJobEnd(e);
    }
  }

  private onJobEnd(e: Extract<JobRunnerEvent, { type: 'end' }>): void {
    const { spec, result } = e;
    const status = result.job;
    if (!e.started) {
      // Refused at its start (no link, an e-stop): shown. Replaced before it started: not news.
      if (status?.phase === 'failed' && !result.ok) {
        this.store.set({ job: status });
        this.reportError(result.message);
      }
      return;
    }
    if (!status) return;
    if (status.phase === 'done') this.recorder.progress(status.total);
    this.recorder.endJob();
    this.jobDirty = false;
    this.flush();
    const move = this.activeMove;
    this.activeMove = null;
    this.store.set((st) => ({
      job: status,
      ...(spec.timing && move === st.plan
        ? {
            playback: {
              ...st.playback,
              state: 'idle' as const,
              t: status.phase === 'done' ? spec.timing.duration : st.playback.t,
            },
          }
        : {}),
    }));
    // A move ended by a lost link whose loss the alert bar already says (a pulled cable) is not
    // reported a second time: one event, one message.
    const lost = e.connection?.status();
    const said =
      lost?.state === 'disconnected' && lost.message !== null && this.state.errors.includes(lost.message);
    if (status.phase === 'failed' && status.message && !said) this.reportError(status.message);
  }

  /** Feed hold of the running stream (writing, a move): the arm pauses where it is. */
  hold(): void {
    if (this.jobs.hold() && this.jobs.active?.spec.timing)
      this.store.set((s) => ({ playback: { ...s.playback, state: 'paused' } }));
  }

  /** Resume the held job. */
  resume(): void {
    if (this.jobs.resume() && this.jobs.active?.spec.timing)
      this.store.set((s) => ({ playback: { ...s.playback, state: 'playing' } }));
  }

  /**
   * Abort the running job: the arm comes to rest where it is (a writing job then lifts the pen).
   * Resolves when it has ended.
   */
  abort(): Promise<void> {
    return this.jobs.abort(null);
  }

  // ---------------------------------------------------------------- moving

  /**
   * Go: plan from here to the target and play it (a move running now is ended first, so the new
   * one starts where the arm holds). Nothing moves when the target cannot be reached.
   */
  async go(options: MoveJobOptions = {}): Promise<ColumnPlanResult> {
    await this.jobs.abort('replaced by a new move');
    const r = await this.plan();
    if (!r.ok) return r;
    const run = await this.play(options);
    return run.ok ? r : { ok: false, message: run.message };
  }

  /** Drive the joints straight to q (the joint sliders); the link slews at the servos' speed. */
  moveJoints(q: JointVector, kind: Extract<JobKind, 'joints' | 'home'> = 'joints'): Promise<JobResult> {
    const label = kind === 'home' ? 'Home' : 'Joint move';
    return this.run({ kind, label, action: { type: 'slew', q } });
  }

  home(): Promise<JobResult> {
    return this.moveJoints(this.state.arm.home, 'home');
  }

  /** Lift or lower the pen where the arm is. */
  setPen(pen: PenState): Promise<JobResult> {
    return this.run({ kind: 'pen', label: `Pen ${pen}`, action: { type: 'pen', pen } });
  }

  /**
   * Play the plan from the scrub position (from the start when at the end), or resume a pause.
   * The pen stays as it is (up, unless it was put down).
   */
  async play(options: MoveJobOptions = {}): Promise<JobResult> {
    const a = this.jobs.active;
    if (a?.spec.timing && this.activeMove === this.state.plan) {
      if (a.status.phase === 'held') this.resume();
      return a.ended;
    }
    // The plan asked for last (a preview of the fields just changed) is what plays, not the one before.
    await this.planned();
    const s = this.state;
    let move = s.plan;
    if (!move) {
      const r = await this.plan();
      if (!r.ok) return { ok: false, job: null, message: r.message };
      move = r.move;
    }
    let fromT = s.playback.t >= move.duration - 1e-9 ? 0 : s.playback.t;
    // The arm moved since planning (a slider, another move): plan again from where it is.
    if (fromT === 0 && !same(move.from, s.q, 0.005) && move.space !== 'via') {
      const r =
        move.space === 'joint' && !s.targetCheck.ok ? await this.planJoints(move.to) : await this.plan();
      if (!r.ok) return { ok: false, job: null, message: r.message };
      move = r.move;
      fromT = 0;
    }
    const speed = this.state.playback.speed;
    const plan = columnsMotionPlan(move, { fromT, speed, pen: this.state.link.pen });
    const kind = options.kind ?? (move.space === 'via' ? 'via' : 'move');
    return this.run({
      kind,
      label: options.label ?? (kind === 'via' ? 'Move through the via points' : 'Move to the target'),
      action: { type: 'stream', plan },
      timing: { fromT, speed, duration: move.duration },
    });
  }

  /** Pause the move playing (feed hold); play() or resume() goes on. */
  pause(): void {
    if (this.state.playback.state === 'playing') this.hold();
  }

  /** Show the plan at time t (the ghost arm and the plot cursor); only when not playing. */
  scrub(t: number): void {
    const s = this.state;
    if (!s.plan || s.playback.state === 'playing') return;
    if (s.playback.state === 'paused') void this.jobs.abort('the time was moved');
    const tt = Math.max(0, Math.min(s.plan.duration, t));
    this.store.set({ playback: { ...this.state.playback, t: tt, state: 'idle' } });
  }

  setSpeed(speed: number): void {
    this.store.set((s) => ({ playback: { ...s.playback, speed } }));
  }

  /** The commanded joint angles of the plan at the playback time (for the scrub ghost). */
  planPose(): JointVector | null {
    const s = this.state;
    return s.plan ? sampleColumnsAt(s.plan.traj, s.playback.t) : null;
  }

  /** Forget the ink drawn so far. */
  clearInk(): void {
    this.recorder.clearInk();
    this.flush();
  }

  private requireConnection(): Connection {
    if (!this.connection_) throw new Error('No arm connected: choose a connection at the top of the page.');
    return this.connection_;
  }
}
