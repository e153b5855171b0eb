/**
 * The Move panel's planner, off the page's main thread (web/workers/move.worker.ts serves this;
 * web/state/move-planner.ts is the page's side): a move to the target pose, through the via points,
 * or to joint angles, planned and checked by plan.ts and via.ts exactly as on the main thread, and
 * answered in columns (move-columns.ts) whose buffers are transferred. A 5-minute move (15,001
 * samples) takes the planner a few hundred milliseconds, and its feasibility check and stretch to
 * fit as much again: none of it runs on the page.
 *
 * Requests are answered in order, one at a time (a plan is one synchronous computation).
 */
import type { ArmModel, JointVector, Pose } from '../arm/model';
import type { ElbowPreference } from '../kinematics';
import { planJointMove, planMove, type MoveRequest } from './plan';
import { planViaMove } from './via';
import { moveBuffers, resultColumns, type ColumnPlanResult } from './move-columns';

/** What to plan, from `from` with the Move panel's settings. */
export type PlanRequest =
  | {
      readonly kind: 'pose';
      readonly arm: ArmModel;
      readonly from: JointVector;
      readonly target: Pose;
      readonly elbow: ElbowPreference;
      readonly settings: MoveRequest;
    }
  | {
      readonly kind: 'vias';
      readonly arm: ArmModel;
      readonly from: JointVector;
      readonly vias: readonly Pose[];
      readonly elbow: ElbowPreference;
      readonly settings: MoveRequest;
    }
  | {
      readonly kind: 'joints';
      readonly arm: ArmModel;
      readonly from: JointVector;
      readonly to: JointVector;
      readonly settings: MoveRequest;
    };

export type ToMovePlanner = { readonly type: 'move'; readonly id: number; readonly request: PlanRequest };
export type FromMovePlanner = {
  readonly type: 'planned';
  readonly id: number;
  readonly result: ColumnPlanResult;
};

/** Plans a request (never throws: the planners return a failure), the move in columns. */
export function planRequest(r: PlanRequest): ColumnPlanResult {
  switch (r.kind) {
    case 'pose':
      return resultColumns(planMove(r.arm, r.from, r.target, r.elbow, r.settings));
    case 'vias':
      return resultColumns(planViaMove(r.arm, r.from, r.vias, r.elbow, r.settings));
    case 'joints':
      return resultColumns(planJointMove(r.arm, r.from, r.to, r.settings));
  }
}

export interface MovePlannerScope {
  postMessage(message: FromMovePlanner, transfer?: Transferable[]): void;
  addEventListener(type: 'message', listener: (ev: { data: ToMovePlanner }) => void): void;
}

/** Answers every request with its plan, the move's buffers transferred. */
export function serveMovePlanner(scope: MovePlannerScope): void {
  scope.addEventListener('message', ({ data }) => {
    if (data?.type !== 'move') return;
    let result: ColumnPlanResult;
    try {
      result = planRequest(data.request);
    } catch (e) {
      result = { ok: false, message: e instanceof Error ? e.message : String(e) };
    }
    scope.postMessage({ type: 'planned', id: data.id, result }, result.ok ? moveBuffers(result.move) : []);
  });
}
