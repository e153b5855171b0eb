/**
 * `arm3r.plan(what, options)`: a step or a whole program planned and checked as it would run from
 * where the arm is (or from `options.from`), with the same checker the program runner uses
 * (src/program/check.ts: reach, joint limits, the servos' speeds and accelerations), and nothing
 * sent to the arm. The answer is plain data in the page's units (cm, degrees, s), so a script can
 * JSON it, compare it or hand it back out of page.evaluate.
 *
 * The check is made in the program planner's worker (web/state/program-planner.ts), as the
 * runner's is, so a long program does not block the page; with `trajectory`, each step is
 * compiled there in turn and its trajectory handed over.
 */
import { describeValue } from '../../src/errors';
import { deg, type ArmModel, type JointVector } from '../../src/arm';
import { startOutsideRanges } from '../../src/arm/start';
import { PROGRAM_VERSION, type Program } from '../../src/program/types';
import { parseProgram } from '../../src/program/validate';
import type { App } from '../state/app';
import type { ProgramPlanning } from '../../src/app/program-runner';
import type * as Api from '../public/arm3r-api';
import { ApiArgumentError, isRecord, options, step } from './args';
import { toJoints, toPose } from './state';
import { rowsOf, type ColumnMove } from '../../src/app/move-columns';

/** What plan() was asked, checked: a program, or one step as a program of one. */
export interface PlanRequest {
  readonly program: Program;
  /** One step: its refusal is told without "step 1 (...)", as the page says it of a move. */
  readonly single: boolean;
  /** Plan from here (rad) instead of where the arm is. */
  readonly from: JointVector | null;
  readonly trajectory: boolean;
}

export const oneStepProgram = (name: string, s: Program['steps'][number]): Program => ({
  arm3r: 'program',
  version: PROGRAM_VERSION,
  name,
  steps: [s],
});

/**
 * Reads plan()'s arguments for this arm: `from` must be within its joint ranges (the command
 * line's --start-joints check, in its words). @throws ApiArgumentError naming the bad one.
 */
export function planRequest(arm: ArmModel, what: unknown, opts: unknown): PlanRequest {
  let program: Program;
  let single = false;
  if (isRecord(what) && what.arm3r === 'program') {
    const p = parseProgram(what);
    if (!p.ok) throw new ApiArgumentError(`plan: ${p.message}`);
    program = p.program;
  } else if (isRecord(what)) {
    program = oneStepProgram('plan', step('plan', what));
    single = true;
  } else
    throw new ApiArgumentError(
      `plan: what must be a step { kind, ... } or a program { arm3r: "program", ... }, got ${describeValue(what)}`,
    );
  const o = options('plan', opts, ['from', 'trajectory']);
  let from: JointVector | null = null;
  if (o.from !== undefined) {
    const s = step('plan: from', { kind: 'joints', q: o.from });
    if (s.kind === 'joints') {
      const bad = startOutsideRanges(arm, s.q, 'from');
      if (bad) throw new ApiArgumentError(`plan: ${bad}`);
      from = [deg(s.q[0]), deg(s.q[1]), deg(s.q[2])];
    }
  }
  if (o.trajectory !== undefined && typeof o.trajectory !== 'boolean')
    throw new ApiArgumentError(`plan: trajectory must be true or false, got ${describeValue(o.trajectory)}`);
  return { program, single, from, trajectory: o.trajectory === true };
}

/** Plans the request from where the App's arm is (or `from`); nothing moves. */
export async function planOnApp(
  app: App,
  req: PlanRequest,
  planner: ProgramPlanning<ColumnMove>,
): Promise<Api.Plan> {
  const s = app.state;
  const arm = s.arm;
  // From where a run would start (App.planStart: the commanded joints), so plan and run agree.
  const c = await planner.check(arm, req.program, { start: req.from ?? app.planStart(), pen: s.link.pen });
  if (!c.ok) return { ok: false, step: c.step, message: req.single ? c.reason : c.message };
  const steps: Api.PlannedStep[] = [];
  for (const cs of c.steps) {
    let trajectory: Api.PlannedStep['trajectory'];
    if (req.trajectory && cs.step.kind !== 'pen' && cs.step.kind !== 'wait' && cs.step.kind !== 'write') {
      const m = await planner.compile(arm, cs);
      if (!m.ok) return { ok: false, step: cs.index + 1, message: m.message };
      if (m.step.move) {
        // Rows for the script (asked for with { trajectory: true }): built here, on demand.
        const traj = rowsOf(m.step.move.traj);
        trajectory = { t: traj.t, joints: traj.q.map(toJoints) };
      }
    }
    steps.push({
      index: cs.index,
      label: cs.label,
      kind: cs.step.kind,
      durationS: cs.durationS,
      endJoints: toJoints(cs.endQ),
      endPose: toPose(arm, cs.endQ),
      endPen: cs.endPen,
      ...(trajectory ? { trajectory } : {}),
    });
  }
  return {
    ok: true,
    durationS: c.durationS,
    endJoints: toJoints(c.endQ),
    endPose: toPose(arm, c.endQ),
    steps,
  };
}
