/**
 * The shipped types (web/public/arm3r-api.d.ts, written for users to copy) against the code's own:
 * `npx tsc --noEmit` fails here when one changes without the other. Types only: nothing of this
 * file reaches the bundle.
 */
import type * as Api from '../public/arm3r-api';
import type { Program, Step } from '../../src/program';
import type { Profile } from '../../src/trajectory/types';
import type { ElbowPreference } from '../../src/kinematics';
import type { FontId } from '../../src/writing/font';
import type { JobKind, JobPhase } from '../../src/app/job';
import type { Connection, LinkState, PenState } from '../../src/connection/types';

/** true when each of A and B is assignable to the other. */
type Same<A, B> = [A] extends [B] ? ([B] extends [A] ? true : false) : false;
type Expect<T extends true> = T;

export type Contract = [
  Expect<Same<Api.Step, Step>>,
  // A script may leave the name out; every program the page reads is one.
  Expect<Same<Omit<Api.Program, 'name'>, Omit<Program, 'name'>>>,
  Expect<Same<Api.Profile, Profile>>,
  Expect<Same<Api.Elbow, ElbowPreference>>,
  Expect<Same<Api.Font, FontId>>,
  Expect<Same<Api.PenState, PenState>>,
  Expect<Same<Api.LinkState, LinkState>>,
  Expect<Same<Api.ConnectionKind, Connection['kind']>>,
  Expect<Same<Api.JobState['phase'], JobPhase>>,
  Expect<Same<Api.PlannedStep['kind'], Step['kind']>>,
  Expect<Same<Api.JobState['kind'], string>>,
  Expect<JobKind extends Api.JobState['kind'] ? true : false>,
];
