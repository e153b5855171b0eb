/**
 * The planning worker's side of the conversation: writing jobs are built off the page's main
 * thread (laying out text, parsing a big SVG and planning thousands of strokes can take seconds),
 * with progress after each stroke. Cancelling is the page's business: it ends the worker and
 * starts another (a plan being built is one synchronous computation, so nothing else could stop
 * it midway). web/workers/planner.worker.ts serves this; web/state/planner.ts is the page's side.
 */
import type { ArmModel } from '../arm/model';
import { buildWriting, type WritingBuild, type WritingRequest } from './job';

export type ToPlanner = {
  readonly type: 'writing';
  readonly id: number;
  readonly arm: ArmModel;
  readonly request: WritingRequest;
};

export type FromPlanner =
  | { readonly type: 'progress'; readonly id: number; readonly done: number; readonly total: number }
  | { readonly type: 'result'; readonly id: number; readonly build: WritingBuild };

export interface PlannerScope {
  postMessage(message: FromPlanner): void;
  addEventListener(type: 'message', listener: (ev: { data: ToPlanner }) => void): void;
}

/** Answers every request with progress messages and one result (a failure is a result too). */
export function servePlanner(scope: PlannerScope): void {
  scope.addEventListener('message', ({ data }) => {
    if (data?.type !== 'writing') return;
    const { id } = data;
    const build = buildWriting(data.arm, data.request, (done, total) =>
      scope.postMessage({ type: 'progress', id, done, total }),
    );
    scope.postMessage({ type: 'result', id, build });
  });
}
