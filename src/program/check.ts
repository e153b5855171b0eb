/**
 * Checking a program before anything moves: every step is planned from the pose the previous one
 * ends at, with the same planners and servo checks as the page's own moves (reach, joint limits,
 * speeds, accelerations). A program that fails anywhere is refused as a whole, with the step
 * number and why, so the arm never stops halfway through a program because a later step was
 * impossible.
 *
 * The whole program is bounded: it may last at most MAX_PROGRAM_S (an hour) and stream at most
 * MAX_PROGRAM_SAMPLES setpoints (src/program/validate.ts says why), counted as it is planned, so
 * 500 joint moves of 300 s are refused at the 13th, after about a second of planning, not after
 * gigabytes.
 *
 * The check keeps no trajectory: each step is planned, measured (its end, its duration, its
 * setpoints) and dropped, so its memory is that of one step. Running a step compiles it again
 * (compileStep: the same planners from the same start, so the same plan) into the job the App, or
 * the command line, runs. The page does both in its planning worker (planner-service.ts).
 *
 * Units: the program is in page units (cm, degrees, s); the jobs in radians.
 */
import type { ArmModel, JointVector, Pose } from '../arm/model';
import { deg } from '../arm/units';
import {
  DEFAULT_MOVE,
  planJointMove,
  planMove,
  toMotionPlan,
  type MoveRequest,
  type PlannedMove,
} from '../app/plan';
import { planViaMove } from '../app/via';
import type { JobSpec } from '../app/job';
import type { MotionPlan, PenState } from '../connection/types';
import { buildWriting } from '../writing/job';
import { DEFAULT_AREA } from '../writing';
import { stepLabel } from './label';
import type { PagePose, Program, Step } from './types';
import { MAX_PROGRAM_S, MAX_PROGRAM_SAMPLES, programTooLong } from './validate';

export { stepLabel };

/** Setpoint period of a wait, s: the arm holds still, so a coarse period does. */
export const WAIT_PERIOD_S = 0.1;
/** Letter height of a write step without one, cm (the Writing panel's default). */
export const DEFAULT_LETTER_CM = 2;

export interface CheckOptions {
  /** Where the arm is when the program starts (rad). */
  readonly start: JointVector;
  /** The pen when it starts (default up). */
  readonly pen?: PenState;
  /** The page's move settings the steps' own options override (default: quintic, periodS 0.02). */
  readonly settings?: MoveRequest;
  /**
   * Plan from this step on (0-based, default 0), `start` being where the arm is before it: the
   * rest of a program stepped through one at a time, after the arm was moved in between. Steps
   * keep their numbers in the program.
   */
  readonly from?: number;
  /** Called after each step is checked: steps done, steps to check (progress for the page). */
  readonly onStep?: (done: number, total: number) => void;
}

/** A step checked: where it starts and ends, how long it takes (its plan is not kept). */
export interface CheckedStep {
  /** Its place in the program, 0-based. */
  readonly index: number;
  readonly step: Step;
  /** In the page's words: "Move to (12, 10, 90°)". */
  readonly label: string;
  /** The joints (rad) and the pen the step starts from. */
  readonly startQ: JointVector;
  readonly startPen: PenState;
  /** The joints (rad) and the pen when the step has ended. */
  readonly endQ: JointVector;
  readonly endPen: PenState;
  /** How long it takes, s. */
  readonly durationS: number;
  /** Setpoints it streams (0 for a pen step). */
  readonly samples: number;
}

/** A step planned and ready to run. */
export interface CompiledStep extends CheckedStep {
  readonly job: JobSpec;
  /** The planned move, for the plots (null for pen, wait and writing steps). */
  readonly move: PlannedMove | null;
}

export type ProgramCheck =
  | {
      readonly ok: true;
      readonly steps: readonly CheckedStep[];
      readonly durationS: number;
      /** Setpoints streamed by all the steps. */
      readonly samples: number;
      readonly endQ: JointVector;
    }
  | {
      readonly ok: false;
      /** The failing step, 1-based (0 for a program with no steps). */
      readonly step: number;
      readonly message: string;
      /** Why, without the step: what the page says of the same move made on its own. */
      readonly reason: string;
      /** The steps before it, which would pass. */
      readonly steps: readonly CheckedStep[];
    };

const toPose = (p: PagePose): Pose => ({ x: p.x, y: p.y, phi: deg(p.phi) });

function settingsFor(
  base: MoveRequest,
  s: { profile?: MoveRequest['profile']; duration?: number | 'auto' },
  space: MoveRequest['space'],
): MoveRequest {
  // A step's own timing, else 'auto': a program is planned as fast as the servos allow unless told.
  // The panel's boundary conditions and cruise speed belong to its own move, not to a program.
  return {
    ...DEFAULT_MOVE,
    periodS: base.periodS,
    profile: s.profile ?? base.profile,
    duration: s.duration ?? 'auto',
    space,
  };
}

const lastQ = (plan: MotionPlan): JointVector => plan.setpoints[plan.setpoints.length - 1]!.q;

function holdPlan(q: JointVector, pen: PenState, seconds: number): MotionPlan {
  const n = Math.max(1, Math.ceil(seconds / WAIT_PERIOD_S - 1e-9));
  return { periodS: WAIT_PERIOD_S, setpoints: Array.from({ length: n + 1 }, () => ({ q, pen })) };
}

type Planned =
  | {
      ok: true;
      c: Pick<CompiledStep, 'job' | 'move' | 'endQ' | 'endPen' | 'durationS'>;
    }
  | { ok: false; message: string };

/** Setpoints a job streams. */
const samplesOf = (job: JobSpec) => (job.action.type === 'stream' ? job.action.plan.setpoints.length : 0);

/** A step's duration as the program states it (a timed move, a wait), or 0 until it is planned. */
const statedS = (s: Step) =>
  s.kind === 'wait' ? s.seconds : 'duration' in s && typeof s.duration === 'number' ? s.duration : 0;

/** Plans one step from where the arm is; never throws. */
function planSafely(
  arm: ArmModel,
  s: Step,
  q: JointVector,
  pen: PenState,
  base: MoveRequest,
  label: string,
): Planned {
  try {
    return planStep(arm, s, q, pen, base, label);
  } catch (e) {
    return { ok: false, message: e instanceof Error ? e.message : String(e) };
  }
}

function planStep(
  arm: ArmModel,
  s: Step,
  q: JointVector,
  pen: PenState,
  base: MoveRequest,
  label: string,
): Planned {
  const streamed = (move: PlannedMove, kind: JobSpec['kind']): Planned => ({
    ok: true,
    c: {
      job: { kind, label, action: { type: 'stream', plan: toMotionPlan(move, { pen }) } },
      move,
      endQ: move.to,
      endPen: pen,
      durationS: move.duration,
    },
  });
  switch (s.kind) {
    case 'move':
    case 'line': {
      const r = planMove(
        arm,
        q,
        toPose(s.pose),
        s.elbow ?? 'nearest',
        settingsFor(base, s, s.kind === 'move' ? 'joint' : 'cartesian'),
      );
      return r.ok ? streamed(r.move, 'move') : { ok: false, message: r.message };
    }
    case 'joints': {
      const to = s.q.map(deg) as unknown as JointVector;
      const r = planJointMove(arm, q, to, settingsFor(base, s, 'joint'));
      return r.ok ? streamed(r.move, 'joints') : { ok: false, message: r.message };
    }
    case 'home': {
      const r = planJointMove(arm, q, arm.home, settingsFor(base, s, 'joint'));
      return r.ok ? streamed(r.move, 'home') : { ok: false, message: r.message };
    }
    case 'via': {
      const r = planViaMove(
        arm,
        q,
        s.points.map(toPose),
        s.elbow ?? 'nearest',
        settingsFor(base, s, s.space ?? 'joint'),
      );
      return r.ok ? streamed(r.move, 'via') : { ok: false, message: r.message };
    }
    case 'pen':
      return {
        ok: true,
        c: {
          job: { kind: 'pen', label, action: { type: 'pen', pen: s.pen } },
          move: null,
          endQ: q,
          endPen: s.pen,
          durationS: 0,
        },
      };
    case 'wait':
      return {
        ok: true,
        c: {
          job: { kind: 'wait', label, action: { type: 'stream', plan: holdPlan(q, pen, s.seconds) } },
          move: null,
          endQ: q,
          endPen: pen,
          durationS: s.seconds,
        },
      };
    case 'write': {
      const w = buildWriting(arm, {
        source: { kind: 'text', text: s.text, ...(s.font ? { font: s.font } : {}) },
        area: {
          x: s.x ?? DEFAULT_AREA.x,
          y: s.y ?? DEFAULT_AREA.y,
          angle: 0,
          letterHeight: s.height ?? DEFAULT_LETTER_CM,
        },
        phi: 'auto',
        corners: 'blend',
        start: q,
      });
      if (!w.ok) return { ok: false, message: w.message };
      return {
        ok: true,
        c: {
          job: { kind: 'writing', label, action: { type: 'stream', plan: w.plan.plan }, liftOnAbort: true },
          move: null,
          endQ: lastQ(w.plan.plan),
          endPen: 'up',
          durationS: w.plan.durationS,
        },
      };
    }
  }
}

/**
 * Plans every step of a (validated) program from `start`, in order, within the program's bounds.
 * Never throws: the first step that cannot be done is the answer, "step 3 (Line to (30, 0, 0°)):
 * beyond reach ...". Keeps no plan (compileStep makes a checked step's job).
 */
export function checkProgram(arm: ArmModel, program: Program, options: CheckOptions): ProgramCheck {
  const from = Math.max(0, Math.floor(options.from ?? 0));
  if (program.steps.length === 0)
    return {
      ok: false,
      step: 0,
      message: 'the program has no steps: add one (Teach adds the arm’s pose)',
      reason: 'the program has no steps',
      steps: [],
    };
  if (from >= program.steps.length)
    return {
      ok: false,
      step: 0,
      message: `the program has ${program.steps.length} steps; there is no step ${from + 1} to start from`,
      reason: `there is no step ${from + 1}`,
      steps: [],
    };
  const base = options.settings ?? DEFAULT_MOVE;
  let q = options.start;
  let pen: PenState = options.pen ?? 'up';
  let total = 0;
  let samples = 0;
  const steps: CheckedStep[] = [];
  for (let i = from; i < program.steps.length; i++) {
    const s = program.steps[i]!;
    const label = stepLabel(s);
    const refuse = (reason: string): ProgramCheck => ({
      ok: false,
      step: i + 1,
      message: `step ${i + 1} (${label}): ${reason}`,
      reason,
      steps,
    });
    // A step whose stated time alone is too much is refused before it is planned.
    if (total + statedS(s) > MAX_PROGRAM_S) return refuse(tooLong(total + statedS(s)));
    const r = planSafely(arm, s, q, pen, base, label);
    if (!r.ok) return refuse(r.message);
    const n = samplesOf(r.c.job);
    if (total + r.c.durationS > MAX_PROGRAM_S) return refuse(tooLong(total + r.c.durationS));
    if (samples + n > MAX_PROGRAM_SAMPLES)
      return refuse(
        `the program streams ${samples + n} setpoints by the end of this step; a whole program streams at most ${MAX_PROGRAM_SAMPLES} (an hour at the page's 20 ms period)`,
      );
    steps.push({
      index: i,
      step: s,
      label,
      startQ: q,
      startPen: pen,
      endQ: r.c.endQ,
      endPen: r.c.endPen,
      durationS: r.c.durationS,
      samples: n,
    });
    q = r.c.endQ;
    pen = r.c.endPen;
    total += r.c.durationS;
    samples += n;
    options.onStep?.(i + 1 - from, program.steps.length - from);
  }
  return { ok: true, steps, durationS: total, samples, endQ: q };
}

const tooLong = (s: number) =>
  `the program lasts ${Math.round(s)} s by the end of this step; ${programTooLong}`;

export type StepCompile =
  { readonly ok: true; readonly step: CompiledStep } | { readonly ok: false; readonly message: string };

/** Ends within this (rad) are the same end: the plan is the same computation from the same start. */
const SAME_END_RAD = 1e-9;

/**
 * The job of a checked step, planned again from where the check planned it (`settings` as the
 * check had them): the same planners on the same inputs give the same plan. Never throws; a plan
 * that ended elsewhere than the check said (it cannot, but nothing unchecked is run) is refused.
 */
export function compileStep(
  arm: ArmModel,
  checked: CheckedStep,
  settings: MoveRequest = DEFAULT_MOVE,
): StepCompile {
  const { index, step, label, startQ, startPen } = checked;
  const r = planSafely(arm, step, startQ, startPen, settings, label);
  if (!r.ok) return { ok: false, message: `step ${index + 1} (${label}): ${r.message}` };
  const same =
    r.c.endPen === checked.endPen &&
    samplesOf(r.c.job) === checked.samples &&
    r.c.endQ.every((v, j) => Math.abs(v - checked.endQ[j]!) <= SAME_END_RAD);
  if (!same)
    return {
      ok: false,
      message: `step ${index + 1} (${label}) planned differently from its check: check the program again`,
    };
  return { ok: true, step: { ...checked, ...r.c } };
}
