/**
 * The one program sequencer: runs a program (src/program) one step's job after the other on the
 * job runner (./job-runner.ts). The page's Program panel, the scripting API (`window.arm3r`,
 * through the App's one instance, so there is one sequencer and one planner worker in the page)
 * and the command line (`arm3r run`, cli/program-run.ts) all run programs here, so a program does
 * the same from a click, from a script and from a terminal. No DOM, no Node: the checker and the
 * compiler come through `ProgramPlanning` (the page's worker, web/state/program-planner.ts; the
 * CLI's in-thread one, ./program-planning.ts), the time from the job runner's Clock.
 *
 * A program is checked as a whole from where the arm is (checkProgram: every step planned from the
 * pose the previous one ends at, within reach, limits and the servos' speeds, the whole within an
 * hour) before anything moves; a program that fails anywhere is refused with the step number and
 * why. The next step is compiled while one runs. Then:
 *
 * - run(program): every step in order; with `loop`, again from where it ended (each pass checked
 *   before it starts: a pass that would fail is refused before it moves) until stop().
 * - step(program): the next step only. When the arm was moved since the last step (a drag, a
 *   slider), the rest of the program is checked again from where it is now.
 * - stop(): the running step is aborted (the arm comes to rest where it is) and the run ends.
 *
 * One run at a time, as one job at a time: a run started while another runs replaces it (the
 * running step is aborted, "replaced by a new move", as a new job replaces the one running). Each
 * step is one job, so E-STOP, the link closing or another move end the run too, with the job's
 * message. A step is done when its job is (the job runner's one rule). Progress (the step, the
 * pass, the planned seconds done) is in `store`; every check and step is also an event
 * (`subscribe`), stamped with the clock's time.
 */
import type { ArmModel, JointVector } from '../arm/model';
import type { PenState } from '../connection/types';
import type { CheckedStep, CheckOptions, ProgramCheck } from '../program/check';
import type { JobSpec } from './job';
import type { PlannedMove } from './plan';
import type { Program } from '../program/types';
import { fractionDone } from './job';
import type { JobResult, JobRunner } from './job-runner';
import { createStore, type Store } from './store';

export interface CheckProgress {
  readonly done: number;
  readonly total: number;
}

/** What the sequencer needs of a step's planned move: its duration (s), and it is shown as it is. */
export interface RunMove {
  readonly duration: number;
}

/**
 * A compiled step as the sequencer runs it: its job, and its move in the planner's shape (the
 * page's worker hands moves over in columns, src/app/move-columns.ts; the CLI's in-thread planner
 * as rows, src/program/check.ts).
 */
export interface RunStep<M extends RunMove> extends CheckedStep {
  readonly job: JobSpec;
  readonly move: M | null;
}

export type RunCompile<M extends RunMove> =
  { readonly ok: true; readonly step: RunStep<M> } | { readonly ok: false; readonly message: string };

/** Checks and compiles programs: in the page's worker, or in the caller's thread. */
export interface ProgramPlanning<M extends RunMove = PlannedMove> {
  check(
    arm: ArmModel,
    program: Program,
    options: Omit<CheckOptions, 'onStep'>,
    onProgress?: (p: CheckProgress) => void,
  ): Promise<ProgramCheck>;
  compile(arm: ArmModel, step: CheckedStep): Promise<RunCompile<M>>;
}

/** What a program runs on. */
export interface ProgramHost<M extends RunMove = PlannedMove> {
  readonly jobs: JobRunner;
  readonly planner: ProgramPlanning<M>;
  /** The arm model the program is planned for. */
  arm(): ArmModel;
  /** Where the next step starts: the joints (rad) and the pen. */
  start(): { readonly q: JointVector; readonly pen: PenState };
  /** Show a step's move before it runs (the page's plots and planned path). */
  showPlan?(move: M): void;
}

export type ProgramRunMode = 'run' | 'loop' | 'step';

export interface ProgramRunState {
  /** True while a step's job runs (in any mode). */
  readonly running: boolean;
  /** How the program was last started, or null before it ever was. */
  readonly mode: ProgramRunMode | null;
  /** The program running, or the last one run or checked (the panel shows only its own). */
  readonly program: Program | null;
  /** The step running, or the last one run (0-based), or null. */
  readonly current: number | null;
  /** The step step() runs next (0-based). */
  readonly next: number;
  /** Passes through the whole program completed since run() started (a loop counts them). */
  readonly passes: number;
  /** Planned time of this pass done so far and in all, s. */
  readonly doneS: number;
  readonly totalS: number;
  /** The check being made: steps checked of how many, or null. */
  readonly checking: CheckProgress | null;
  /** The step the last check refused (1-based) and why, or null. */
  readonly refused: { readonly step: number; readonly message: string } | null;
  /** How the last run ended when it did not finish (stopped, E-STOP, replaced), or null. */
  readonly message: string | null;
}

export type ProgramRunResult =
  | { readonly ok: true; readonly passes: number }
  | {
      readonly ok: false;
      /** The step (1-based) refused or not finished, or null when none had started. */
      readonly step: number | null;
      readonly message: string;
      /** The same without the step: what the page says of that move made on its own. */
      readonly reason: string;
      /** Refused by the check (nothing of it moved), a step that did not finish, or stopped. */
      readonly end: 'refused' | 'failed' | 'stopped';
    };

/** What a run does, in order, with the clock's time (ms). */
export type ProgramEvent =
  /** The check passed: its steps, their planned seconds and where the last one ends (rad). */
  | {
      readonly type: 'checked';
      readonly steps: number;
      readonly durationS: number;
      readonly endQ: JointVector;
      readonly at: number;
    }
  /** A step starts: its index in the program (0-based) and its label. */
  | { readonly type: 'step'; readonly index: number; readonly label: string; readonly at: number }
  | {
      readonly type: 'step-end';
      readonly index: number;
      readonly ok: boolean;
      readonly message: string | null;
      readonly at: number;
    };

const IDLE: ProgramRunState = {
  running: false,
  mode: null,
  program: null,
  current: null,
  next: 0,
  passes: 0,
  doneS: 0,
  totalS: 0,
  checking: null,
  refused: null,
  message: null,
};

/** The arm counts as where a step left it within this (rad, 0.3°): a drag or a slider moves it more. */
const SAME_POSE_RAD = 0.005;
const samePose = (a: JointVector, b: JointVector) => a.every((v, j) => Math.abs(v - b[j]!) <= SAME_POSE_RAD);

type Failure = Extract<ProgramRunResult, { ok: false }>;

export class ProgramRunner<M extends RunMove = PlannedMove> {
  readonly store: Store<ProgramRunState> = createStore(IDLE);
  /** Set by stop() (the user's) or by a run replacing this one: the run ends after its step. */
  private stopping: 'stop' | 'replaced' | null = null;
  /** The run going on now, until it has ended. */
  private current: Promise<ProgramRunResult> | null = null;
  /** The compiled rest of the program stepped through, and the program it was compiled from. */
  private stepped: { program: Program; steps: readonly CheckedStep[] } | null = null;
  /** The step job running now: its planned duration and where the pass stood before it, s. */
  private currentStep: { durationS: number; beforeS: number } | null = null;
  private readonly listeners = new Set<(e: ProgramEvent) => void>();

  constructor(private readonly host: ProgramHost<M>) {
    host.jobs.subscribe((e) => {
      const c = this.currentStep;
      if (!c || e.type !== 'change' || e.event.type !== 'progress') return;
      this.store.set({ doneS: c.beforeS + c.durationS * fractionDone(e.job) });
    });
  }

  get state(): ProgramRunState {
    return this.store.get();
  }

  /** The checker and compiler (the scripting API's plan() uses them too). */
  get planner(): ProgramPlanning<M> {
    return this.host.planner;
  }

  /** Hear every check and step of every run; returns the unsubscribe function. */
  subscribe(listener: (e: ProgramEvent) => void): () => void {
    this.listeners.add(listener);
    return () => void this.listeners.delete(listener);
  }

  /** Check the program from where the arm is now (or from step `from`); nothing moves. */
  async check(program: Program, from = 0): Promise<ProgramCheck> {
    const start = this.host.start();
    this.store.set({ program, checking: { done: 0, total: program.steps.length - from } });
    const r = await this.host.planner.check(
      this.host.arm(),
      program,
      { start: start.q, pen: start.pen, from },
      (p) => this.store.set({ checking: p }),
    );
    this.store.set({ checking: null, refused: r.ok ? null : { step: r.step, message: r.message } });
    if (r.ok) this.emit({ type: 'checked', steps: r.steps.length, durationS: r.durationS, endQ: r.endQ });
    return r;
  }

  /** Run the whole program (again and again with `loop`, until stop()). */
  run(program: Program, options: { loop?: boolean } = {}): Promise<ProgramRunResult> {
    return this.exclusive(program, options.loop ? 'loop' : 'run', () =>
      this.runPasses(program, options.loop ?? false),
    );
  }

  /**
   * Run the next step only (the first after the last one, or after the end of the program). The
   * rest of the program is checked from where the arm is first, when the arm moved since.
   */
  step(program: Program): Promise<ProgramRunResult> {
    return this.exclusive(program, 'step', () => this.runNext(program));
  }

  /** One run at a time: a run going on is replaced (its step aborted) before this one starts. */
  private async exclusive(
    program: Program,
    mode: ProgramRunMode,
    body: () => Promise<ProgramRunResult>,
  ): Promise<ProgramRunResult> {
    while (this.current) {
      const old = this.current;
      this.stopping = 'replaced';
      await this.host.jobs.abort('replaced by a new move');
      await old;
    }
    this.stopping = null;
    this.store.set({ running: true, mode, program, message: null, doneS: 0 });
    const run = (async () => {
      try {
        return await body();
      } finally {
        this.currentStep = null;
        this.current = null;
        this.store.set({ running: false });
      }
    })();
    this.current = run;
    return run;
  }

  private async runPasses(program: Program, loop: boolean): Promise<ProgramRunResult> {
    this.stepped = null;
    let passes = 0;
    this.store.set({ passes, next: 0, current: null });
    for (;;) {
      const c = await this.check(program);
      if (this.stopping) return this.stopped(null);
      if (!c.ok) {
        const message = passes > 0 ? `pass ${passes + 1} was not started: ${c.message}` : c.message;
        this.store.set({ message: passes > 0 ? message : null });
        return { ok: false, step: c.step, message, reason: c.reason, end: 'refused' };
      }
      const end = await this.runSteps(c.steps, c.durationS);
      if (!end.ok) return end;
      passes++;
      this.store.set({ passes, next: 0 });
      if (!loop) return { ok: true, passes };
      if (this.stopping) return this.stopped(null);
    }
  }

  private async runNext(program: Program): Promise<ProgramRunResult> {
    let next = this.stepped?.program === program ? this.state.next : 0;
    if (next >= program.steps.length) next = 0;
    let steps = this.stepped?.program === program ? this.stepped.steps : null;
    const first = steps?.[0];
    if (!first || first.index !== next || !samePose(this.startOf(first), this.host.start().q)) {
      const c = await this.check(program, next);
      if (!c.ok) {
        this.stepped = null;
        return { ok: false, step: c.step, message: c.message, reason: c.reason, end: 'refused' };
      }
      steps = c.steps;
    }
    if (this.stopping) return this.stopped(next);
    const [one, ...rest] = steps!;
    this.store.set({ next });
    const end = await this.runSteps([one!], one!.durationS);
    if (!end.ok) {
      this.stepped = null;
      return end;
    }
    this.stepped = { program, steps: rest };
    this.store.set({ next: next + 1 });
    return { ok: true, passes: next + 1 === program.steps.length ? 1 : 0 };
  }

  /** Forget where stepping was (the program was edited): the next step() starts at step 1. */
  reset(): void {
    if (this.state.running) return;
    this.stepped = null;
    this.store.set({ next: 0, current: null, doneS: 0, refused: null, message: null });
  }

  /** Stop the run: the step running is aborted, the arm comes to rest where it is. */
  async stop(): Promise<void> {
    const run = this.current;
    if (!run) return;
    this.stopping = 'stop';
    await this.host.jobs.abort();
    await run;
  }

  /** Where the arm must be for the first of these checked steps: the step before it ended there. */
  private startOf(step: CheckedStep): JointVector {
    // A step starts at the pose it was checked from; a pen step does not move, so it starts
    // wherever the arm is.
    return step.step.kind === 'pen' ? this.host.start().q : step.startQ;
  }

  private compile(step: CheckedStep): Promise<RunCompile<M>> {
    return this.host.planner.compile(this.host.arm(), step);
  }

  private async runSteps(steps: readonly CheckedStep[], totalS: number): Promise<ProgramRunResult> {
    this.store.set({ totalS, doneS: 0 });
    let beforeS = 0;
    // The next step is compiled while this one runs.
    let next: Promise<RunCompile<M>> | null = steps[0] ? this.compile(steps[0]) : null;
    for (let i = 0; i < steps.length; i++) {
      const c = await next!;
      next = i + 1 < steps.length ? this.compile(steps[i + 1]!) : null;
      if (this.stopping) return this.stopped(steps[i]!.index);
      if (!c.ok) {
        this.store.set({ message: c.message });
        return {
          ok: false,
          step: steps[i]!.index + 1,
          message: c.message,
          reason: c.message,
          end: 'refused',
        };
      }
      const s = c.step;
      this.currentStep = { durationS: s.durationS, beforeS };
      this.store.set({ current: s.index, next: s.index });
      this.emit({ type: 'step', index: s.index, label: s.label });
      // A move's plan is shown (the plots, the planned path) and its time line followed.
      if (s.move) this.host.showPlan?.(s.move);
      const timing = s.move ? { fromT: 0, speed: 1, duration: s.move.duration } : undefined;
      const r: JobResult = await this.host.jobs.run(timing ? { ...s.job, timing } : s.job);
      this.currentStep = null;
      this.emit({ type: 'step-end', index: s.index, ok: r.ok, message: r.ok ? null : r.message });
      if (!r.ok) {
        if (this.stopping === 'stop') return this.stopped(s.index);
        this.store.set({ message: r.message });
        const message = `step ${s.index + 1} (${s.label}): ${r.message}`;
        return { ok: false, step: s.index + 1, message, reason: r.message, end: 'failed' };
      }
      beforeS += s.durationS;
      this.store.set({ doneS: beforeS });
    }
    return { ok: true, passes: 1 };
  }

  private stopped(index: number | null): Failure {
    const replaced = this.stopping === 'replaced';
    const message = replaced ? 'the program was replaced by a new move' : 'the program was stopped';
    this.store.set({ message: replaced ? 'Replaced by a new move.' : 'Stopped.' });
    return { ok: false, step: index === null ? null : index + 1, message, reason: message, end: 'stopped' };
  }

  private emit(e: DistributiveOmit<ProgramEvent, 'at'>): void {
    const ev = { ...e, at: this.host.jobs.clock.now() } as ProgramEvent;
    for (const l of [...this.listeners]) l(ev);
  }
}

type DistributiveOmit<T, K extends PropertyKey> = T extends unknown ? Omit<T, K> : never;
