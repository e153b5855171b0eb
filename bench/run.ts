/**
 * `npm run bench`: times every case in bench/*.bench.ts with tinybench and prints a Markdown table
 * (mean, p99, target, pass) with the command and the machine, ready to paste into the README.
 */
import { Bench } from 'tinybench';
import { readdirSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { dirname, join } from 'node:path';
import type { BenchCase } from './case';
import { formatNs } from './format';

const here = dirname(fileURLToPath(import.meta.url));
const filter = process.argv[2];

/**
 * The timed function of case number `k`: calls `op` n times in a loop and returns the last result.
 * Each case gets its own copy of the loop's code (the source differs by the case number, so V8
 * compiles it separately): with one shared loop every case would call `op()` from the same site,
 * which goes megamorphic after a few cases and then inlines nothing, so a small op would be timed
 * through a generic call that no real caller makes. With its own loop, a case's `op()` site sees
 * only its own closure, as a caller's loop does (ctraj calling solveInto per sample), and V8 inlines
 * it as it would there.
 */
function batchLoop(k: number, op: () => unknown, n: number): () => unknown {
  const make = new Function(
    'op',
    `"use strict"; // bench case ${k}\nreturn function batch${k}() { let r; for (let i = 0; i < ${n}; i++) r = op(); return r; };`,
  ) as (op: () => unknown) => () => unknown;
  return make(op);
}

const files = readdirSync(here)
  .filter((f) => f.endsWith('.bench.ts'))
  .sort();
const cases: BenchCase[] = [];
for (const f of files) {
  const mod = (await import(pathToFileURL(join(here, f)).href)) as { cases: BenchCase[] };
  cases.push(...mod.cases.filter((c) => !filter || c.name.includes(filter)));
}

// The machine's load while the cases ran: on a shared machine it moves the figures more than the code does.
const load = () => loadavg()[0]!.toFixed(1);
const loadBefore = load();
const bench = new Bench({ time: 500, warmup: true, warmupTime: 200 });
let sink: unknown;
for (const [k, c] of cases.entries()) {
  const batch = batchLoop(k, c.setup(), c.batch ?? 1);
  bench.add(c.name, () => {
    sink = batch();
  });
}
await bench.run();
await bench.run();

const fmt = (ns: number) => formatNs(ns, 2);
console.log(
  `\n\`npm run bench\` — Node ${process.version}, ${cpus()[0]?.model ?? 'unknown CPU'} (${cpus().length} cores), load average ${loadBefore} before, ${load()} after\n`,
);
// The verdict is on the median sample: on a shared VM a few samples are stretched by preemption
// (p99 runs at 2-3x the median), which moves the mean by more than the code does.
console.log('| benchmark | median | mean | p99 | target (median) | meets |');
console.log('|---|---:|---:|---:|---:|:---:|');
let failed = 0;
for (const [i, task] of bench.tasks.entries()) {
  const c = cases[i]!;
  const r = task.result;
  if (!r || r.state !== 'completed') {
    console.log(`| ${c.name} | error | | | | ✗ |`);
    failed++;
    continue;
  }
  const n = c.batch ?? 1;
  const meanNs = (r.latency.mean * 1e6) / n;
  const medianNs = ((r.latency.p50 ?? r.latency.mean) * 1e6) / n;
  const p99Ns = ((r.latency.p99 ?? r.latency.mean) * 1e6) / n;
  const ok = c.targetNs === null || medianNs <= c.targetNs;
  if (!ok) failed++;
  console.log(
    `| ${c.name} | ${fmt(medianNs)} | ${fmt(meanNs)} | ${fmt(p99Ns)} | ${c.targetNs === null ? '—' : '≤ ' + fmt(c.targetNs)} | ${ok ? '✓' : '✗'} |`,
  );
}
if (failed) console.log(`\n${failed} benchmark(s) missed their target.`);
if (sink === Symbol.for('never')) console.log('');
