/**
 * The program planner in the caller's thread (src/program's checkProgram and compileStep behind
 * the sequencer's ProgramPlanning interface): what the command line uses, and tests. The page
 * plans in a worker instead (web/state/program-planner.ts), so that a long check does not block
 * it; this module is kept out of the page's first load (only the CLI and tests import it).
 */
import { checkProgram, compileStep } from '../program/check';
import type { ProgramPlanning } from './program-runner';

export const inThreadPlanner: ProgramPlanning = {
  check: async (arm, program, options, onProgress) =>
    checkProgram(arm, program, {
      ...options,
      ...(onProgress ? { onStep: (done: number, total: number) => onProgress({ done, total }) } : {}),
    }),
  compile: async (arm, step) => compileStep(arm, step),
};
