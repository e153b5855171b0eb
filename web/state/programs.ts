/**
 * The page's one program sequencer (src/app/program-runner.ts) on the App: its jobs run on the
 * App's job runner, programs are planned in the program planner's worker (./program-planner.ts),
 * each step's move is shown in the trajectory panel. Loaded when first used (App.programs()), so
 * the sequencer and the planner's client stay out of the page's first load.
 */
import { ProgramRunner, type ProgramPlanning } from '../../src/app/program-runner';
import type { ColumnMove } from '../../src/app/move-columns';
import type { App } from './app';
import { ProgramPlanner } from './program-planner';

export function pageProgramRunner(
  app: App,
  planner: ProgramPlanning<ColumnMove> = new ProgramPlanner(),
): ProgramRunner<ColumnMove> {
  return new ProgramRunner<ColumnMove>({
    jobs: app.jobs,
    planner,
    arm: () => app.state.arm,
    start: () => ({ q: app.planStart(), pen: app.state.link.pen }),
    showPlan: (move) => app.setPlan(move),
  });
}
