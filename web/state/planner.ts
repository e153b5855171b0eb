/**
 * The page's writing planner: builds writing jobs in a Web Worker (web/workers/planner.worker.ts,
 * through worker-client.ts), so the page stays responsive while a long text or a big SVG is
 * planned. One request at a time: a new one, or cancel(), ends the one being built (the worker is
 * ended and a fresh one started for the next request). Where a browser has no Worker it plans on
 * the main thread (the planner is then loaded on demand). An SVG file is handed over as the File:
 * the worker reads it.
 */
import type { ArmModel } from '../../src/arm';
import type { WritingBuild } from '../../src/writing/job';
import type { FromPlanner, PlannerRequest, ToPlanner } from '../../src/writing/planner-service';
import { WorkerClient, type Progress } from './worker-client';

export type PlanProgress = Progress;

export class WritingPlanner {
  private readonly client = new WorkerClient<ToPlanner, FromPlanner>(
    () =>
      new Worker(new URL('../workers/planner.worker.ts', import.meta.url), {
        type: 'module',
        name: 'planner',
      }),
  );

  /** Whether a request is being built now. */
  get busy(): boolean {
    return this.client.busy;
  }

  /**
   * Builds a writing job; resolves with it, or with null when it was cancelled (by cancel() or a
   * newer request).
   */
  async plan(
    arm: ArmModel,
    request: PlannerRequest,
    onProgress?: (p: PlanProgress) => void,
  ): Promise<WritingBuild | null> {
    this.cancel();
    // (Loaded on demand: the planner stays out of the page's main bundle.)
    if (typeof Worker === 'undefined')
      return import('../../src/writing/planner-service').then((m) => m.buildRequest(arm, request));
    const m = await this.client.request((id) => ({ type: 'writing', id, arm, request }), {
      ...(onProgress ? { onProgress } : {}),
    });
    if (m.type === 'result') return m.build;
    if (m.type === 'ended' && m.reason === null) return null;
    const why = m.type === 'ended' ? m.reason : 'the planner answered out of turn';
    return {
      ok: false,
      message: `planning failed in the worker: ${why}`,
      strokes: [],
      area: null,
      reach: null,
    };
  }

  /** Stops the request being built (it resolves with null). */
  cancel(): void {
    this.client.cancel();
  }
}
