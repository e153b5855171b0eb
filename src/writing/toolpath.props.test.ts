/**
 * Property test of the writing planner (issue 9, section 1): for random arms, start poses and
 * drawings (a few short strokes around a point the pen can reach), every plan reported ok streams
 * setpoints the servos can follow (within every joint range, no step faster than the servo, no
 * change of speed more than its acceleration allows, from and to rest) with the modelled pen within
 * the tolerance of the strokes; every refused one says why. The rules are re-stated here rather
 * than taken from checkSetpoints, so the property does not rest on the code it tests. A fixed
 * number of cases from a fixed seed: a failure prints the seed and path that replay it.
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import type { ArmModel, JointVector } from '../arm';
import { forward } from '../kinematics';
import { armArb, between, fractions, within } from '../../test-support/random-arm';
import { distToPolyline, type Point, type Stroke } from './geometry';
import { planWriting, type WritingPlan } from './toolpath';

const REL = 1e-6;
const TOL_CM = 0.02; // the planner's default pen tolerance, 0.2 mm

/** Why the setpoints break a limit of the arm, or null. */
function breaks(arm: ArmModel, q: readonly (readonly number[])[], dt: number): string | null {
  const prevV = [0, 0, 0]; // at rest before the first setpoint
  for (let k = 0; k < q.length; k++) {
    for (let j = 0; j < 3; j++) {
      const x = q[k]![j]!;
      const [lo, hi] = arm.limits[j]!;
      if (!Number.isFinite(x)) return `non-finite at ${k}`;
      if (x < lo - 1e-9 || x > hi + 1e-9) return `range at ${k}, joint ${j}`;
      const v = k + 1 < q.length ? (q[k + 1]![j]! - x) / dt : 0; // and at rest after the last
      if (Math.abs(v) > arm.maxSpeed[j]! * (1 + REL)) return `step after ${k}, joint ${j}`;
      if (Math.abs(v - prevV[j]!) > arm.maxAccel[j]! * dt * (1 + REL)) return `jump at ${k}, joint ${j}`;
      prevV[j] = v;
    }
  }
  return null;
}

/** The worst distance of the modelled pen from its stroke, at pen-down setpoints and midpoints. */
function penOffStrokes(arm: ArmModel, p: WritingPlan): number {
  let worst = 0;
  for (const seg of p.segments) {
    if (seg.kind !== 'draw') continue;
    const ideal = p.strokes[seg.stroke!]!.points;
    for (let i = seg.first - 1; i < seg.last; i++) {
      const a = p.plan.setpoints[i]!.q,
        b = p.plan.setpoints[i + 1]!.q;
      for (const w of [0.5, 1]) {
        const q = [0, 1, 2].map((j) => a[j]! + w * (b[j]! - a[j]!)) as unknown as JointVector;
        const f = forward(arm, q);
        worst = Math.max(worst, distToPolyline(f.x, f.y, ideal));
      }
    }
  }
  return worst;
}

/** 1-3 strokes of 1-5 points within 1.5 cm of a centre (cm). */
const drawingArb = fc.array(
  fc.array(fc.tuple(between(-1.5, 1.5), between(-1.5, 1.5)), { minLength: 1, maxLength: 5 }),
  { minLength: 1, maxLength: 3 },
);

describe('writing planner property', () => {
  it('every ok plan is within every limit at every setpoint and on its strokes; every refusal says why', () => {
    const n = { ok: 0, refused: 0 };
    fc.assert(
      fc.property(
        armArb,
        fractions,
        fractions,
        drawingArb,
        fc.constantFrom<'blend' | 'stop'>('blend', 'stop'),
        fc.constantFrom(0.01, 0.02, 0.02),
        (arm, u0, uc, offsets, corners, periodS) => {
          const c = forward(arm, within(arm, uc));
          const strokes: Stroke[] = offsets.map((pts) => ({
            points: pts.map(([dx, dy]): Point => [c.x + dx, c.y + dy]),
          }));
          const start = within(arm, u0);
          const r = planWriting(arm, strokes, { start, corners, periodS });
          if (r.ok) {
            n.ok++;
            const q = r.plan.setpoints.map((s) => s.q);
            expect(q[0]).toEqual([...start]);
            expect(breaks(arm, q, periodS)).toBeNull();
            expect(r.maxDeviationCm).toBeLessThanOrEqual(TOL_CM);
            expect(penOffStrokes(arm, r)).toBeLessThanOrEqual(TOL_CM * (1 + 1e-6));
            expect(Number.isFinite(r.durationS)).toBe(true);
          } else {
            n.refused++;
            expect(r.message).toMatch(/stroke|at most|reach|θ\d|theta\d/);
          }
        },
      ),
      { numRuns: 60, seed: 2718 },
    );
    expect(n.ok).toBeGreaterThanOrEqual(10);
    expect(n.refused).toBeGreaterThanOrEqual(10);
  }, 120_000); // a guard, not a speed assertion
});
