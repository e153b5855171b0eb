/**
 * The page's program planner: programs are checked, and their steps compiled for a run, in a Web
 * Worker (web/workers/program.worker.ts, src/program/planner-service.ts), so that no program the
 * page accepts blocks it: checking 500 write steps plans for seconds, and the link to a board must
 * keep being served meanwhile. The page receives the check's few numbers per step (with progress)
 * and one compiled step at a time, its samples in typed arrays (src/program/pack.ts).
 *
 * Requests are answered in order. Where a browser has no Worker it plans on the main thread (the
 * checker is then loaded on demand, as it is kept out of the page's main bundle).
 */
import type { ArmModel } from '../../src/arm';
import type { MoveRequest } from '../../src/app/plan';
import type { CheckOptions, CheckedStep, ProgramCheck, StepCompile } from '../../src/program/check';
import { unpackStep } from '../../src/program/pack';
import type { FromProgramPlanner, ToProgramPlanner } from '../../src/program/planner-service';
import type { Program } from '../../src/program/types';

export interface CheckProgress {
  readonly done: number;
  readonly total: number;
}

interface Pending {
  readonly resolve: (m: FromProgramPlanner | null) => void;
  readonly onProgress?: (p: CheckProgress) => void;
}

type SendOptions = Omit<CheckOptions, 'onStep'>;

const loadChecker = () => import('../../src/program/check');

export class ProgramPlanner {
  private worker: Worker | null = null;
  private readonly pending = new Map<number, Pending>();
  private seq = 0;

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
    const m = await this.send((id) => ({ type: 'check', id, arm, program, options }), onProgress);
    if (m?.type === 'checked') return m.check;
    const message = `the program could not be checked: ${m === null ? 'the planner stopped' : 'the planner answered out of turn'}`;
    return { ok: false, step: 0, message, reason: message, steps: [] };
  }

  /** A checked step's job (and its move, for the plots), planned again as the check planned it. */
  async compile(arm: ArmModel, step: CheckedStep, settings?: MoveRequest): Promise<StepCompile> {
    if (typeof Worker === 'undefined') return (await loadChecker()).compileStep(arm, step, settings);
    const m = await this.send((id) => ({
      type: 'compile',
      id,
      arm,
      step,
      ...(settings ? { settings } : {}),
    }));
    if (m?.type !== 'compiled') return { ok: false, message: `step ${step.index + 1} could not be planned` };
    return m.result.ok ? { ok: true, step: unpackStep(m.result.step) } : m.result;
  }

  private send(
    make: (id: number) => ToProgramPlanner,
    onProgress?: (p: CheckProgress) => void,
  ): Promise<FromProgramPlanner | null> {
    const id = ++this.seq;
    return new Promise((resolve) => {
      this.pending.set(id, { resolve, ...(onProgress ? { onProgress } : {}) });
      this.ensureWorker().postMessage(make(id));
    });
  }

  private ensureWorker(): Worker {
    if (this.worker) return this.worker;
    const w = new Worker(new URL('../workers/program.worker.ts', import.meta.url), {
      type: 'module',
      name: 'program-planner',
    });
    w.addEventListener('message', (ev: MessageEvent<FromProgramPlanner>) => this.onMessage(ev.data));
    w.addEventListener('error', () => {
      // A worker that failed answers nothing more: every request waiting on it ends, and the next
      // one starts a fresh worker.
      w.terminate();
      if (this.worker === w) this.worker = null;
      const waiting = [...this.pending.values()];
      this.pending.clear();
      for (const p of waiting) p.resolve(null);
    });
    this.worker = w;
    return w;
  }

  private onMessage(m: FromProgramPlanner): void {
    const p = this.pending.get(m.id);
    if (!p) return;
    if (m.type === 'progress') return p.onProgress?.({ done: m.done, total: m.total });
    this.pending.delete(m.id);
    p.resolve(m);
  }
}
