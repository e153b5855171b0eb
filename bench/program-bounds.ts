/**
 * What the largest programs cost (issue 16, section 1): in Node, the checker's time and heap; in
 * the page, the longest task on its main thread and its heap while the largest program the import
 * takes is imported and checked, and while an hour-long program of 5-minute moves is checked and
 * its first step compiled and shown.
 *
 *   npx vite build --mode e2e --outDir ../dist-e2e && npx vite preview --outDir ../dist-e2e --port <port> &
 *   node --expose-gc --import tsx bench/program-bounds.ts http://127.0.0.1:<port>/
 *
 * Without a URL only the Node part runs. Times depend on the machine and its load; the heap and
 * the page's long tasks (PerformanceObserver 'longtask': every task over 50 ms) are what matter.
 */
import { chromium, type Page } from '@playwright/test';
import { PAPER } from '../src/arm';
import { checkProgram, compileStep } from '../src/program/check';
import { packStep, unpackStep } from '../src/program/pack';
import { parseProgram } from '../src/program/validate';
import type { Program, Step } from '../src/program/types';
import { chromiumLaunchOptions } from '../test-support/chromium';
import { longest, observeLongTasks, takeLongTasks } from './long-tasks';

const url = process.argv[2];
const gc = (globalThis as { gc?: () => void }).gc;
if (!gc) throw new Error('run with node --expose-gc --import tsx');
const heapMB = () => (gc(), process.memoryUsage().heapUsed / 1e6);
const mb = (x: number) => `${x.toFixed(1)} MB`;

const program = (name: string, steps: Step[]): Program => ({ arm3r: 'program', version: 1, name, steps });
const joints300 = (i: number): Step => ({
  kind: 'joints',
  q: i % 2 ? [0, 0, 0] : [30, -30, 30],
  duration: 300,
});
const WRITES = program(
  '500 writes',
  Array.from({ length: 500 }, () => ({ kind: 'write', text: '0123456789'.repeat(6), height: 0.2 })),
);
const HOUR = program(
  'an hour of moves',
  Array.from({ length: 12 }, (_, i) => joints300(i)),
);
const OVER = program(
  '500 moves of 300 s',
  Array.from({ length: 500 }, (_, i) => joints300(i)),
);

console.log('## In Node (the checker arm3r run and the worker use)\n');
console.log(
  '| program | parse | check | check time (with a GC after each step) | heap retained by the result | live heap between steps, at most | every step compiled and kept (what the check used to hold) |',
);
console.log('|---|---|---|---|---|---|---|');
for (const p of [OVER, HOUR, WRITES]) {
  const parsed = parseProgram(JSON.stringify(p));
  const h0 = heapMB();
  let peak = h0;
  const t0 = performance.now();
  // The unvalidated program for OVER: the checker's own bound, as for a program built in code.
  const c = checkProgram(PAPER, p, {
    start: PAPER.home,
    onStep: () => (peak = Math.max(peak, heapMB())),
  });
  const ms = performance.now() - t0;
  const h1 = heapMB();
  // The old check kept every step's job and move: compile them all and keep them, to compare.
  const kept = c.ok ? c.steps.map((s) => compileStep(PAPER, s)) : [];
  const h2 = heapMB();
  kept.length = 0;
  const what = c.ok
    ? `ok, ${c.steps.length} steps, ${c.durationS.toFixed(0)} s, ${c.samples} setpoints`
    : c.reason;
  console.log(
    `| ${p.name} | ${parsed.ok ? 'accepted' : parsed.message.slice(0, 60) + '…'} | ${what.slice(0, 70)} | ${ms.toFixed(0)} ms | ${mb(h1 - h0)} | ${mb(peak - h0)} | ${c.ok ? mb(h2 - h1) : '—'} |`,
  );
}

{
  // One 5-minute step across the worker boundary: structured clone as objects vs packed.
  const c = checkProgram(PAPER, program('one', [joints300(0)]), { start: PAPER.home });
  if (!c.ok) throw new Error(c.message);
  const s = compileStep(PAPER, c.steps[0]!);
  if (!s.ok) throw new Error(s.message);
  const best = (f: () => void) => {
    let m = Infinity;
    for (let i = 0; i < 7; i++) {
      const t = performance.now();
      f();
      m = Math.min(m, performance.now() - t);
    }
    return m;
  };
  const asObjects = best(() => structuredClone(s.step));
  const packed = best(() => {
    const { packed, transfer } = packStep(s.step);
    unpackStep(structuredClone(packed, { transfer }));
  });
  console.log(
    `\nOne 300 s step (15,001 setpoints and its trajectory) across the worker boundary: structured clone of the objects ${asObjects.toFixed(1)} ms; packed, transferred and unpacked ${packed.toFixed(1)} ms (best of 7; the page's side is the unpacking).`,
  );
}

async function pageHeapMB(page: Page): Promise<number> {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('HeapProfiler.collectGarbage');
  const h = (await cdp.send('Runtime.getHeapUsage')) as { usedSize: number };
  await cdp.detach();
  return h.usedSize / 1e6;
}

if (url) {
  const browser = await chromium.launch(chromiumLaunchOptions);
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  await observeLongTasks(page);
  await page.goto(url);
  await page.waitForSelector('body[data-ready=true]');
  await page.locator('#panel-program summary').click();
  const msg = page.locator('#program-msg');
  const rows: string[] = [];
  const stage = async (what: string, act: () => Promise<void>) => {
    await takeLongTasks(page);
    const h0 = await pageHeapMB(page);
    const t0 = performance.now();
    await act();
    const wall = performance.now() - t0;
    const tasks = await takeLongTasks(page);
    const h1 = await pageHeapMB(page);
    rows.push(
      `| ${what} | ${(wall / 1000).toFixed(1)} s | ${tasks.length} | ${longest(tasks, 'none over 50 ms')} | ${mb(h0)} → ${mb(h1)} |`,
    );
  };
  const load = (p: Program) =>
    page.locator('#program-import').setInputFiles({
      name: `${p.name}.json`,
      mimeType: 'application/json',
      buffer: Buffer.from(JSON.stringify(p)),
    });
  // The page's own start (the 3D view's shaders, the first frames) is not a program's cost.
  await page.waitForTimeout(3000);
  await stage('nothing: the page idle for 4 s (its own frames, the baseline)', () =>
    page.waitForTimeout(4000),
  );
  await stage('import 500 write steps of 60 characters (the largest the import takes)', async () => {
    await load(WRITES);
    await msg.filter({ hasText: /^Loaded/ }).waitFor();
  });
  await stage('check them (refused at the hour, in the worker)', async () => {
    await page.locator('#program-check').click();
    await msg.filter({ hasText: /^Check: step \d+/ }).waitFor({ timeout: 600_000 });
  });
  await stage('import 12 joint moves of 300 s (an hour)', async () => {
    await load(HOUR);
    await msg.filter({ hasText: /^Loaded/ }).waitFor();
  });
  await stage('check them (passes: 3600 s, 180,012 setpoints)', async () => {
    await page.locator('#program-check').click();
    await msg.filter({ hasText: /^Checked/ }).waitFor({ timeout: 600_000 });
  });
  await stage('Run: the first 300 s step compiled, handed over, plotted, started', async () => {
    await page.locator('#program-run').click();
    await page
      .locator('#program-status')
      .filter({ hasText: /^Step 1 of 12/ })
      .waitFor({ timeout: 600_000 });
    await page.waitForTimeout(1000);
  });
  await page.locator('#program-stop').click();
  console.log('\n## In the page (Chromium, the e2e build)\n');
  console.log('| what | took | long tasks (> 50 ms) | longest | main-thread heap after GC |');
  console.log('|---|---|---|---|---|');
  for (const r of rows) console.log(r);
  await browser.close();
}
