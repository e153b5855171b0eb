/**
 * The job spec of a writing plan (src/app/job.ts): a module of its own, with no code behind it
 * but types, so the page's main bundle can start a writing job without the planner.
 */
import type { JobSpec } from '../app/job';
import type { WritingPlan } from './toolpath';

/** The job that writes a plan: lifts the pen if aborted, starts a new ink trace. */
export function writingJob(plan: WritingPlan, label: string): JobSpec {
  return {
    kind: 'writing',
    label,
    action: { type: 'stream', plan: plan.plan },
    liftOnAbort: true,
    freshInk: true,
  };
}
