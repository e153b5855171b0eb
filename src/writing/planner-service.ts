/**
 * The planning worker's side of the conversation: writing jobs are built off the page's main
 * thread (laying out text, parsing a big SVG and planning thousands of strokes can take seconds),
 * with progress after each stroke. Cancelling is the page's business: it ends the worker and
 * starts another (a plan being built is one synchronous computation, so nothing else could stop
 * it midway). web/workers/planner.worker.ts serves this; web/state/planner.ts is the page's side.
 */
import type { ArmModel } from '../arm/model';
import { buildWriting, type WritingBuild, type WritingRequest, type WritingSource } from './job';
import { SVG_MAX_BYTES } from './svg';

/** A request as the page sends it: an SVG may come as the file itself (read here, not on the page). */
export type PlannerRequest = Omit<WritingRequest, 'source'> & {
  readonly source: WritingSource | { readonly kind: 'svg-file'; readonly file: Blob };
};

export type ToPlanner = {
  readonly type: 'writing';
  readonly id: number;
  readonly arm: ArmModel;
  readonly request: PlannerRequest;
};

export type FromPlanner =
  | { readonly type: 'progress'; readonly id: number; readonly done: number; readonly total: number }
  | { readonly type: 'result'; readonly id: number; readonly build: WritingBuild };

export interface PlannerScope {
  postMessage(message: FromPlanner): void;
  addEventListener(type: 'message', listener: (ev: { data: ToPlanner }) => void): void;
}

/** Reads an SVG file (refusing one over SVG_MAX_BYTES) into a request buildWriting takes. */
export async function readRequest(req: PlannerRequest): Promise<WritingRequest | string> {
  const src = req.source;
  if (src.kind !== 'svg-file') return { ...req, source: src };
  if (src.file.size > SVG_MAX_BYTES)
    return `the SVG file is ${src.file.size} bytes; at most ${SVG_MAX_BYTES} are allowed`;
  return { ...req, source: { kind: 'svg', svg: await src.file.text() } };
}

/** Builds a request (a failure is a build too: { ok: false, message }). */
export async function buildRequest(
  arm: ArmModel,
  req: PlannerRequest,
  onProgress?: (done: number, total: number) => void,
): Promise<WritingBuild> {
  const r = await readRequest(req);
  if (typeof r === 'string') return { ok: false, message: r, strokes: [], area: null, reach: null };
  return buildWriting(arm, r, onProgress);
}

/** Answers every request with progress messages and one result (a failure is a result too). */
export function servePlanner(scope: PlannerScope): void {
  scope.addEventListener('message', ({ data }) => {
    if (data?.type !== 'writing') return;
    const { id } = data;
    void buildRequest(data.arm, data.request, (done, total) =>
      scope.postMessage({ type: 'progress', id, done, total }),
    ).then((build) => scope.postMessage({ type: 'result', id, build }));
  });
}
