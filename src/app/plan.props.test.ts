/**
 * Property tests of the page's planner (issue 9, section 1): for random arms, start poses, targets,
 * profiles, spaces and durations (hostile ones included), every plan reported ok is within every
 * limit at every sample and holds only finite numbers, and every refused one says why.
 *
 * The limits are checked here by a plain re-statement of the rules, not by checkTrajectory, so the
 * property does not rest on the code it tests.
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import type { ArmModel, JointVector, Pose } from '../arm';
import { forward } from '../kinematics';
import type { TrajectoryN } from '../trajectory';
import { DEFAULT_SETTINGS, planMove, type MoveSettings, type PlanResult } from './plan';
import { planViaMove } from './via';

const D2R = Math.PI / 180;
const REL = 1e-6;

/** Why the trajectory breaks a limit of the arm, or null (every sample, every pair of samples). */
function breaks(arm: ArmModel, tr: TrajectoryN): string | null {
  const n = tr.t.length;
  if (n < 2 || tr.t[0] !== 0) return 'time';
  for (let k = 0; k < n; k++) {
    const dt = k > 0 ? tr.t[k]! - tr.t[k - 1]! : tr.t[1]!;
    if (!(dt > 0)) return `time at ${k}`;
    for (let j = 0; j < 3; j++) {
      const q = tr.q[k]![j]!,
        v = tr.qd[k]![j]!,
        a = tr.qdd[k]![j]!;
      const [lo, hi] = arm.limits[j]!;
      const vmax = arm.maxSpeed[j]! * (1 + REL),
        amax = arm.maxAccel[j]! * (1 + REL);
      if (![q, v, a].every(Number.isFinite)) return `non-finite at ${k}`;
      if (q < lo - 1e-9 || q > hi + 1e-9) return `range at ${k}, joint ${j}`;
      if (Math.abs(v) > vmax) return `speed at ${k}, joint ${j}`;
      if (Math.abs(a) > amax) return `accel at ${k}, joint ${j}`;
      const dq = k > 0 ? q - tr.q[k - 1]![j]! : 0;
      const dv = k > 0 ? v - tr.qd[k - 1]![j]! : v; // from rest before the first sample
      if (Math.abs(dq) > vmax * dt) return `step at ${k}, joint ${j}`;
      if (Math.abs(dv) > amax * dt) return `jump at ${k}, joint ${j}`;
      if (k === n - 1 && Math.abs(v) > amax * dt) return `not at rest at the end, joint ${j}`;
    }
  }
  return null;
}

/** A refusal must say why: a message, the field to change, and the joint when a limit broke. */
function saysWhy(r: PlanResult & { ok: false }): void {
  expect(typeof r.message).toBe('string');
  expect(r.message.length).toBeGreaterThan(0);
  expect(r.field ?? /θ\d|via point|list is empty/.exec(r.message)?.[0]).toBeTruthy();
  if (r.violation?.joint !== null && r.violation?.joint !== undefined)
    expect(r.message).toContain(r.violation.name);
  if (r.shortest !== undefined) expect(r.shortest).toBeGreaterThan(0);
}

const between = (lo: number, hi: number) => fc.double({ min: lo, max: hi, noNaN: true });

/** A random arm: links 5-15 cm (pen 0.5-10), ranges 60-330° wide, servos 1-10 rad/s, 5-60 rad/s^2. */
const armArb: fc.Arbitrary<ArmModel> = fc
  .record({
    links: fc.tuple(between(5, 15), between(5, 15), between(0.5, 10)),
    lo: fc.tuple(between(-180, 0), between(-180, 0), between(-180, 0)),
    width: fc.tuple(between(60, 330), between(60, 330), between(60, 330)),
    speed: fc.tuple(between(1, 10), between(1, 10), between(1, 10)),
    accel: fc.tuple(between(5, 60), between(5, 60), between(5, 60)),
  })
  .map(({ links, lo, width, speed, accel }) => {
    const limits = [0, 1, 2].map((j) => [lo[j]! * D2R, (lo[j]! + width[j]!) * D2R] as const);
    return {
      name: 'random',
      links,
      limits: limits as unknown as ArmModel['limits'],
      maxSpeed: speed,
      maxAccel: accel,
      home: limits.map(([a, b]) => (a + b) / 2) as unknown as JointVector,
    };
  });

/** Joint angles within the arm's ranges, from three fractions. */
const within = (arm: ArmModel, u: readonly number[]): JointVector =>
  arm.limits.map(([a, b], j) => a + u[j]! * (b - a)) as unknown as JointVector;
const fractions = fc.tuple(between(0, 1), between(0, 1), between(0, 1));

const durationArb = fc.oneof(
  { weight: 3, arbitrary: fc.constant('auto' as const) },
  { weight: 6, arbitrary: between(0.02, 8) },
  {
    weight: 1,
    arbitrary: fc.constantFrom(1e-300, 0.001, 0.0199, 300.5, 3600, NaN, Infinity, -1, 0),
  },
);

const settingsArb: fc.Arbitrary<MoveSettings> = fc
  .record({
    profile: fc.constantFrom('cubic', 'quintic', 'lspb'),
    space: fc.constantFrom('joint', 'cartesian'),
    duration: durationArb,
  })
  .map((p) => ({ ...DEFAULT_SETTINGS, ...p }) as MoveSettings);

describe('planner properties', () => {
  it('every ok plan is within every limit at every sample; every refusal says why', () => {
    fc.assert(
      fc.property(armArb, fractions, fractions, settingsArb, (arm, u0, u1, s) => {
        const from = within(arm, u0);
        const target: Pose = forward(arm, within(arm, u1));
        const r = planMove(arm, from, target, 'nearest', s);
        if (r.ok) {
          expect(breaks(arm, r.move.traj)).toBeNull();
          expect(r.move.traj.t.length).toBeLessThanOrEqual(60001);
          expect(Number.isFinite(r.move.duration)).toBe(true);
        } else saysWhy(r);
      }),
      { numRuns: 150 },
    );
  }, 120_000); // a guard, not a speed assertion: about 3 s on a quiet machine

  it('via paths: the same, through one or two via points', () => {
    fc.assert(
      fc.property(
        armArb,
        fractions,
        fc.array(fractions, { minLength: 1, maxLength: 2 }),
        settingsArb,
        (arm, u0, us, s) => {
          const from = within(arm, u0);
          const vias = us.map((u) => forward(arm, within(arm, u)));
          const r = planViaMove(arm, from, vias, 'nearest', s);
          if (r.ok) expect(breaks(arm, r.move.traj)).toBeNull();
          else saysWhy(r);
        },
      ),
      { numRuns: 60 },
    );
  }, 120_000);
});
