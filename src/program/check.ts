/**
 * Checking a program before anything moves: every step is planned from the pose the previous one
 * ends at, with the same planners and servo checks as the page's own moves (reach, joint limits,
 * speeds, accelerations), and compiled to the job the App runs. A program that fails anywhere is
 * refused as a whole, with the step number and why, so the arm never stops halfway through a
 * program because a later step was impossible.
 *
 * Units: the program is in page units (cm, degrees, s); the jobs in radians.
 */
import type { ArmModel, JointVector, Pose } from '../arm/model';
import { deg } from '../arm/units';
import {
  DEFAULT_SETTINGS,
  planJointMove,
  planMove,
  toMotionPlan,
  type MoveSettings,
  type PlannedMove,
} from '../app/plan';
import { planViaMove } from '../app/via';
import type { JobSpec } from '../app/job';
import type { MotionPlan, PenState } from '../connection/types';
import { buildWriting } from '../writing/job';
import { DEFAULT_AREA } from '../writing';
import { stepLabel } from './label';
import type { PagePose, Program, Step } from './types';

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
  readonly settings?: MoveSettings;
  /**
   * Plan from this step on (0-based, default 0), `start` being where the arm is before it: the
   * rest of a program stepped through one at a time, after the arm was moved in between. Steps
   * keep their numbers in the program.
   */
  readonly from?: number;
}

/** A step planned and ready to run. */
export interface CompiledStep {
  /** Its place in the program, 0-based. */
  readonly index: number;
  readonly step: Step;
  /** In the page's words: "Move to (12, 10, 90°)". */
  readonly label: string;
  readonly job: JobSpec;
  /** The planned move, for the plots (null for pen, wait and writing steps). */
  readonly move: PlannedMove | null;
  /** The joints (rad) and the pen when the step has ended. */
  readonly endQ: JointVector;
  readonly endPen: PenState;
  /** How long it takes, s. */
  readonly durationS: number;
}

export type ProgramCheck =
  | {
      readonly ok: true;
      readonly steps: readonly CompiledStep[];
      readonly durationS: number;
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
      readonly steps: readonly CompiledStep[];
    };

const toPose = (p: PagePose): Pose => ({ x: p.x, y: p.y, phi: deg(p.phi) });

function settingsFor(
  base: MoveSettings,
  s: { profile?: MoveSettings['profile']; duration?: number | 'auto' },
  space: MoveSettings['space'],
): MoveSettings {
  // A step's own timing, else 'auto': a program is planned as fast as the servos allow unless told.
  // The panel's boundary conditions and cruise speed belong to its own move, not to a program.
  return {
    ...DEFAULT_SETTINGS,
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
  { ok: true; c: Omit<CompiledStep, 'index' | 'step' | 'label'> } | { ok: false; message: string };

function planStep(
  arm: ArmModel,
  s: Step,
  q: JointVector,
  pen: PenState,
  base: MoveSettings,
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
 * Plans every step of a (validated) program from `start`, in order. Never throws: the first step
 * that cannot be done is the answer, "step 3 (Line to (30, 0, 0°)): beyond reach ...".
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
  const base = options.settings ?? DEFAULT_SETTINGS;
  let q = options.start;
  let pen: PenState = options.pen ?? 'up';
  let total = 0;
  const steps: CompiledStep[] = [];
  for (let i = from; i < program.steps.length; i++) {
    const s = program.steps[i]!;
    const label = stepLabel(s);
    let r: Planned;
    try {
      r = planStep(arm, s, q, pen, base, label);
    } catch (e) {
      r = { ok: false, message: e instanceof Error ? e.message : String(e) };
    }
    if (!r.ok)
      return {
        ok: false,
        step: i + 1,
        message: `step ${i + 1} (${label}): ${r.message}`,
        reason: r.message,
        steps,
      };
    steps.push({ index: i, step: s, label, ...r.c });
    q = r.c.endQ;
    pen = r.c.endPen;
    total += r.c.durationS;
  }
  return { ok: true, steps, durationS: total, endQ: q };
}
