/** The planning worker: writing jobs built off the main thread (src/writing/planner-service.ts). */
import { servePlanner, type PlannerScope } from '../../src/writing/planner-service';

servePlanner(self as unknown as PlannerScope);
