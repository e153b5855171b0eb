/**
 * The page's program planner: programs are checked, and their steps compiled for a run, in a Web
 * Worker (web/workers/program.worker.ts, src/program/planner-service.ts), so that no program the
 * page accepts blocks it: checking 500 write steps plans for seconds, and the link to a board must
 * keep being served meanwhile. The page receives the check's few numbers per step (with progress)
 * and one compiled step at a time, its samples in typed arrays (src/program/pack.ts).
 *
 * Requests are answered in order (worker-client.ts). Where a browser has no Worker (and in Node,
 * the unit tests) it plans on the main thread (the checker is then loaded on demand, as it is
 * kept out of the page's main bundle).
 */
import type { ArmModel } from '../../src/arm';
import type { MoveRequest } from '../../src/app/plan';
import type { CheckOptions, CheckedStep, ProgramCheck } from '../../src/program/check';
import { packStep, unpackStep, type PageStepCompile } from '../../src/program/pack';
import type { FromProgramPlanner, ToProgramPlanner } from '../../src/program/planner-service';
import type { Program } from '../../src/program/types';
import type { ColumnMove } from '../../src/app/move-columns';
import type { CheckProgress, ProgramPlanning } from '../../src/app/program-runner';
import { WorkerClient } from './worker-client';

export type { CheckProgress };

type SendOptions = Omit<CheckOptions, 'onStep'>;

const loadChecker = () => import('../../src/program/check');

export class ProgramPlanner implements ProgramPlanning<ColumnMove> {
  private readonly client = new WorkerClient<ToProgramPlanner, FromProgramPlanner>(
    () =>
      new Worker(new URL('../workers/program.worker.ts', import.meta.url), {
        type: 'module',
        name: 'program-planner',
      }),
  );

  /** Checks a program (nothing moves); progress after each step. */
  async check(
    arm: ArmModel,
    program: Program,
    options: SendOptions,
    onProgress?: (p: CheckProgress) => void,
  ): Promise<ProgramCheck> {
    if (typeof Worker === 'undefined') {
      const { checkProgram } = await loadChecker();
      return checkProgram(arm, program, {
        ...options,
        ...(onProgress ? { onStep: (done, total) => onProgress({ done, total }) } : {}),
      });
    }
    const m = await this.client.request((id) => ({ type: 'check', id, arm, program, options }), {
      ...(onProgress ? { onProgress } : {}),
    });
    if (m.type === 'checked') return m.check;
    const message = `the program could not be checked: ${m.type === 'ended' ? 'the planner stopped' : 'the planner answered out of turn'}`;
    return { ok: false, step: 0, message, reason: message, steps: [] };
  }

  /**
   * A checked step's job (and its move in columns, for the plots), planned again as the check
   * planned it. Without a Worker it is planned here and packed as the worker packs it, so the
   * page has one shape of compiled step.
   */
  async compile(arm: ArmModel, step: CheckedStep, settings?: MoveRequest): Promise<PageStepCompile> {
    if (typeof Worker === 'undefined') {
      const r = (await loadChecker()).compileStep(arm, step, settings);
      return r.ok ? { ok: true, step: unpackStep(packStep(r.step).packed) } : r;
    }
    const m = await this.client.request((id) => ({
      type: 'compile',
      id,
      arm,
      step,
      ...(settings ? { settings } : {}),
    }));
    if (m.type !== 'compiled') return { ok: false, message: `step ${step.index + 1} could not be planned` };
    return m.result.ok ? { ok: true, step: unpackStep(m.result.step) } : m.result;
  }
}
