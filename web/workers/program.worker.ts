/** The program planning worker: programs checked and compiled off the main thread (src/program/planner-service.ts). */
import { serveProgramPlanner, type ProgramPlannerScope } from '../../src/program/planner-service';

serveProgramPlanner(self as unknown as ProgramPlannerScope);
