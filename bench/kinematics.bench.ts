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
  IkBranches,
  forward,
  forwardFrames,
  forwardInto,
  inverse,
  jacobian,
  sampleWorkspace,
  solve,
  solveBranches,
  ArmSolver,
} from '../src/kinematics/index';
import { mulberry32 as rng } from '../src/math/random';

const N = 1024; // a power of two: inputs cycle with a mask
const MASK = N - 1;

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
  // The floor under every row below: the batch loop, the call of a case's closure and its input
  // fetch (index, mask, array load), with no work. A row's mean minus this is the work itself.
  {
    name: 'kinematics: harness overhead (loop + input fetch, no work)',
    targetNs: null,
    batch: 1000,
    setup: () => {
      const { qs } = inputs();
      let i = 0;
      return () => qs[i++ & MASK]!;
    },
  },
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
    name: 'kinematics: ArmSolver.forwardInto (FK, chain checked once, no allocation)',
    targetNs: 50,
    batch: 1000,
    setup: () => {
      const { qs } = inputs();
      const out = new Float64Array(3);
      const fk = new ArmSolver(PAPER);
      let i = 0;
      return () => fk.forwardInto(qs[i++ & MASK]!, out);
    },
  },
  {
    name: 'kinematics: solveBranches (closed form, both branches + limit fit, no allocation)',
    targetNs: null,
    batch: 1000,
    setup: () => {
      const { poses } = inputs();
      const b = new IkBranches();
      let i = 0;
      return () => {
        const p = poses[i++ & MASK]!;
        return solveBranches(PAPER, p.x, p.y, p.phi, b);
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
    name: 'kinematics: ArmSolver.solveInto (IK both branches + limit check + choice nearest current)',
    targetNs: 150,
    batch: 1000,
    setup: () => {
      const { qs, poses } = inputs();
      const out = new Float64Array(3);
      const opts = qs.map((current) => ({ current }));
      const ik = new ArmSolver(PAPER);
      let i = 0;
      return () => {
        const k = i++ & MASK;
        return ik.solveInto(poses[k]!, out, opts[(k + 1) & MASK]!);
      };
    },
  },
  // References, no target: the same maths with no checks, no limits and no choice, reading the link
  // lengths from local constants. Timed in the same run, they show what the trigonometry alone
  // costs on this machine at this load, against the checked library rows above.
  {
    name: 'kinematics: reference bare FK (Math.sin/cos, no checks)',
    targetNs: null,
    batch: 1000,
    setup: () => {
      const { qs } = inputs();
      const [a1, a2, a3] = [...PAPER.links];
      const out = new Float64Array(3);
      let i = 0;
      return () => {
        const q = qs[i++ & MASK]!;
        const t1 = q[0],
          t12 = t1 + q[1],
          t123 = t12 + q[2];
        out[0] = a1 * Math.cos(t1) + a2 * Math.cos(t12) + a3 * Math.cos(t123);
        out[1] = a1 * Math.sin(t1) + a2 * Math.sin(t12) + a3 * Math.sin(t123);
        out[2] = t123;
        return out;
      };
    },
  },
  {
    name: 'kinematics: reference bare IK (eqs 13-23, two branches, no limits)',
    targetNs: null,
    batch: 1000,
    setup: () => {
      const { poses } = inputs();
      const [a1, a2, a3] = [...PAPER.links];
      const out = new Float64Array(6);
      let i = 0;
      return () => {
        const p = poses[i++ & MASK]!;
        const wx = p.x - a3 * Math.cos(p.phi),
          wy = p.y - a3 * Math.sin(p.phi);
        const c2 = (wx * wx + wy * wy - a1 * a1 - a2 * a2) / (2 * a1 * a2);
        if (c2 > 1 || c2 < -1) return -1;
        const s2 = Math.sqrt(1 - c2 * c2);
        const k1 = a1 + a2 * c2,
          k2 = a2 * s2;
        const t2 = Math.atan2(s2, c2);
        const t1d = Math.atan2(k1 * wy - k2 * wx, k1 * wx + k2 * wy);
        const t1u = Math.atan2(k1 * wy + k2 * wx, k1 * wx - k2 * wy);
        out[0] = t1u;
        out[1] = -t2;
        out[2] = p.phi - t1u + t2;
        out[3] = t1d;
        out[4] = t2;
        out[5] = p.phi - t1d - t2;
        return 2;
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
