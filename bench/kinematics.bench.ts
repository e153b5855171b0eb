/**
 * Kinematics benchmarks (issue 2, section 6): FK <= 50 ns, IK with both branches + limit check +
 * choice <= 150 ns per pose (solveInto: exactly that, writing q), the workspace sampler fast enough
 * to recompute when phi changes. inverse / solve also build the full plain-data report (every
 * solution with its violations, the steps for the explain panel): measured, no target.
 */
import type { BenchCase } from './case';
import { PAPER } from '../src/arm/index';
import type { JointVector, Pose } from '../src/arm/index';
import {
  IK_SCRATCH_LENGTH,
  forward,
  forwardFrames,
  forwardInto,
  ikCore,
  inverse,
  jacobian,
  sampleWorkspace,
  solve,
  solveInto,
} from '../src/kinematics/index';

const N = 1024; // a power of two: inputs cycle with a mask
const MASK = N - 1;

/** Deterministic pseudo-random numbers (mulberry32), so every run times the same inputs. */
function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Random configurations within PAPER's limits, and their poses: every pose reachable within limits. */
function inputs(): { qs: JointVector[]; poses: Pose[] } {
  const r = rng(42);
  const qs: JointVector[] = [];
  for (let i = 0; i < N; i++) {
    const [l0, l1, l2] = PAPER.limits;
    const lerp = (lim: readonly [number, number]) => lim[0] + (lim[1] - lim[0]) * r();
    qs.push([lerp(l0), lerp(l1), lerp(l2)]);
  }
  return { qs, poses: qs.map((q) => forward(PAPER, q)) };
}

export const cases: BenchCase[] = [
  {
    name: 'kinematics: forward (FK, eq 8)',
    targetNs: 50,
    batch: 1000,
    setup: () => {
      const { qs } = inputs();
      let i = 0;
      return () => forward(PAPER, qs[i++ & MASK]!);
    },
  },
  {
    name: 'kinematics: forwardInto (FK, no allocation)',
    targetNs: 50,
    batch: 1000,
    setup: () => {
      const { qs } = inputs();
      const out = new Float64Array(3);
      let i = 0;
      return () => forwardInto(PAPER, qs[i++ & MASK]!, out);
    },
  },
  {
    name: 'kinematics: ikCore (bare closed form, both branches + limit fit)',
    targetNs: null,
    batch: 1000,
    setup: () => {
      const { poses } = inputs();
      const s = new Float64Array(IK_SCRATCH_LENGTH);
      let i = 0;
      return () => {
        const p = poses[i++ & MASK]!;
        return ikCore(PAPER, p.x, p.y, p.phi, s);
      };
    },
  },
  {
    name: 'kinematics: inverse (IK both branches + limit check, full report)',
    targetNs: null,
    batch: 1000,
    setup: () => {
      const { poses } = inputs();
      let i = 0;
      return () => inverse(PAPER, poses[i++ & MASK]!);
    },
  },
  {
    name: 'kinematics: solve (inverse + choice nearest current, full report)',
    targetNs: null,
    batch: 1000,
    setup: () => {
      const { qs, poses } = inputs();
      let i = 0;
      return () => {
        const k = i++ & MASK;
        return solve(PAPER, poses[k]!, { current: qs[(k + 1) & MASK]! });
      };
    },
  },
  {
    name: 'kinematics: solveInto (IK both branches + limit check + choice nearest current)',
    targetNs: 150,
    batch: 1000,
    setup: () => {
      const { qs, poses } = inputs();
      const out = new Float64Array(3);
      const opts = qs.map((current) => ({ current }));
      let i = 0;
      return () => {
        const k = i++ & MASK;
        return solveInto(PAPER, poses[k]!, out, opts[(k + 1) & MASK]!);
      };
    },
  },
  {
    name: 'kinematics: jacobian',
    targetNs: null,
    batch: 1000,
    setup: () => {
      const { qs } = inputs();
      let i = 0;
      return () => jacobian(PAPER, qs[i++ & MASK]!);
    },
  },
  {
    name: 'kinematics: forwardFrames (5 Mat4)',
    targetNs: null,
    batch: 100,
    setup: () => {
      const { qs } = inputs();
      let i = 0;
      return () => forwardFrames(PAPER, qs[i++ & MASK]!);
    },
  },
  {
    name: 'kinematics: sampleWorkspace (0.5 cm grid, 87 x 87)',
    targetNs: 5e6,
    setup: () => {
      let phi = 0;
      return () => sampleWorkspace(PAPER, (phi += 0.01));
    },
  },
];
