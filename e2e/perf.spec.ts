/**
 * The page's figures (issue 3, section 8), measured in headless Chromium and printed as a table:
 *
 * - JavaScript the page fetches to become ready (requested before `arm3r:ready`: the page and the
 *   move planner's worker), gzip total (<= 250 kB); and, as a figure, everything fetched until
 *   the first Go has played (the 3D view's three.js and the service worker's registration are
 *   fetched just after ready: web/views/view3d-lazy.ts, web/pwa/);
 * - interactive after navigation: the app's `arm3r:ready` mark (simulated arm connected, panels
 *   and views drawn, first plan previewed), and the first Go answered (<= 1 s on localhost);
 * - dragging the target in the top view at 1280x720: script time per frame that re-solves the IK,
 *   re-plans the preview, redraws the plots and both views (<= 8 ms, Performance API);
 * - playback: frames per second with both views and the plots live, against the display rate.
 *
 * The size budget is always enforced. The timing budgets depend on the machine: a CI runner shared
 * with other jobs (or a 2-core box running the whole suite in parallel) is far slower than a
 * classroom laptop, so by default the timings are only measured and printed (no assertion in the
 * default run depends on the machine's speed), and the budgets, with the drag's frame count and
 * the playback rate, are checked with ARM3R_PERF_STRICT=1. The JS measured is the e2e build's,
 * which carries the test hooks (web/test-hooks/, about 2 kB raw) the production build leaves out.
 * The browser runs as on a machine without a GPU (playwright.config.ts): WebGL on SwiftShader, the
 * page composited in software. (Compositing through SwiftShader too, headless Chromium's default
 * here, spent 60-100 ms per frame in SkiaOutputSurfaceImplOnGpu::SwapBuffers and capped playback
 * at 10-16 fps whatever the page drew.) Run alone on a quiet machine:
 * `ARM3R_PERF_STRICT=1 npx playwright test e2e/perf.spec.ts --workers 1`.
 */
import { expect, test } from '@playwright/test';
import { gzipSync } from 'node:zlib';
import { cpus, loadavg } from 'node:os';
import { setPose, state, waitIdle } from './fixtures/app';

const strict = process.env.ARM3R_PERF_STRICT === '1';

// Playwright's trace recorder takes a screencast of every frame, which cost the page about a quarter
// of its frame rate on a 2-core box (41 against 54 fps): the figures are measured with it off.
test.use({ trace: 'off' });

const pct = (xs: number[], p: number) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor((p / 100) * s.length))] ?? NaN;
};
const mean = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;

test('figures: JS size, time to interactive, drag re-plan per frame, playback rate', async ({
  page,
}, info) => {
  test.setTimeout(120_000);
  await page.setViewportSize({ width: 1280, height: 720 });
  const scripts = new Map<string, Promise<Buffer>>();
  page.on('response', (r) => {
    if (r.request().resourceType() === 'script') scripts.set(r.url(), r.body());
  });
  const navStart = Date.now();
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  const readyMs = await page.evaluate(() => performance.getEntriesByName('arm3r:ready')[0]!.startTime);
  // First interaction: Go to the paper's goal, answered (playing) how long after navigation.
  await setPose(page, 12, 10, 90);
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
  const firstGoMs = Date.now() - navStart;
  await waitIdle(page);

  // What was asked for before the page was ready (the Resource Timing of the page: its scripts
  // and its workers' scripts), and everything fetched by the first Go.
  const beforeReady = new Set(
    await page.evaluate(() => {
      const ready = performance.getEntriesByName('arm3r:ready')[0]!.startTime;
      return performance
        .getEntriesByType('resource')
        .filter((e) => e.startTime < ready && /\.js($|\?)/.test(e.name))
        .map((e) => e.name);
    }),
  );
  let rawBytes = 0;
  let gzBytes = 0;
  let allRaw = 0;
  let allGz = 0;
  for (const [url, body] of scripts) {
    const b = await body;
    const gz = gzipSync(b, { level: 9 }).length;
    allRaw += b.length;
    allGz += gz;
    if (!beforeReady.has(url)) continue;
    rawBytes += b.length;
    gzBytes += gz;
  }

  // Drag the target across the top view; every frame with a pick re-solves, re-plans, redraws.
  await page.getByRole('radio', { name: 'LSPB', exact: true }).check();
  const canvas = page.locator('#view2d-canvas');
  const box = (await canvas.boundingBox())!;
  const at = (x: number, y: number) => page.evaluate(([x, y]) => window.__arm3r!.toScreen(x!, y!), [x, y]);
  const a = await at(16, 4);
  const b = await at(2, 16);
  await page.evaluate(() => window.__arm3r!.resetFrames());
  await page.mouse.move(box.x + a.px, box.y + a.py);
  await page.mouse.down();
  const steps = 120;
  for (let i = 1; i <= steps; i++) {
    const u = i / steps;
    await page.mouse.move(box.x + a.px + (b.px - a.px) * u, box.y + a.py + (b.py - a.py) * u);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(r)));
  }
  await page.mouse.up();
  // Let the drag's last pick land before the fields are typed over (else it can win the race).
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const dragFrames = (await page.evaluate(() => window.__arm3r!.frames()))
    .filter((f) => f.drag)
    .map((f) => f.ms);

  // Playback: a 3 s move with both views and the plots live.
  await page.getByRole('radio', { name: 'Duration', exact: true }).check();
  await page.locator('#traj-duration').fill('3');
  await setPose(page, 16, 10, 45);
  await expect
    .poll(async () => {
      const t = (await state(page)).target;
      return [t.x, t.y, Math.round(t.phiDeg)];
    })
    .toEqual([16, 10, 45]);
  await page.locator('#traj-plan').click();
  await expect.poll(async () => (await state(page)).plan?.duration).toBeCloseTo(3, 6);
  // The display's rate: animation frames per second while idle.
  const displayFps = await page.evaluate(
    () =>
      new Promise<number>((resolve) => {
        let n = 0;
        const t0 = performance.now();
        const step = () => {
          n++;
          if (performance.now() - t0 < 1000) requestAnimationFrame(step);
          else resolve((n * 1000) / (performance.now() - t0));
        };
        requestAnimationFrame(step);
      }),
  );
  await page.evaluate(() => window.__arm3r!.resetFrames());
  await page.locator('#traj-play').click();
  await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
  await waitIdle(page);
  const play = (await page.evaluate(() => window.__arm3r!.frames())).filter((f) => f.playing);
  const playSpan = (play[play.length - 1]!.at - play[0]!.at) / 1000;
  const playFps = (play.length - 1) / playSpan;
  const playMs = play.map((f) => f.ms);

  const rows: [string, string, string, boolean][] = [
    [
      'JS on first load, fetched before ready (gzip)',
      `${(gzBytes / 1024).toFixed(1)} kB (${(rawBytes / 1024).toFixed(0)} kB raw)`,
      '≤ 250 kB',
      gzBytes <= 250 * 1024,
    ],
    [
      'JS fetched by the first Go played (gzip)',
      `${(allGz / 1024).toFixed(1)} kB (${(allRaw / 1024).toFixed(0)} kB raw)`,
      '—',
      true,
    ],
    ['ready after navigation (arm3r:ready)', `${readyMs.toFixed(0)} ms`, '≤ 1000 ms', readyMs <= 1000],
    ['first Go answered after navigation', `${firstGoMs} ms`, '—', true],
    [
      `drag re-solve + re-plan + redraw (${dragFrames.length} frames)`,
      `median ${pct(dragFrames, 50).toFixed(2)} ms, mean ${mean(dragFrames).toFixed(2)} ms, p95 ${pct(dragFrames, 95).toFixed(2)} ms, max ${Math.max(...dragFrames).toFixed(2)} ms`,
      '≤ 8 ms / frame',
      pct(dragFrames, 95) <= 8,
    ],
    [
      'playback, both views + plots live',
      `${playFps.toFixed(1)} fps (display ${displayFps.toFixed(1)} fps), frame script mean ${mean(playMs).toFixed(2)} ms, p95 ${pct(playMs, 95).toFixed(2)} ms`,
      'display rate',
      playFps >= displayFps * 0.9,
    ],
  ];
  const table = [
    `Headless Chromium, 1280x720, ${process.env.CI ? 'CI' : 'local'} run, load average ${loadavg()
      .map((l) => l.toFixed(1))
      .join(' ')} on ${cpus().length} cores`,
    '| figure | measured | target | meets |',
    '|---|---|---|:---:|',
    ...rows.map(([n, m, t, ok]) => `| ${n} | ${m} | ${t} | ${ok ? '✓' : '✗'} |`),
  ].join('\n');
  console.log('\n' + table + '\n');
  await info.attach('figures.md', { body: table, contentType: 'text/markdown' });

  expect(gzBytes).toBeLessThanOrEqual(250 * 1024);
  // The drag re-planned in frames at all (what the figure is made of), whatever their number.
  expect(dragFrames.length).toBeGreaterThan(0);
  expect(play.length).toBeGreaterThan(1);
  if (strict) {
    expect(dragFrames.length).toBeGreaterThan(steps / 2);
    expect(readyMs).toBeLessThanOrEqual(1000);
    expect(pct(dragFrames, 95)).toBeLessThanOrEqual(8);
    expect(playFps).toBeGreaterThanOrEqual(displayFps * 0.9);
  }
});

/**
 * Long tasks (the Long Tasks API: main-thread tasks over 50 ms) while the Writing panel plans a
 * typed text and a big SVG drawing (in the planning worker) and while the arm writes it: the
 * figure is reported; only ARM3R_PERF_STRICT=1 asserts that there are none.
 */
test('figures: long tasks on the main thread while planning and writing', async ({ page }, info) => {
  test.setTimeout(240_000);
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.addInitScript(() => {
    const w = window as unknown as { __longTasks: { at: number; ms: number }[] };
    w.__longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) w.__longTasks.push({ at: e.startTime, ms: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  });
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  await page.evaluate(() => new Promise((r) => setTimeout(r, 500)));
  const now = () => page.evaluate(() => performance.now());
  const tasksSince = (t0: number) =>
    page.evaluate(
      (t) =>
        (window as unknown as { __longTasks: { at: number; ms: number }[] }).__longTasks.filter(
          (x) => x.at >= t,
        ),
      t0,
    );
  /** The frame loop's work per frame (ms) since t (its median and 95th percentile). */
  const framesSince = async (t: number) => {
    const ms = (await page.evaluate(() => window.__arm3r!.frames()))
      .filter((f) => f.at >= t)
      .map((f) => f.ms);
    return `${ms.length} frames, median ${pct(ms, 50).toFixed(1)} ms, p95 ${pct(ms, 95).toFixed(1)} ms`;
  };
  const summary = (xs: { ms: number }[]) =>
    xs.length ? `${xs.length}, longest ${Math.max(...xs.map((x) => x.ms)).toFixed(0)} ms` : 'none';
  const planned = () =>
    expect(page.locator('#writing-info')).toHaveText(/Estimated writing time/, { timeout: 120_000 });

  const hook = '__arm3rWriting' as const;
  type WritingHook = { strokes(): unknown[]; planning(): boolean; plan(): { setpoints: number } | null };
  const writingState = () =>
    page.evaluate((k) => {
      const w = (window as unknown as Record<string, WritingHook>)[k]!;
      return { strokes: w.strokes().length, planning: w.planning(), setpoints: w.plan()?.setpoints ?? 0 };
    }, hook);

  // Baseline: the page idle for 3 s (the frame loop runs, nothing changes).
  let t0 = await now();
  await page.evaluate(() => new Promise((r) => setTimeout(r, 3000)));
  const idle = await tasksSince(t0);

  // Baseline: a 2 s move played (the views, plots and link busy as while writing).
  t0 = await now();
  await page.locator('#traj-play').click();
  await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
  await waitIdle(page);
  const moving = await tasksSince(t0);
  const movingFrames = await framesSince(t0);

  // Typing a text, key by key (each key plans again after a short pause).
  t0 = await now();
  await page.locator('#writing-text').fill('');
  await page.locator('#writing-text').pressSequentially('HELLO 42', { delay: 40 });
  await planned();
  const typing = await tasksSince(t0);

  // A big drawing: 150 polylines of 60 points (9000 points), parsed, fitted and planned.
  const lines: string[] = [];
  for (let i = 0; i < 150; i++) {
    const pts = Array.from({ length: 60 }, (_, k) => {
      const u = k / 59;
      return `${(i * 2 + u * 1.5).toFixed(3)},${(10 + 8 * Math.sin(u * Math.PI * 2 + i)).toFixed(3)}`;
    });
    lines.push(`<polyline points="${pts.join(' ')}"/>`);
  }
  const svg = `<svg xmlns="http://www.w3.org/2000/svg">${lines.join('')}</svg>`;
  const typedSetpoints = (await writingState()).setpoints;
  t0 = await now();
  const started = Date.now();
  await page
    .locator('#writing-import')
    .setInputFiles({ name: 'big.svg', mimeType: 'image/svg+xml', buffer: Buffer.from(svg) });
  // Polled without reading the strokes (copying 9000 points each time would load the page).
  await expect
    .poll(
      () =>
        page.evaluate((k) => {
          const w = (window as unknown as Record<string, WritingHook>)[k]!;
          return !w.planning() && (w.plan()?.setpoints ?? 0) !== 0;
        }, hook),
      { timeout: 180_000 },
    )
    .toBe(true);
  await expect.poll(async () => (await writingState()).setpoints !== typedSetpoints).toBe(true);
  await planned();
  const planS = (Date.now() - started) / 1000;
  const importing = await tasksSince(t0);
  const { setpoints, strokes } = await writingState();

  // Writing it for a while (progress, ink drawn over the top view and in the preview), then abort.
  t0 = await now();
  await page.locator('#writing-write').click();
  await expect(page.locator('#writing-left')).toHaveText(/s left/);
  await page.evaluate(() => new Promise((r) => setTimeout(r, 8000)));
  await page.locator('#writing-abort').click();
  await expect(page.locator('#writing-left')).toHaveText(/Aborted/);
  const writing = await tasksSince(t0);
  const writingFrames = await framesSince(t0);

  const table = [
    `Long tasks (> 50 ms) on the main thread, headless Chromium 1280x720, load average ${loadavg()
      .map((l) => l.toFixed(1))
      .join(' ')} on ${cpus().length} cores`,
    '| input | long tasks | frame loop work |',
    '|---|---|---|',
    `| the page idle for 3 s (baseline) | ${summary(idle)} | |`,
    `| a 2 s move played (baseline) | ${summary(moving)} | ${movingFrames} |`,
    `| typing "HELLO 42" key by key (planned in the worker) | ${summary(typing)} | |`,
    `| importing a 9000-point SVG (150 polylines: ${strokes} strokes, ${setpoints} setpoints, ready in ${planS.toFixed(1)} s) | ${summary(importing)} | |`,
    `| writing it for 8 s, then abort | ${summary(writing)} | ${writingFrames} |`,
  ].join('\n');
  console.log('\n' + table + '\n');
  await info.attach('long-tasks.md', { body: table, contentType: 'text/markdown' });
  if (strict) expect([...typing, ...importing, ...writing]).toEqual([]);
});
