/**
 * Running a program on a Connection from the command line, on the page's own sequencer and job
 * runner (src/app/program-runner.ts, src/app/job-runner.ts): checked as a whole from where the arm
 * is (every step within reach, the joints' ranges and the servos' speeds, the whole within an hour
 * and 200,000 setpoints) before anything moves, then each step's job run in order, done by the
 * same rule as in the page. Only the running step's setpoints are in memory. This file only maps
 * the sequencer's events to the CLI's hooks and its ends to exit codes.
 */
import type { ArmModel, JointVector } from '../src/arm';
import { JobRunner } from '../src/app/job-runner';
import { inThreadPlanner } from '../src/app/program-planning';
import { ProgramRunner, type ProgramEvent } from '../src/app/program-runner';
import type { Clock } from '../src/clock';
import type { Connection, RunProgress } from '../src/connection/types';
import type { Program } from '../src/program';
import { linkFailure, refused } from './exit-codes';

export interface ProgramRunHooks {
  /** The program passed its check: its steps and planned seconds, before anything moves. */
  readonly onChecked?: (steps: number, durationS: number) => void;
  /** A step starts (0-based position among the steps run, the count), with its label. */
  readonly onStep?: (step: { readonly index: number; readonly label: string }, i: number, n: number) => void;
  readonly onProgress?: (p: RunProgress) => void;
  /** Every event of the run, as the sequencer reports it (the tests compare them with the page's). */
  readonly onEvent?: (e: ProgramEvent) => void;
  readonly signal?: AbortSignal;
}

export interface ProgramRunEnd {
  readonly steps: number;
  /** Planned seconds of motion. */
  readonly durationS: number;
  /** Where the program planned the arm to end (rad). */
  readonly plannedEnd: JointVector;
}

/**
 * Checks `program` from where the link's arm is and runs it, on `clock` (the link's).
 * @throws CliError: refused (exit 1) when the check fails, a link failure (exit 3) when a step
 * does not finish or the run was interrupted.
 */
export async function runProgramOn(
  c: Connection,
  arm: ArmModel,
  program: Program,
  clock: Clock,
  hooks: ProgramRunHooks = {},
): Promise<ProgramRunEnd> {
  const jobs = new JobRunner({ connection: () => c, clock });
  const runner = new ProgramRunner({
    jobs,
    planner: inThreadPlanner,
    arm: () => arm,
    start: () => {
      const s = c.status();
      return { q: s.commanded ?? arm.home, pen: s.pen };
    },
  });
  let checked: Extract<ProgramEvent, { type: 'checked' }> | null = null;
  let started = 0;
  let last: { readonly index: number; readonly label: string } | null = null;
  runner.subscribe((e) => {
    hooks.onEvent?.(e);
    if (e.type === 'checked') {
      checked = e;
      hooks.onChecked?.(e.steps, e.durationS);
    } else if (e.type === 'step') {
      last = e;
      hooks.onStep?.(e, started++, checked?.steps ?? 0);
    }
  });
  jobs.subscribe((e) => {
    if (e.type === 'change' && e.event.type === 'progress')
      hooks.onProgress?.({ sent: e.job.sent, done: e.job.done, total: e.job.total });
  });
  if (hooks.signal?.aborted) throw linkFailure(`stopped before it started: ${String(hooks.signal.reason)}`);
  // Ctrl-C: the step running is aborted (the arm comes to rest where it is) and the run ends.
  const onAbort = () => void runner.stop();
  hooks.signal?.addEventListener('abort', onAbort);
  try {
    const r = await runner.run(program);
    const c = checked as Extract<ProgramEvent, { type: 'checked' }> | null;
    if (r.ok && c) return { steps: c.steps, durationS: c.durationS, plannedEnd: c.endQ };
    if (r.ok) throw linkFailure('the program ran without being checked');
    // The sequencer's own words, as the page says them (the step, its label, the job's message).
    if (r.end === 'refused')
      throw refused(
        started === 0
          ? `the program was refused, nothing moved: ${r.message}`
          : `the program was refused at step ${r.step}: ${r.message}`,
      );
    if (r.end === 'stopped') {
      const why = String(hooks.signal?.reason ?? 'interrupted');
      const at = last as { readonly index: number; readonly label: string } | null;
      throw linkFailure(
        at
          ? `step ${at.index + 1} (${at.label}) did not finish: ${why}`
          : `stopped before it started: ${why}`,
      );
    }
    throw linkFailure(r.message);
  } finally {
    hooks.signal?.removeEventListener('abort', onAbort);
  }
}
