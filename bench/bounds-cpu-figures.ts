/**
 * The input-bound figures (bench/bounds.bench.ts) in CPU time: `npx tsx bench/bounds-cpu-figures.ts`.
 * On a shared machine a benchmark's wall-clock time is mostly time spent waiting for a core (at a
 * load average of 12 on 2 cores the process runs about a sixth of the time); the process's own CPU
 * time (process.cpuUsage, user + system) is what the work costs, and what a quiet machine's wall
 * clock would show. Each figure is the median of 20 runs after 5 warm-up runs; the 100,000-point
 * path is split into its stages: import (parseSvg), fit to the default area, and plan (checks,
 * simplification, reach, tool path). The load average is printed before and after.
 */
import { loadavg } from 'node:os';
import { cpuNs } from './cpu-clock';
import { PAPER } from '../src/arm';
import { DEFAULT_AREA, fitStrokes, parseSvg, planWriting } from '../src/writing';
import { densePathSvg, hostileSvgs } from '../test-support/writing/hostile';

const RUNS = 25;
const WARMUP = 5;

const cpuMs = () => cpuNs() / 1e6;
const median = (xs: number[]) => {
  const s = xs.slice(WARMUP).sort((a, b) => a - b);
  return s[s.length >> 1]!;
};
const load = () =>
  loadavg()
    .map((l) => l.toFixed(1))
    .join(', ');

console.log(`load average before: ${load()}\n`);
console.log('| input | CPU time, median | target |');
console.log('|---|---:|---:|');
for (const c of hostileSvgs()) {
  const xs: number[] = [];
  for (let i = 0; i < RUNS; i++) {
    const t = cpuMs();
    try {
      parseSvg(c.svg);
    } catch {
      // a refusal: its cost is what is measured
    }
    xs.push(cpuMs() - t);
  }
  console.log(
    `| 1 MB SVG, ${c.name} (${c.refused ? 'refused' : 'imported'}) | ${median(xs).toFixed(1)} ms | ≤ 100 ms |`,
  );
}

const svg = densePathSvg(100_000);
const stages = { import: [] as number[], fit: [] as number[], plan: [] as number[], all: [] as number[] };
for (let i = 0; i < RUNS; i++) {
  const t0 = cpuMs();
  const strokes = parseSvg(svg);
  const t1 = cpuMs();
  const fitted = fitStrokes(strokes, DEFAULT_AREA);
  const t2 = cpuMs();
  const p = planWriting(PAPER, fitted);
  const t3 = cpuMs();
  if (!p.ok) throw new Error(p.message);
  stages.import.push(t1 - t0);
  stages.fit.push(t2 - t1);
  stages.plan.push(t3 - t2);
  stages.all.push(t3 - t0);
}
const f = (xs: number[]) => `${median(xs).toFixed(1)} ms`;
console.log(
  `| 100,000-point path: imported ${f(stages.import)}, fitted ${f(stages.fit)}, planned ${f(stages.plan)}; in all | ${f(stages.all)} | ≤ 200 ms |`,
);
console.log(`\nload average after: ${load()}`);
