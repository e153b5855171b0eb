/**
 * What drawing a long plan costs the page's main thread (issue 16, section 1: "the page never
 * blocks for more than 50 ms"): a 300 s move (15,001 setpoints at 20 ms) typed into the Move
 * panel's Duration (planned and previewed: plots, top view, 3D view), then started with Go, and a
 * program's 300 s step started with Run.
 *
 *   npx vite build --mode e2e --outDir ../dist-e2e && npx vite preview --outDir ../dist-e2e --port <port> &
 *   node --import tsx bench/plan-draw.ts http://127.0.0.1:<port>/ [--profile]
 *
 * For each stage: the page's long tasks (PerformanceObserver 'longtask': every task over 50 ms),
 * and the main thread's script and task time from CDP's Performance.getMetrics (ScriptDuration,
 * TaskDuration: time the renderer's main thread spent, so less sensitive to the machine's load
 * than wall time, though a loaded machine still stretches them). With --profile, the functions
 * that took the most self time in each stage (CDP Profiler; build with --minify false to read
 * the names). The machine's load average is printed with the figures.
 */
import { loadavg } from 'node:os';
import { chromium, type CDPSession } from '@playwright/test';
import type { Program, Step } from '../src/program/types';
import { chromiumLaunchOptions } from '../test-support/chromium';
import { longest, observeLongTasks, takeLongTasks } from './long-tasks';

const url = process.argv[2];
const profile = process.argv.includes('--profile');
if (!url) throw new Error('usage: node --import tsx bench/plan-draw.ts <url> [--profile]');

interface ProfileNode {
  id: number;
  callFrame: { functionName: string; url: string; lineNumber: number };
  children?: number[];
}
interface Profile {
  nodes: ProfileNode[];
  samples: number[];
  timeDeltas: number[];
}

/** Self time (ms) per function, largest first. */
function selfTimes(p: Profile, top: number): string[] {
  const byId = new Map(p.nodes.map((n) => [n.id, n]));
  const self = new Map<string, number>();
  p.samples.forEach((id, i) => {
    const n = byId.get(id)!;
    const f = n.callFrame;
    const file = f.url.split('/').pop() ?? '';
    const key = `${f.functionName || '(anonymous)'} ${file}:${f.lineNumber + 1}`;
    self.set(key, (self.get(key) ?? 0) + (p.timeDeltas[i] ?? 0) / 1000);
  });
  return [...self]
    .filter(([k]) => !k.startsWith('(idle)') && !k.startsWith('(program)'))
    .sort((a, b) => b[1] - a[1])
    .slice(0, top)
    .map(([k, ms]) => `${ms.toFixed(0).padStart(6)} ms  ${k}`);
}

/**
 * Total time (ms, the function and what it called) of the page's drawing entry points: the plots'
 * setTrajectory and flushFollowed, the views' setPaths and their per-frame render (main.ts's
 * updatePlots and updatePaths call the first ones; frame() calls the renders). A recursive call
 * is counted once.
 */
const DRAWING = ['setTrajectory', 'flushFollowed', 'setPaths', 'render', 'unpackStep'];
function inclusive(p: Profile): string {
  const byId = new Map(p.nodes.map((n) => [n.id, n]));
  const parent = new Map<number, number>();
  for (const n of p.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
  const total = new Map<string, number>();
  p.samples.forEach((id, i) => {
    const seen = new Set<string>();
    for (let at: number | undefined = id; at !== undefined; at = parent.get(at)) {
      const f = byId.get(at)!.callFrame;
      if (!DRAWING.includes(f.functionName)) continue;
      const key = `${f.functionName}:${f.lineNumber + 1}`;
      if (seen.has(key)) continue;
      seen.add(key);
      total.set(key, (total.get(key) ?? 0) + (p.timeDeltas[i] ?? 0) / 1000);
    }
  });
  return [...total]
    .sort((a, b) => b[1] - a[1])
    .map(([k, ms]) => `${k} ${ms.toFixed(0)} ms`)
    .join(', ');
}

async function metrics(cdp: CDPSession): Promise<Record<string, number>> {
  const m = (await cdp.send('Performance.getMetrics')) as { metrics: { name: string; value: number }[] };
  return Object.fromEntries(m.metrics.map((x) => [x.name, x.value]));
}

const program = (name: string, steps: Step[]): Program => ({ arm3r: 'program', version: 1, name, steps });
const HOUR = program(
  'an hour of moves',
  Array.from({ length: 12 }, (_, i) => ({
    kind: 'joints',
    q: i % 2 ? [0, 0, 0] : [30, -30, 30],
    duration: 300,
  })),
);

const browser = await chromium.launch(chromiumLaunchOptions);
const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
await observeLongTasks(page);
await page.goto(url);
await page.waitForSelector('body[data-ready=true]');
const cdp = await page.context().newCDPSession(page);
await cdp.send('Performance.enable');
if (profile) {
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
}
// The page's own start (the 3D view's shaders, the first frames) is not a plan's cost.
await page.waitForTimeout(3000);

const rows: string[] = [];
const profiles: string[] = [];
const stage = async (what: string, act: () => Promise<void>) => {
  await takeLongTasks(page);
  if (profile) await cdp.send('Profiler.start');
  const m0 = await metrics(cdp);
  const t0 = performance.now();
  await act();
  const wall = performance.now() - t0;
  const m1 = await metrics(cdp);
  const tasks = await takeLongTasks(page);
  if (profile) {
    const { profile: p } = (await cdp.send('Profiler.stop')) as { profile: Profile };
    profiles.push(
      `### ${what}\n\nincluding callees: ${inclusive(p)}\n\n\`\`\`\n${selfTimes(p, 15).join('\n')}\n\`\`\``,
    );
  }
  const d = (k: string) => ((m1[k]! - m0[k]!) * 1000).toFixed(0);
  rows.push(
    `| ${what} | ${(wall / 1000).toFixed(1)} s | ${tasks.length} | ${longest(tasks)} | ${tasks.reduce((a, b) => a + b, 0).toFixed(0)} ms | ${d('ScriptDuration')} ms | ${d('TaskDuration')} ms |`,
  );
};

const samples = (n: number) =>
  page.waitForFunction(
    (n) => document.querySelector<HTMLElement>('#plots .plot')?.dataset.samples === String(n),
    n,
    { timeout: 120_000 },
  );
const playing = () =>
  page.waitForFunction(() => window.__arm3r!.state().playback.state === 'playing', null, {
    timeout: 120_000,
    polling: 500,
  });

await stage('nothing: the page idle for 3 s (its own frames, the baseline)', () => page.waitForTimeout(3000));
await stage('Move panel: Duration 300 typed (planned, previewed: plots and both views)', async () => {
  await page.locator('#traj-duration').fill('300');
  await samples(15001);
  await page.waitForTimeout(1000);
});
await stage('Move panel: Go (the 300 s move starts playing)', async () => {
  await page.locator('#pose-go').click();
  await playing();
  await page.waitForTimeout(1000);
});
await stage('Move panel: 3 s of the 300 s move playing', () => page.waitForTimeout(3000));
await page.locator('#traj-duration').fill('2');
await page.locator('#link-estop').click();
await page.waitForTimeout(1500);
await page.locator('#link-clear').click();
await page.waitForTimeout(500);

await page.locator('#panel-program summary').click();
const msg = page.locator('#program-msg');
await page.locator('#program-import').setInputFiles({
  name: 'hour.json',
  mimeType: 'application/json',
  buffer: Buffer.from(JSON.stringify(HOUR)),
});
await msg.filter({ hasText: /^Loaded/ }).waitFor();
await page.locator('#program-check').click();
await msg.filter({ hasText: /^Checked/ }).waitFor({ timeout: 600_000 });
await stage('Program: Run (the first 300 s step compiled in the worker, drawn, started)', async () => {
  await page.locator('#program-run').click();
  await page
    .locator('#program-status')
    .filter({ hasText: /^Step 1 of 12/ })
    .waitFor({ timeout: 600_000 });
  await samples(15001);
  await page.waitForTimeout(1000);
});
console.error('program:', await page.locator('#program-status').textContent(), '|', await msg.textContent());
if (await page.locator('#program-stop').isEnabled()) await page.locator('#program-stop').click();

console.log(
  `load average ${loadavg()
    .map((x) => x.toFixed(2))
    .join(' ')}\n`,
);
console.log(
  '| what | took | long tasks (> 50 ms) | longest | sum of long tasks | main-thread script time | main-thread task time |',
);
console.log('|---|---|---|---|---|---|---|');
for (const r of rows) console.log(r);
if (profile) console.log('\n## Self time by function (CDP Profiler)\n\n' + profiles.join('\n\n'));
await browser.close();
