/**
 * Running a program on a Connection from the command line: checked as a whole from where the arm
 * is (src/program's checkProgram: every step within reach, the joints' ranges and the servos'
 * speeds, the whole within an hour and 200,000 setpoints) before anything moves, then each step
 * compiled (compileStep: planned again from where the check planned it) and its job run in order,
 * as the page's Program panel runs them (a stream through Connection.run, the pen through setPen).
 * Only the running step's setpoints are in memory. A step that does not finish ends the run with
 * its number and the link's reason.
 */
import type { ArmModel, JointVector } from '../src/arm';
import type { JobAction } from '../src/app/job';
import type { Connection, LinkStatus, RunProgress } from '../src/connection/types';
import { checkProgram, compileStep, type CompiledStep, type Program } from '../src/program';
import { linkFailure, refused } from './exit-codes';

export interface ProgramRunHooks {
  /** The program passed its check: its steps and planned seconds, before anything moves. */
  readonly onChecked?: (steps: number, durationS: number) => void;
  /** A step starts (0-based index among the compiled steps, the count). */
  readonly onStep?: (step: CompiledStep, i: number, n: number) => void;
  readonly onProgress?: (step: CompiledStep, p: RunProgress) => void;
  readonly signal?: AbortSignal;
}

export interface ProgramRunEnd {
  readonly steps: number;
  /** Planned seconds of motion. */
  readonly durationS: number;
  /** Where the program planned the arm to end (rad). */
  readonly plannedEnd: JointVector;
}

/** A slew (moveTo) is done when the link is idle with its command at q (the wire's 0.01°, rounded). */
const ARRIVED_RAD = 2e-4;

function arrived(c: Connection, q: JointVector): Promise<void> {
  return new Promise((resolve, reject) => {
    const check = (s: LinkStatus) => {
      if (s.state === 'stopped' || s.state === 'fault' || s.state === 'disconnected') {
        off();
        reject(new Error(s.message ?? `the link is ${s.state}`));
      } else if (s.state === 'idle' && s.commanded?.every((v, j) => Math.abs(v - q[j]!) <= ARRIVED_RAD)) {
        off();
        resolve();
      }
    };
    const off = c.subscribe(check);
    check(c.status());
  });
}

async function runAction(
  c: Connection,
  action: JobAction,
  onProgress: (p: RunProgress) => void,
  signal: AbortSignal | undefined,
): Promise<string | null> {
  switch (action.type) {
    case 'stream': {
      const r = await c.run(action.plan, { onProgress, ...(signal ? { signal } : {}) });
      return r.completed ? null : (r.reason ?? 'it was not completed');
    }
    case 'pen':
      await c.setPen(action.pen);
      return null;
    case 'slew':
      await c.moveTo(action.q);
      await arrived(c, action.q);
      return null;
  }
}

/**
 * Checks `program` from where the link's arm is and runs it. @throws CliError: refused (exit 1)
 * when the check fails, a link failure (exit 3) when a step does not finish.
 */
export async function runProgramOn(
  c: Connection,
  arm: ArmModel,
  program: Program,
  hooks: ProgramRunHooks = {},
): Promise<ProgramRunEnd> {
  const s = c.status();
  const check = checkProgram(arm, program, { start: s.commanded ?? arm.home, pen: s.pen });
  if (!check.ok) throw refused(`the program was refused, nothing moved: ${check.message}`);
  const n = check.steps.length;
  hooks.onChecked?.(n, check.durationS);
  for (let i = 0; i < n; i++) {
    const checked = check.steps[i]!;
    const compiled = compileStep(arm, checked);
    if (!compiled.ok)
      throw refused(`the program was refused at step ${checked.index + 1}: ${compiled.message}`);
    const step = compiled.step;
    if (hooks.signal?.aborted)
      throw linkFailure(
        `stopped before step ${step.index + 1} (${step.label}): ${String(hooks.signal.reason)}`,
      );
    hooks.onStep?.(step, i, n);
    let why: string | null;
    try {
      why = await runAction(c, step.job.action, (p) => hooks.onProgress?.(step, p), hooks.signal);
    } catch (e) {
      why = e instanceof Error ? e.message : String(e);
    }
    if (why !== null) throw linkFailure(`step ${step.index + 1} (${step.label}) did not finish: ${why}`);
  }
  return { steps: n, durationS: check.durationS, plannedEnd: check.endQ };
}
