/**
 * Trajectory benchmarks: the targets are a 1000-sample Cartesian line with IK per sample
 * <= 0.5 ms and jtraj for 3 joints x 1000 samples <= 0.2 ms; the single-joint profiles are measured
 * for reference. Issue 9 section 1: checking a plan against the servos (checkTrajectory,
 * checkSetpoints: target 50 µs per 1000 samples, a tenth of a 1000-sample line's budget), the path
 * timing of a line from home, and the page's planner with the check (ok, and refused with the
 * shortest duration confirmed by planning again). `npx tsx bench/run.ts traj` and `plan:`.
 */
import type { BenchCase } from './case';
import { VIAS } from './inputs';
import { PAPER, deg } from '../src/arm';
import {
  checkSetpoints,
  checkTrajectory,
  ctraj,
  cubic,
  jtraj,
  lspb,
  quintic,
  scaledCtraj,
  scaledJtraj,
  time,
  timeVector,
  viaPath,
} from '../src/trajectory';
import { timeAlongLine } from '../src/trajectory/path-timing';
import { DEFAULT_MOVE, planMove, type MoveRequest } from '../src/app/plan';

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
    setup: () => () => viaPath(VIAS, { qdmax: PAPER.maxSpeed, qddmax: PAPER.maxAccel, tacc: 0.1 }),
  },
  // Issue 9 section 1: the cost of checking a plan, and of planning with the check.
  {
    name: 'traj: checkTrajectory 3 joints x 1000 samples (ranges, speed, accel, steps, jumps)',
    targetNs: 50_000,
    setup: () => {
      const tr = jtraj([0, -0.5, 1], [1.2, -1.5, 0.3], t1000);
      return () => checkTrajectory(PAPER, tr);
    },
  },
  {
    name: 'traj: checkSetpoints 3 joints x 1000 setpoints (positions only, as writing streams)',
    targetNs: 50_000,
    setup: () => {
      const tr = jtraj([0, -0.5, 1], [1.2, -1.5, 0.3], t1000);
      return () => checkSetpoints(PAPER, tr.q, 0.002);
    },
  },
  {
    name: 'traj: timeAlongLine home -> (12,10,90°) (401-point grid, the path timing alone)',
    targetNs: null,
    setup: () => {
      const home = { x: 21.3, y: 0, phi: 0 };
      const goal = { x: 12, y: 10, phi: deg(90) };
      return () => timeAlongLine(PAPER, home, goal, PAPER.maxSpeed, PAPER.maxAccel, {});
    },
  },
  {
    name: 'traj: scaledCtraj home -> (12,10,90°), LSPB (profile fit + path timing, checked)',
    targetNs: null,
    setup: () => {
      const home = { x: 21.3, y: 0, phi: 0 };
      const goal = { x: 12, y: 10, phi: deg(90) };
      return () => scaledCtraj(PAPER, home, goal, { profile: 'lspb' });
    },
  },
  ...(
    [
      ['plan: planMove quintic 2 s, joint, home -> (12,10,90°) (ok, checked)', { duration: 2 }],
      ['plan: planMove quintic 0.2 s, joint (refused; shortest confirmed by replanning)', { duration: 0.2 }],
      [
        'plan: planMove LSPB 2 s, Cartesian from home (refused; shortest confirmed)',
        { profile: 'lspb', space: 'cartesian', duration: 2 },
      ],
    ] as const
  ).map(([name, s]): BenchCase => ({
    name,
    targetNs: null,
    setup: () => {
      const settings = { ...DEFAULT_MOVE, ...s } as MoveRequest;
      const goal = { x: 12, y: 10, phi: deg(90) };
      return () => planMove(PAPER, PAPER.home, goal, 'nearest', settings);
    },
  })),
  {
    name: 'plan: a 1000-sample check next to generating it (jtraj + checkTrajectory)',
    targetNs: null,
    setup: () => () => checkTrajectory(PAPER, jtraj([0, -0.5, 1], [1.2, -1.5, 0.3], time(20, 0.02))),
  },
];
