/**
 * Property tests of the page's planner (issue 9, section 1): for random arms (link lengths, joint
 * ranges, servo speeds and accelerations), start poses, targets, elbow choices, profiles, spaces,
 * sample periods, boundary conditions, LSPB cruise speeds and durations (hostile ones included),
 * every plan reported ok is within every limit at every sample and holds only finite numbers;
 * every refused one names the field to change or the joint, and says what is allowed; and a
 * refusal's shortest duration ("Stretch to fit") plans.
 *
 * The limits are checked here by a plain re-statement of the rules, not by checkTrajectory, so the
 * property does not rest on the code it tests. Each property runs a fixed number of cases from a
 * fixed seed, so a run is reproducible: a failure prints its counterexample and the seed and path
 * that replay it (pass them as `{ seed, path }` to fc.assert to debug it).
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { withinRange, type ArmModel, type JointVector, type Pose } from '../arm';
import { forward, type ElbowPreference } from '../kinematics';
import type { TrajectoryN } from '../trajectory';
import { DEFAULT_MOVE, planMove, type MoveRequest, type PlanResult } from './plan';
import { planViaMove } from './via';
import { armArb, between, fractions, within } from '../../test-support/random-arm';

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
      // The one joint-limit tolerance (src/arm/limits.ts), the same every door to the arm uses.
      if (!withinRange(q, lo, hi)) return `range at ${k}, joint ${j}`;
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

/**
 * What a refusal must carry: plain words that name the field to change (or the joint, or the via
 * point) and say what is allowed: a limit, a range, a bound or the way out. A broken servo limit
 * is named with the joint and the limit's value; a shortest duration is a duration.
 */
const ALLOWED =
  /\bmin\b|\bmax\b|range|allowed|at most|the servo (does|gains)|past its limit|beyond reach|inner hole|leave V empty|shortest|no duration|from \S+ s .*to \S+ s/;
function saysWhy(r: PlanResult & { ok: false }): void {
  expect(typeof r.message).toBe('string');
  expect(r.field ?? /θ\d|via point|list is empty/.exec(r.message)?.[0]).toBeTruthy();
  expect(r.message).toMatch(ALLOWED);
  const v = r.violation;
  if (v && v.joint !== null) {
    expect(r.message).toContain(v.name);
    expect(Number.isFinite(v.peak) && Number.isFinite(v.limit)).toBe(true);
  }
  if (r.shortest !== undefined) {
    expect(r.shortest).toBeGreaterThan(0);
    expect(r.shortest).toBeLessThanOrEqual(300);
  }
}

const durationArb = fc.oneof(
  { weight: 3, arbitrary: fc.constant('auto' as const) },
  { weight: 6, arbitrary: between(0.02, 8) },
  {
    weight: 1,
    arbitrary: fc.constantFrom(1e-300, 0.001, 0.0199, 300.5, 3600, NaN, Infinity, -1, 0),
  },
);

/** Boundary velocities (rad/s) or accelerations (rad/s^2): at rest mostly, sometimes not. */
const boundaryArb = (max: number) =>
  fc.oneof(
    { weight: 4, arbitrary: fc.constant([0, 0, 0] as unknown as JointVector) },
    {
      weight: 1,
      arbitrary: fc.tuple(
        between(-max, max),
        between(-max, max),
        between(-max, max),
      ) as unknown as fc.Arbitrary<JointVector>,
    },
  );

const settingsArb: fc.Arbitrary<MoveRequest> = fc
  .record({
    profile: fc.constantFrom('cubic', 'quintic', 'lspb'),
    space: fc.constantFrom('joint', 'cartesian'),
    duration: durationArb,
    periodS: fc.constantFrom(0.005, 0.01, 0.02, 0.02, 0.02, 0.05),
    // rad/s of the farthest joint in joint space, cm/s along the line in Cartesian space.
    lspbV: fc.oneof({ weight: 4, arbitrary: fc.constant(null) }, { weight: 1, arbitrary: between(0, 20) }),
    qd0: boundaryArb(2),
    qdf: boundaryArb(2),
    qdd0: boundaryArb(10),
    qddf: boundaryArb(10),
  })
  .map((p) => ({ ...DEFAULT_MOVE, ...p }) as MoveRequest);

const elbowArb = fc.constantFrom<ElbowPreference>('nearest', 'nearest', 'up', 'down');

/** How many cases of a property were planned and how many refused: both must happen. */
function tally() {
  const n = { ok: 0, refused: 0 };
  return {
    see: (r: PlanResult) => (r.ok ? n.ok++ : n.refused++),
    expectBoth: (atLeast: number) => {
      expect(n.ok).toBeGreaterThanOrEqual(atLeast);
      expect(n.refused).toBeGreaterThanOrEqual(atLeast);
    },
  };
}

describe('planner properties', () => {
  it('every ok plan is within every limit at every sample; every refusal says why', () => {
    const seen = tally();
    fc.assert(
      fc.property(armArb, fractions, fractions, elbowArb, settingsArb, (arm, u0, u1, elbow, s) => {
        const from = within(arm, u0);
        const target: Pose = forward(arm, within(arm, u1));
        const r = planMove(arm, from, target, elbow, s);
        seen.see(r);
        if (r.ok) {
          expect(breaks(arm, r.move.traj)).toBeNull();
          expect(r.move.traj.t.length).toBeLessThanOrEqual(60001);
          expect(Number.isFinite(r.move.duration)).toBe(true);
        } else saysWhy(r);
      }),
      { numRuns: 300, seed: 9001 },
    );
    seen.expectBoth(60);
  }, 120_000); // a guard, not a speed assertion: about 2 s on a quiet machine

  it('a refusal’s shortest duration plans (Stretch to fit)', () => {
    let stretched = 0;
    fc.assert(
      fc.property(armArb, fractions, fractions, elbowArb, settingsArb, (arm, u0, u1, elbow, s) => {
        const from = within(arm, u0);
        const target: Pose = forward(arm, within(arm, u1));
        const r = planMove(arm, from, target, elbow, s);
        if (r.ok || r.shortest === undefined) return;
        const again = planMove(arm, from, target, elbow, { ...s, duration: r.shortest });
        expect(again.ok ? 'ok' : again.message).toBe('ok');
        if (again.ok) expect(breaks(arm, again.move.traj)).toBeNull();
        stretched++;
      }),
      { numRuns: 300, seed: 4242 },
    );
    expect(stretched).toBeGreaterThanOrEqual(10);
  }, 120_000);

  it('via paths: the same, through one or two via points', () => {
    const seen = tally();
    fc.assert(
      fc.property(
        armArb,
        fractions,
        fc.array(fractions, { minLength: 1, maxLength: 2 }),
        elbowArb,
        settingsArb,
        (arm, u0, us, elbow, s) => {
          const from = within(arm, u0);
          const vias = us.map((u) => forward(arm, within(arm, u)));
          const r = planViaMove(arm, from, vias, elbow, s);
          seen.see(r);
          if (r.ok) expect(breaks(arm, r.move.traj)).toBeNull();
          else saysWhy(r);
        },
      ),
      { numRuns: 100, seed: 77 },
    );
    seen.expectBoth(15);
  }, 120_000);
});
