/**
 * The page on a Chromebook-class CPU (issue 18, section 3): Chromium's CPU throttling (CDP
 * `Emulation.setCPUThrottlingRate`) at 1x, 4x and 6x, against a preview of the e2e build (it is the
 * production build plus the read-only test hooks, which give the frame log):
 *
 *   npx vite build --mode e2e --outDir ../dist-e2e && npx vite preview --mode e2e --outDir ../dist-e2e --port 4340 &
 *   node --import tsx bench/throttled.ts http://127.0.0.1:4340/
 *
 * For each rate, in a fresh context: ready after navigation (`arm3r:ready`); dragging the target
 * across the top view (script time per frame that re-solves, re-plans and redraws); a 3 s move
 * played (frames per second, and the longest task while the arm moves: PerformanceObserver
 * 'longtask'); the writing panel's plan of a word (from typing it to the estimate shown, the
 * panel's debounce included); the Virtual Arduino's simulated speed against real time (its
 * worker's own figures: throttling slows the page's renderer, and the worker with it). The load
 * average is printed beside them.
 */
import { loadavg } from 'node:os';
import { chromium, type Page } from '@playwright/test';
import { chromiumLaunchOptions } from '../test-support/chromium';

const url = process.argv[2];
if (!url) throw new Error('usage: node --import tsx bench/throttled.ts <url>');
const RATES = [1, 4, 6];
const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)] ?? NaN;

interface Hooks {
  toScreen(x: number, y: number): { px: number; py: number };
  resetFrames(): void;
  frames(): { ms: number; drag: boolean; playing: boolean; at: number }[];
  state(): { playback: { state: string }; link: string; plan: { duration: number } | null };
}
const hooks = (page: Page) => page.evaluate(() => !!(window as unknown as { __arm3r?: unknown }).__arm3r);

async function idle(page: Page): Promise<void> {
  await page.waitForFunction(
    () => {
      const s = (window as unknown as { __arm3r: Hooks }).__arm3r.state();
      return s.playback.state === 'idle' && s.link === 'idle';
    },
    null,
    { timeout: 120_000 },
  );
}

async function figures(rate: number) {
  const browser = await chromium.launch(chromiumLaunchOptions);
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  const page = await context.newPage();
  await page.addInitScript(() => {
    const w = window as unknown as { __long: { at: number; ms: number }[] };
    w.__long = [];
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) w.__long.push({ at: e.startTime, ms: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  });
  const cdp = await context.newCDPSession(page);
  await cdp.send('Emulation.setCPUThrottlingRate', { rate });
  await page.goto(url!);
  await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 120_000 });
  if (!(await hooks(page))) throw new Error('no test hooks: preview the e2e build');
  const readyMs = await page.evaluate(() => performance.getEntriesByName('arm3r:ready')[0]!.startTime);
  await idle(page);

  // Drag the target across the top view.
  const canvas = page.locator('#view2d-canvas');
  const box = (await canvas.boundingBox())!;
  const at = (x: number, y: number) =>
    page.evaluate(([x, y]) => (window as unknown as { __arm3r: Hooks }).__arm3r.toScreen(x!, y!), [x, y]);
  const a = await at(16, 4);
  const b = await at(2, 16);
  await page.evaluate(() => (window as unknown as { __arm3r: Hooks }).__arm3r.resetFrames());
  await page.mouse.move(box.x + a.px, box.y + a.py);
  await page.mouse.down();
  for (let i = 1; i <= 60; i++) {
    const u = i / 60;
    await page.mouse.move(box.x + a.px + (b.px - a.px) * u, box.y + a.py + (b.py - a.py) * u);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(r)));
  }
  await page.mouse.up();
  const frames = () => page.evaluate(() => (window as unknown as { __arm3r: Hooks }).__arm3r.frames());
  const drag = (await frames()).filter((f) => f.drag).map((f) => f.ms);

  // A 3 s move, played.
  await page.getByRole('radio', { name: 'Duration', exact: true }).check();
  await page.locator('#traj-duration').fill('3');
  await page.locator('#pose-x').fill('16');
  await page.locator('#pose-y').fill('10');
  await page.locator('#pose-phi').fill('45');
  await page.locator('#traj-plan').click();
  await page.waitForFunction(
    () =>
      Math.abs(((window as unknown as { __arm3r: Hooks }).__arm3r.state().plan?.duration ?? 0) - 3) < 1e-6,
    null,
    { timeout: 120_000 },
  );
  await page.evaluate(() => (window as unknown as { __arm3r: Hooks }).__arm3r.resetFrames());
  const t0 = await page.evaluate(() => performance.now());
  await page.locator('#traj-play').click();
  await page.waitForFunction(
    () => (window as unknown as { __arm3r: Hooks }).__arm3r.state().playback.state === 'playing',
  );
  await idle(page);
  const t1 = await page.evaluate(() => performance.now());
  const play = (await frames()).filter((f) => f.playing);
  const fps = play.length > 1 ? ((play.length - 1) * 1000) / (play[play.length - 1]!.at - play[0]!.at) : NaN;
  const moving = await page.evaluate(
    ([t0, t1]) =>
      (window as unknown as { __long: { at: number; ms: number }[] }).__long.filter(
        (e) => e.at >= t0! && e.at <= t1!,
      ),
    [t0, t1],
  );
  const longest = Math.max(0, ...moving.map((e) => e.ms));

  // Writing: a word typed, to its estimate.
  const w0 = Date.now();
  await page.locator('#writing-text').fill('Arm3R');
  await page
    .locator('#writing-info')
    .getByText(/Estimated writing time/)
    .waitFor({ timeout: 120_000 });
  const writingMs = Date.now() - w0;

  // The Virtual Arduino: connected, idle, its speed over a few seconds.
  await page.locator('#link-select').selectOption('virtual-arduino');
  await page.locator('#link-state').getByText('idle', { exact: true }).waitFor({ timeout: 120_000 });
  await page.waitForTimeout(4000);
  const va = await page.evaluate(() => {
    const hook = (
      window as unknown as { __arm3rVirtual: { telemetry(): { speed: Record<string, number> } | null } }
    ).__arm3rVirtual;
    return hook.telemetry()?.speed ?? null;
  });
  const banner = (await page.locator('#va-slow').textContent()) ?? '';
  await browser.close();
  return { rate, readyMs, drag, fps, longest, writingMs, va, banner };
}

console.log(
  `load average ${loadavg()
    .map((l) => l.toFixed(1))
    .join(' ')}`,
);
console.log(
  '| CPU | ready | drag frame median (p95) | playback | longest task while moving | writing "Arm3R" planned | Virtual Arduino |',
);
console.log('|---|---:|---:|---:|---:|---:|---|');
for (const rate of RATES) {
  const f = await figures(rate);
  const p95 = [...f.drag].sort((a, b) => a - b)[Math.floor(0.95 * f.drag.length)] ?? NaN;
  const va = f.va
    ? `${f.va.mhz!.toFixed(1)} MHz, ${f.va.realTime!.toFixed(2)}x real time${f.banner ? ` (banner: "${f.banner}")` : ''}`
    : 'no figures';
  console.log(
    `| ${rate}x | ${f.readyMs.toFixed(0)} ms | ${median(f.drag).toFixed(1)} ms (${p95.toFixed(1)}) | ${f.fps.toFixed(1)} fps | ${f.longest.toFixed(0)} ms | ${f.writingMs} ms | ${va} |`,
  );
}
