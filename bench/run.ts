/**
 * `npm run bench`: times every case in bench/*.bench.ts with tinybench and prints a Markdown table
 * (mean, p99, target, pass) with the command and the machine, ready to paste into the README.
 */
import { Bench } from 'tinybench';
import { readdirSync } from 'node:fs';
import { cpus } from 'node:os';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { dirname, join } from 'node:path';
import type { BenchCase } from './case';

const here = dirname(fileURLToPath(import.meta.url));
const filter = process.argv[2];

const files = readdirSync(here)
  .filter((f) => f.endsWith('.bench.ts'))
  .sort();
const cases: BenchCase[] = [];
for (const f of files) {
  const mod = (await import(pathToFileURL(join(here, f)).href)) as { cases: BenchCase[] };
  cases.push(...mod.cases.filter((c) => !filter || c.name.includes(filter)));
}

const bench = new Bench({ time: 500, warmup: true, warmupTime: 200 });
let sink: unknown;
for (const c of cases) {
  const op = c.setup();
  const n = c.batch ?? 1;
  bench.add(
    c.name,
    n === 1
      ? () => {
          sink = op();
        }
      : () => {
          for (let i = 0; i < n; i++) sink = op();
        },
  );
}
await bench.run();

const fmt = (ns: number) =>
  ns >= 1e6
    ? `${(ns / 1e6).toFixed(3)} ms`
    : ns >= 1e3
      ? `${(ns / 1e3).toFixed(2)} µs`
      : `${ns.toFixed(0)} ns`;
console.log(
  `\n\`npm run bench\` — Node ${process.version}, ${cpus()[0]?.model ?? 'unknown CPU'} (${cpus().length} cores)\n`,
);
console.log('| benchmark | mean | p99 | target | meets |');
console.log('|---|---:|---:|---:|:---:|');
let failed = 0;
for (const [i, task] of bench.tasks.entries()) {
  const c = cases[i]!;
  const r = task.result;
  if (!r || r.state !== 'completed') {
    console.log(`| ${c.name} | error | | | ✗ |`);
    failed++;
    continue;
  }
  const n = c.batch ?? 1;
  const meanNs = (r.latency.mean * 1e6) / n;
  const p99Ns = ((r.latency.p99 ?? r.latency.mean) * 1e6) / n;
  const ok = c.targetNs === null || meanNs <= c.targetNs;
  if (!ok) failed++;
  console.log(
    `| ${c.name} | ${fmt(meanNs)} | ${fmt(p99Ns)} | ${c.targetNs === null ? '—' : '≤ ' + fmt(c.targetNs)} | ${ok ? '✓' : '✗'} |`,
  );
}
if (failed) console.log(`\n${failed} benchmark(s) missed their target.`);
if (sink === Symbol.for('never')) console.log('');
