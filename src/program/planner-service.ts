/**
 * The program planner's side of the conversation (web/workers/program.worker.ts serves it, and
 * web/state/program-planner.ts is the page's side): a program is checked, and each step compiled
 * for its run, off the page's main thread, as the Writing panel's jobs are built
 * (src/writing/planner-service.ts). Checking a program is planning all of it (500 write steps
 * take seconds); the page only ever receives the check's few numbers per step, with progress
 * after each step, and one compiled step at a time, packed (pack.ts).
 *
 * Requests are answered in order, one at a time (a check is one synchronous computation).
 */
import type { ArmModel } from '../arm/model';
import type { MoveRequest } from '../app/plan';
import { checkProgram, compileStep, type CheckOptions, type CheckedStep, type ProgramCheck } from './check';
import { packStep, type PackedStep } from './pack';
import type { Program } from './types';

export type ToProgramPlanner =
  | {
      readonly type: 'check';
      readonly id: number;
      readonly arm: ArmModel;
      readonly program: Program;
      readonly options: CheckOptions;
    }
  | {
      readonly type: 'compile';
      readonly id: number;
      readonly arm: ArmModel;
      readonly step: CheckedStep;
      readonly settings?: MoveRequest;
    };

export type PackedCompile =
  { readonly ok: true; readonly step: PackedStep } | { readonly ok: false; readonly message: string };

export type FromProgramPlanner =
  | { readonly type: 'progress'; readonly id: number; readonly done: number; readonly total: number }
  | { readonly type: 'checked'; readonly id: number; readonly check: ProgramCheck }
  | { readonly type: 'compiled'; readonly id: number; readonly result: PackedCompile };

export interface ProgramPlannerScope {
  postMessage(message: FromProgramPlanner, transfer?: Transferable[]): void;
  addEventListener(type: 'message', listener: (ev: { data: ToProgramPlanner }) => void): void;
}

/** Answers checks (with progress after each step) and compiles. */
export function serveProgramPlanner(scope: ProgramPlannerScope): void {
  scope.addEventListener('message', ({ data }) => {
    if (data?.type === 'check') {
      const { id } = data;
      const check = checkProgram(data.arm, data.program, {
        ...data.options,
        onStep: (done, total) => scope.postMessage({ type: 'progress', id, done, total }),
      });
      scope.postMessage({ type: 'checked', id, check });
    } else if (data?.type === 'compile') {
      const r = compileStep(data.arm, data.step, data.settings);
      if (!r.ok) return scope.postMessage({ type: 'compiled', id: data.id, result: r });
      const { packed, transfer } = packStep(r.step);
      scope.postMessage({ type: 'compiled', id: data.id, result: { ok: true, step: packed } }, transfer);
    }
  });
}
