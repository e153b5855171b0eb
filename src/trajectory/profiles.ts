/**
 * The profile table: one entry per time profile, in the order the page lists them. jtraj, the
 * Cartesian path parameter (ctraj), time scaling (scale.ts), move planning (app/plan.ts), the
 * trajectory panel, the settings, share links, programs and the CLI all read it; a profile name
 * not in it is refused everywhere ({@link profileEntry}).
 *
 * Each entry gives
 * - `label`: the page's name for it;
 * - `accepts`: the boundary conditions jtraj takes with a given duration (the rest are refused);
 * - `timedAccepts`: those time scaling takes (duration 'auto', scaledJtraj);
 * - `fields`: the trajectory panel's fields for it (joint space, fixed duration);
 * - `limits`: which joint limits its shortest duration depends on;
 * - `path(t, V)`: its normalised rest-to-rest shape s: 0 -> 1 over the sample times, with rates
 *   (the path parameter of a Cartesian line);
 * - `timing`: how its shortest duration is found: 'peaks' with the peak factors of the normalised
 *   shape (sd tf, sdd tf^2), or 'exact' (solved in scale.ts: LSPB's trapezoid, the jerk-limited
 *   profile per joint).
 *
 * Adding a profile: an entry here, its shape and its timing (an exhaustive switch in jtraj.ts and
 * scale.ts makes the compiler list every place that must learn it), and its tests.
 */
import { InputError, describeValue } from '../errors';
import { cubic } from './cubic';
import { lspb } from './lspb';
import { quintic } from './quintic';
import { UNIT_SCURVE, evalScurve } from './scurve';
import { finiteOutput, timeVector } from './validate';
import type { Trajectory1 } from './types';

/** A boundary condition or shape option a profile may take. */
export type BoundaryName = 'qd0' | 'qdf' | 'qdd0' | 'qddf' | 'V';

export interface ProfileEntry {
  readonly label: string;
  readonly accepts: readonly BoundaryName[];
  readonly timedAccepts: readonly ('qd0' | 'qdf')[];
  readonly fields: readonly BoundaryName[];
  readonly limits: readonly ('speed' | 'accel' | 'jerk')[];
  readonly path: (t: readonly number[], V?: number) => Trajectory1;
  readonly timing:
    { readonly kind: 'peaks'; readonly speed: number; readonly accel: number } | { readonly kind: 'exact' };
}

/**
 * The jerk-limited shape {@link UNIT_SCURVE} over the sample times, s: 0 -> 1 in tf = the last
 * sample, rates per second: sd = s'(tau) / tf, sdd = s''(tau) / tf^2. @internal
 */
export function scurveShape(t: readonly number[]): Trajectory1 {
  const tf = timeVector(t);
  const n = t.length;
  const q = new Array<number>(n),
    qd = new Array<number>(n),
    qdd = new Array<number>(n);
  const out = [0, 0, 0, 0];
  const u = UNIT_SCURVE.tf;
  for (let k = 0; k < n; k++) {
    evalScurve(UNIT_SCURVE, (t[k]! / tf) * u, out);
    q[k] = out[0]!;
    qd[k] = out[1]! / tf;
    qdd[k] = out[2]! / (tf * tf);
  }
  q[n - 1] = 1;
  finiteOutput('jerk', q, qd, qdd);
  return { t: [...t], q, qd, qdd, source: 'jerk' };
}

function noV(name: string, V: number | undefined): void {
  if (V !== undefined)
    throw new InputError(
      `V is the cruise rate of an LSPB profile; the profile is '${name}' (leave V out, or use 'lspb')`,
      'V',
    );
}

export const PROFILE_TABLE = {
  cubic: {
    label: 'Cubic',
    accepts: ['qd0', 'qdf'],
    timedAccepts: [],
    fields: ['qd0', 'qdf'],
    limits: ['speed', 'accel'],
    path: (t, V) => (noV('cubic', V), cubic(0, 1, t)),
    // 3 tau^2 - 2 tau^3: peak speed 1.5 at tau = 1/2, peak acceleration 6 at the ends.
    timing: { kind: 'peaks', speed: 1.5, accel: 6 },
  },
  quintic: {
    label: 'Quintic',
    accepts: ['qd0', 'qdf', 'qdd0', 'qddf'],
    timedAccepts: [],
    fields: ['qd0', 'qdf', 'qdd0', 'qddf'],
    limits: ['speed', 'accel'],
    path: (t, V) => (noV('quintic', V), quintic(0, 1, t)),
    // 10 tau^3 - 15 tau^4 + 6 tau^5: 15/8 at tau = 1/2, 10 / sqrt(3) at tau = 1/2 -+ sqrt(3)/6.
    timing: { kind: 'peaks', speed: 15 / 8, accel: 10 / Math.sqrt(3) },
  },
  lspb: {
    label: 'LSPB',
    accepts: ['V'],
    timedAccepts: [],
    fields: ['V'],
    limits: ['speed', 'accel'],
    path: (t, V) => (V === undefined ? lspb(0, 1, t) : lspb(0, 1, t, { V })),
    timing: { kind: 'exact' },
  },
  jerk: {
    label: 'Jerk-limited',
    accepts: [],
    timedAccepts: ['qd0', 'qdf'],
    fields: [],
    limits: ['speed', 'accel', 'jerk'],
    path: (t, V) => (noV('jerk', V), scurveShape(t)),
    timing: { kind: 'exact' },
  },
} as const satisfies Record<string, ProfileEntry>;

/** A time profile's name: a key of {@link PROFILE_TABLE}. */
export type ProfileName = keyof typeof PROFILE_TABLE;

/** Every profile's name, in the table's order (the page's order). */
export const PROFILES = Object.freeze(Object.keys(PROFILE_TABLE)) as readonly ProfileName[];

/** Whether `name` is a profile of the table. */
export function isProfile(name: unknown): name is ProfileName {
  return typeof name === 'string' && Object.hasOwn(PROFILE_TABLE, name);
}

/**
 * The checked profile name (`fallback` when undefined); anything not in the table is an
 * InputError naming the field and the allowed names.
 */
export function checkProfile(
  value: unknown,
  field = 'profile',
  fallback: ProfileName = 'quintic',
): ProfileName {
  if (value === undefined) return fallback;
  if (!isProfile(value)) {
    throw new InputError(
      `${field} must be one of ${PROFILES.join(', ')}, got ${describeValue(value)}`,
      field,
    );
  }
  return value;
}

/** The table's entry for a profile name (checked, see {@link checkProfile}). */
export function profileEntry(
  value: unknown,
  field = 'profile',
  fallback: ProfileName = 'quintic',
): ProfileEntry {
  return PROFILE_TABLE[checkProfile(value, field, fallback)];
}
