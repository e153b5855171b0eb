/**
 * CPU time per call (process.cpuUsage, user + system) of the library's functions that the Robotics
 * Toolbox also has, and of solveInto / sampleWorkspace / ctraj, in the source tree at the path
 * given (default this one), so that trees can be compared side by side on a shared machine, where
 * a benchmark's wall-clock time is mostly the wait for a core:
 *
 *   git archive be6eaee src | (mkdir -p /tmp/before && tar -x -C /tmp/before)
 *   npx tsx bench/cpu-figures.ts /tmp/before "before"; npx tsx bench/cpu-figures.ts . "now"
 *
 * Inputs are those of bench/kinematics.bench.ts and bench/trajectory.bench.ts (the paper arm;
 * 1024 random configurations within its limits and their poses). Each figure is the median of 7
 * repeats. The toolbox's side: scripts/rtb/timing.py. With `--shared`, also the functions the
 * toolbox shares (forward, jacobian, quintic, lspb, jtraj, viaPath: the API of this tree only).
 */
import { resolve } from 'node:path';
import { loadavg } from 'node:os';
import { cpuNs } from './cpu-clock';
import { formatNs } from './format';
import { VIAS } from './inputs';

const root = resolve(process.argv[2] ?? '.');
const label = process.argv[3] ?? root;
const shared = process.argv.includes('--shared');
const arm = await import(`${root}/src/arm/index.ts`);
const kin = await import(`${root}/src/kinematics/index.ts`);
const traj = await import(`${root}/src/trajectory/index.ts`);
const { mulberry32: rng } = await import(`${root}/src/math/random.ts`);
const PAPER = arm.PAPER;
// The IK hot path: an ArmSolver's solveInto (trees before it had a free solveInto(chain, ...)).
const solveInto = kin.ArmSolver
  ? (
      (s) => (pose: unknown, out: unknown, o: unknown) =>
        s.solveInto(pose, out, o)
    )(new kin.ArmSolver(PAPER))
  : (pose: unknown, out: unknown, o: unknown) => kin.solveInto(PAPER, pose, out, o);

const N = 1024;
const MASK = N - 1;
const r = rng(42);
const qs: number[][] = [];
for (let i = 0; i < N; i++) qs.push(PAPER.limits.map(([lo, hi]: [number, number]) => lo + (hi - lo) * r()));
const poses = qs.map((q) => kin.forward(PAPER, q));
const opts = qs.map((current) => ({ current }));
const out = new Float64Array(3);
const t1000 = traj.timeVector(2, 1000);

/** Median over 7 repeats of the CPU time per call, ns. */
function perCall(fn: () => unknown, n: number): number {
  const xs: number[] = [];
  for (let rep = 0; rep < 7; rep++) {
    const t = cpuNs();
    for (let i = 0; i < n; i++) fn();
    xs.push((cpuNs() - t) / n);
  }
  return xs.sort((a, b) => a - b)[3]!;
}
const fmt = (ns: number) => formatNs(ns, 1);

let k = 0;
let phi = 0;
const a = { x: 16, y: 10, phi: Math.PI / 4 };
const b = { x: 10, y: 10, phi: Math.PI / 4 };
const rows: [string, () => unknown, number][] = [
  [
    'solveInto (IK, both branches, limits, choice nearest current)',
    () => {
      const j = k++ & MASK;
      return solveInto(poses[j]!, out, opts[(j + 1) & MASK]);
    },
    1_000_000,
  ],
  ['sampleWorkspace (0.5 cm grid, 87 x 87)', () => kin.sampleWorkspace(PAPER, (phi += 0.01)), 60],
  ['ctraj 1000 samples, IK per sample', () => traj.ctraj(PAPER, a, b, t1000), 200],
];
if (shared) {
  rows.push(
    ['forward (FK)', () => kin.forward(PAPER, qs[k++ & MASK]!), 1_000_000],
    ['jacobian', () => kin.jacobian(PAPER, qs[k++ & MASK]!), 1_000_000],
    ['quintic 1 joint x 1000 samples', () => traj.quintic(0, 1, t1000), 2000],
    ['lspb 1 joint x 1000 samples', () => traj.lspb(0, 1, t1000), 2000],
    ['jtraj 3 joints x 1000 samples', () => traj.jtraj([0, -0.5, 1], [1.2, -1.5, 0.3], t1000), 1000],
    [
      'viaPath 3 joints, 5 vias, 20 ms, tacc 0.1',
      () => traj.viaPath(VIAS, { qdmax: PAPER.maxSpeed, qddmax: PAPER.maxAccel, tacc: 0.1 }),
      1000,
    ],
  );
}
console.log(`${label}: load average ${loadavg()[0]!.toFixed(1)}`);
for (const [name, fn, n] of rows) console.log(`| ${name} | ${fmt(perCall(fn, n))} |`);
