/**
 * The page's Move-panel planner: a move to the target, through the via points or to joint angles
 * is planned in a Web Worker (web/workers/move.worker.ts, src/app/move-service.ts, through
 * worker-client.ts), and comes back in columns whose buffers are transferred
 * (src/app/move-columns.ts): a 5-minute move (15,001 samples) is planned, checked and stretched to
 * fit in the worker, and the page receives eleven typed arrays. The same planners as everywhere
 * (plan.ts, via.ts) plan it, so what is shown ok is what the arm can do.
 *
 * One request is with the worker at a time, the others wait here in order. A preview (the plan
 * the panel shows as its fields change) is only worth planning while it is the latest: a preview
 * that is still waiting when a newer request comes is dropped (it resolves with null), so a drag
 * of the target or a burst of typing never queues up seconds of stale 5-minute plans.
 *
 * Where there is no Worker (Node: the App's unit tests; a browser without workers) the request is
 * planned on the main thread, the planner loaded on demand (it is kept out of the page's first load).
 */
import type { ColumnPlanResult } from '../../src/app/move-columns';
import type { FromMovePlanner, PlanRequest, ToMovePlanner } from '../../src/app/move-service';
import { WorkerClient } from './worker-client';

interface Waiting {
  readonly request: PlanRequest;
  readonly preview: boolean;
  readonly resolve: (r: ColumnPlanResult | null) => void;
}

export class MovePlanner {
  private readonly client = new WorkerClient<ToMovePlanner, FromMovePlanner>(
    () => new Worker(new URL('../workers/move.worker.ts', import.meta.url), { type: 'module', name: 'move' }),
  );
  private readonly queue: Waiting[] = [];
  private running = false;
  /** Where the plans are made: 'worker', or 'main' where there is no Worker (read by the tests). */
  readonly where: 'worker' | 'main' = typeof Worker === 'undefined' ? 'main' : 'worker';

  /**
   * Plans the request after those before it; null when it was a preview and a newer request came
   * before it was planned.
   */
  plan(request: PlanRequest, options: { preview?: boolean } = {}): Promise<ColumnPlanResult | null> {
    // A newer request makes every preview still waiting stale.
    for (let i = this.queue.length - 1; i >= 0; i--)
      if (this.queue[i]!.preview) this.queue.splice(i, 1)[0]!.resolve(null);
    return new Promise((resolve) => {
      this.queue.push({ request, preview: options.preview ?? false, resolve });
      void this.next();
    });
  }

  /** Whether a request is being planned or waiting. */
  get busy(): boolean {
    return this.running || this.queue.length > 0;
  }

  private async next(): Promise<void> {
    if (this.running) return;
    const w = this.queue.shift();
    if (!w) return;
    this.running = true;
    let r: ColumnPlanResult;
    try {
      r = await this.planNow(w.request);
    } catch (e) {
      // (The planner's chunk could not be loaded: planRequest itself never throws.)
      r = {
        ok: false,
        message: `the move could not be planned: ${e instanceof Error ? e.message : String(e)}`,
      };
    }
    this.running = false;
    w.resolve(r);
    void this.next();
  }

  private async planNow(request: PlanRequest): Promise<ColumnPlanResult> {
    if (this.where === 'main') return (await import('../../src/app/move-service')).planRequest(request);
    const m = await this.client.request((id) => ({ type: 'move', id, request }));
    if (m.type === 'planned') return m.result;
    return { ok: false, message: `the move could not be planned: ${m.reason ?? 'the planner stopped'}` };
  }
}
