/** The Move panel's planning worker: moves planned off the main thread (src/app/move-service.ts). */
import { serveMovePlanner, type MovePlannerScope } from '../../src/app/move-service';

serveMovePlanner(self as unknown as MovePlannerScope);
