/**
 * Trajectory benchmarks: the targets are a 1000-sample Cartesian line with IK per sample
 * <= 0.5 ms and jtraj for 3 joints x 1000 samples <= 0.2 ms; the single-joint profiles are measured
 * for reference. `npx tsx bench/run.ts traj` runs only these.
 */
import type { BenchCase } from './case';
import { PAPER, deg } from '../src/arm';
import { ctraj, cubic, jtraj, lspb, quintic, scaledJtraj, timeVector, viaPath } from '../src/trajectory';

const t1000 = timeVector(2, 1000);

export const cases: BenchCase[] = [
  {
    name: 'traj: ctraj 1000 samples, IK per sample (paper arm, (16,10,45°) -> (10,10,45°))',
    targetNs: 500_000,
    setup: () => {
      const a = { x: 16, y: 10, phi: deg(45) };
      const b = { x: 10, y: 10, phi: deg(45) };
      return () => {
        const r = ctraj(PAPER, a, b, t1000);
        if (!r.ok) throw new Error(r.reason);
        return r;
      };
    },
  },
  {
    name: 'traj: jtraj 3 joints x 1000 samples (quintic)',
    targetNs: 200_000,
    setup: () => () => jtraj([0, -0.5, 1], [1.2, -1.5, 0.3], t1000),
  },
  {
    name: 'traj: jtraj 3 joints x 1000 samples (lspb)',
    targetNs: 200_000,
    setup: () => () => jtraj([0, -0.5, 1], [1.2, -1.5, 0.3], t1000, { profile: 'lspb' }),
  },
  { name: 'traj: cubic 1 joint x 1000 samples', targetNs: null, setup: () => () => cubic(0, 1, t1000) },
  { name: 'traj: quintic 1 joint x 1000 samples', targetNs: null, setup: () => () => quintic(0, 1, t1000) },
  { name: 'traj: lspb 1 joint x 1000 samples', targetNs: null, setup: () => () => lspb(0, 1, t1000) },
  {
    name: 'traj: scaledJtraj (MG995 limits, 20 ms, lspb)',
    targetNs: null,
    setup: () => () =>
      scaledJtraj([0, 0, 0], [1.5, -2, 1], {
        maxSpeed: PAPER.maxSpeed,
        maxAccel: PAPER.maxAccel,
        profile: 'lspb',
      }),
  },
  {
    name: 'traj: viaPath 3 joints, 5 vias, 20 ms',
    targetNs: null,
    setup: () => {
      const vias = [
        [0, 0, 0],
        [1, -0.5, 0.5],
        [1.5, -1, 1],
        [0.5, -1.5, 0.2],
        [0, 0, 0],
      ];
      return () => viaPath(vias, { qdmax: PAPER.maxSpeed, qddmax: PAPER.maxAccel, tacc: 0.1 });
    },
  },
];
