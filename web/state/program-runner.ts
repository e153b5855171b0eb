/**
 * Runs a program (src/program) through the App, one step's job after the other: the one sequencer
 * the Program panel and the scripting API share, so a program does the same from a click and from
 * a script.
 *
 * A program is checked as a whole from where the arm is (checkProgram: every step planned from the
 * pose the previous one ends at, within reach, limits and the servos' speeds, the whole within an
 * hour) before anything moves; a program that fails anywhere is refused with the step number and
 * why. The check, and each step's job, are planned in the program planner's worker
 * (program-planner.ts), so the page keeps serving the link and the user meanwhile; the next step
 * is compiled while one runs. Then:
 *
 * - run(program): every step in order; with `loop`, again from where it ended (each pass checked
 *   before it starts: a pass that would fail is refused before it moves) until stop().
 * - step(program): the next step only. When the arm was moved since the last step (a drag, a
 *   slider), the rest of the program is checked again from where it is now.
 * - stop(): the running step is aborted (the arm comes to rest where it is) and the run ends.
 *
 * Each step is one App job, so E-STOP, the link closing or another move started in the page end
 * the run too, with the App's message. Progress (the step, the pass, the planned seconds done) is
 * in `store`, updated as the App reports the job's progress.
 */
import type { JointVector } from '../../src/arm';
import { createStore, type Store } from '../../src/app/store';
import { fractionDone } from '../../src/app/job';
import type { CheckedStep, ProgramCheck } from '../../src/program/check';
import type { PageStepCompile } from '../../src/program/pack';
import type { Program } from '../../src/program/types';
import type { App } from './app';
import { ProgramPlanner, type CheckProgress } from './program-planner';

export type ProgramRunMode = 'run' | 'loop' | 'step';

export interface ProgramRunState {
  /** True while a step's job runs (in any mode). */
  readonly running: boolean;
  /** How the program was last started, or null before it ever was. */
  readonly mode: ProgramRunMode | null;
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
    };

const IDLE: ProgramRunState = {
  running: false,
  mode: null,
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

export class ProgramRunner {
  readonly store: Store<ProgramRunState> = createStore(IDLE);
  /** Set by stop(): the run ends after the step running now. */
  private stopping = false;
  /** The compiled rest of the program stepped through, and the program it was compiled from. */
  private stepped: { program: Program; steps: readonly CheckedStep[] } | null = null;
  /** Checks and compiles programs off the main thread (the scripting API's plan() uses it too). */
  readonly planner = new ProgramPlanner();
  /** The step job running now: its planned duration and where the pass stood before it, s. */
  private currentStep: { durationS: number; beforeS: number } | null = null;

  constructor(private readonly app: App) {
    app.store.subscribe((s, prev) => {
      const c = this.currentStep;
      if (!c || s.job === prev.job || !s.job) return;
      this.store.set({ doneS: c.beforeS + c.durationS * fractionDone(s.job) });
    });
  }

  get state(): ProgramRunState {
    return this.store.get();
  }

  /** Check the program from where the arm is now (or from step `from`); nothing moves. */
  async check(program: Program, from = 0): Promise<ProgramCheck> {
    const s = this.app.state;
    this.store.set({ checking: { done: 0, total: program.steps.length - from } });
    const r = await this.planner.check(
      s.arm,
      program,
      { start: this.app.planStart(), pen: s.link.pen, from },
      (p) => this.store.set({ checking: p }),
    );
    this.store.set({ checking: null, refused: r.ok ? null : { step: r.step, message: r.message } });
    return r;
  }

  /** Run the whole program (again and again with `loop`, until stop()). */
  run(program: Program, options: { loop?: boolean } = {}): Promise<ProgramRunResult> {
    return this.exclusive(options.loop ? 'loop' : 'run', () =>
      this.runPasses(program, options.loop ?? false),
    );
  }

  /**
   * Run the next step only (the first after the last one, or after the end of the program). The
   * rest of the program is checked from where the arm is first, when the arm moved since.
   */
  step(program: Program): Promise<ProgramRunResult> {
    return this.exclusive('step', () => this.runNext(program));
  }

  /** One run at a time: `running` from the check until the last step has ended. */
  private async exclusive(
    mode: ProgramRunMode,
    body: () => Promise<ProgramRunResult>,
  ): Promise<ProgramRunResult> {
    if (this.state.running) return this.busy();
    this.stopping = false;
    this.store.set({ running: true, mode, message: null, doneS: 0 });
    try {
      return await body();
    } finally {
      this.currentStep = null;
      this.store.set({ running: false });
    }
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
        return { ok: false, step: c.step, message, reason: c.reason };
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
    if (!first || first.index !== next || !samePose(this.startOf(first), this.app.planStart())) {
      const c = await this.check(program, next);
      if (!c.ok) {
        this.stepped = null;
        return { ok: false, step: c.step, message: c.message, reason: c.reason };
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
    if (!this.state.running) return;
    this.stopping = true;
    await this.app.abort();
  }

  /** Where the arm must be for the first of these checked steps: the step before it ended there. */
  private startOf(step: CheckedStep): JointVector {
    // A step starts at the pose it was checked from; a pen step does not move, so it starts
    // wherever the arm is.
    return step.step.kind === 'pen' ? this.app.planStart() : step.startQ;
  }

  private compile(step: CheckedStep): Promise<PageStepCompile> {
    return this.planner.compile(this.app.state.arm, step);
  }

  private async runSteps(steps: readonly CheckedStep[], totalS: number): Promise<ProgramRunResult> {
    this.store.set({ totalS, doneS: 0 });
    let beforeS = 0;
    // The next step is compiled in the worker while this one runs.
    let next: Promise<PageStepCompile> | null = steps[0] ? this.compile(steps[0]) : null;
    for (let i = 0; i < steps.length; i++) {
      const c = await next!;
      next = i + 1 < steps.length ? this.compile(steps[i + 1]!) : null;
      if (this.stopping) return this.stopped(steps[i]!.index);
      if (!c.ok) {
        this.store.set({ message: c.message });
        return { ok: false, step: steps[i]!.index + 1, message: c.message, reason: c.message };
      }
      const s = c.step;
      this.currentStep = { durationS: s.durationS, beforeS };
      this.store.set({ current: s.index, next: s.index });
      // A move's plan is shown (the plots, the planned path) and its time line followed.
      if (s.move) this.app.setPlan(s.move);
      const timing = s.move ? { fromT: 0, speed: 1, duration: s.move.duration } : undefined;
      const r = await this.app.run(timing ? { ...s.job, timing } : s.job);
      this.currentStep = null;
      if (!r.ok) {
        if (this.stopping) return this.stopped(s.index);
        this.store.set({ message: r.message });
        const message = `step ${s.index + 1} (${s.label}): ${r.message}`;
        return { ok: false, step: s.index + 1, message, reason: r.message };
      }
      beforeS += s.durationS;
      this.store.set({ doneS: beforeS });
    }
    return { ok: true, passes: 1 };
  }

  private stopped(index: number | null): ProgramRunResult {
    const message = 'the program was stopped';
    this.store.set({ message: 'Stopped.' });
    return { ok: false, step: index === null ? null : index + 1, message, reason: message };
  }

  private busy(): ProgramRunResult {
    const message = 'a program is running: stop it first';
    return { ok: false, step: null, message, reason: message };
  }
}
