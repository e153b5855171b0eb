/**
 * The page's planner: builds writing jobs in a Web Worker (web/workers/planner.worker.ts), so
 * the page stays responsive while a long text or a big SVG is planned. One request at a time: a
 * new one, or cancel(), ends the one being built (the worker is terminated and a fresh one
 * started for the next request). Where a browser has no Worker it plans on the main thread (the
 * planner is then loaded on demand). An SVG file is handed over as the File: the worker reads it.
 */
import type { ArmModel } from '../../src/arm';
import type { WritingBuild } from '../../src/writing/job';
import type { FromPlanner, PlannerRequest, ToPlanner } from '../../src/writing/planner-service';

export interface PlanProgress {
  readonly done: number;
  readonly total: number;
}

interface Pending {
  readonly id: number;
  readonly resolve: (b: WritingBuild | null) => void;
  readonly onProgress: ((p: PlanProgress) => void) | undefined;
}

export class WritingPlanner {
  private worker: Worker | null = null;
  private pending: Pending | null = null;
  private seq = 0;

  /** Whether a request is being built now. */
  get busy(): boolean {
    return this.pending !== null;
  }

  /**
   * Builds a writing job; resolves with it, or with null when it was cancelled (by cancel() or a
   * newer request).
   */
  plan(
    arm: ArmModel,
    request: PlannerRequest,
    onProgress?: (p: PlanProgress) => void,
  ): Promise<WritingBuild | null> {
    this.cancel();
    // (Loaded on demand: the planner stays out of the page's main bundle.)
    if (typeof Worker === 'undefined')
      return import('../../src/writing/planner-service').then((m) => m.buildRequest(arm, request));
    const id = ++this.seq;
    return new Promise((resolve) => {
      this.pending = { id, resolve, onProgress };
      const msg: ToPlanner = { type: 'writing', id, arm, request };
      this.ensureWorker().postMessage(msg);
    });
  }

  /** Stops the request being built (it resolves with null). */
  cancel(): void {
    const p = this.pending;
    if (!p) return;
    this.pending = null;
    this.worker?.terminate();
    this.worker = null;
    p.resolve(null);
  }

  private ensureWorker(): Worker {
    if (this.worker) return this.worker;
    const w = new Worker(new URL('../workers/planner.worker.ts', import.meta.url), {
      type: 'module',
      name: 'planner',
    });
    w.addEventListener('message', (ev: MessageEvent<FromPlanner>) => this.onMessage(ev.data));
    w.addEventListener('error', (ev) => {
      const p = this.pending;
      this.pending = null;
      this.worker?.terminate();
      this.worker = null;
      p?.resolve({
        ok: false,
        message: `planning failed in the worker: ${ev.message || 'unknown error'}`,
        strokes: [],
        area: null,
        reach: null,
      });
    });
    this.worker = w;
    return w;
  }

  private onMessage(m: FromPlanner): void {
    const p = this.pending;
    if (!p || m.id !== p.id) return;
    if (m.type === 'progress') p.onProgress?.({ done: m.done, total: m.total });
    else {
      this.pending = null;
      p.resolve(m.build);
    }
  }
}
