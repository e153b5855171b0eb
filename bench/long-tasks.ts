/**
 * The page's long tasks, for the benches that measure what blocks its main thread
 * (bench/plan-draw.ts, bench/program-bounds.ts): a PerformanceObserver of 'longtask' entries
 * (every task over 50 ms), installed before the page's own scripts run, and read (and cleared)
 * stage by stage.
 */
import type { Page } from '@playwright/test';

/** Records the page's long tasks from its first script on (call before page.goto). */
export async function observeLongTasks(page: Page): Promise<void> {
  await page.addInitScript(() => {
    const w = window as unknown as { __long: number[] };
    w.__long = [];
    new PerformanceObserver((l) => l.getEntries().forEach((e) => w.__long.push(e.duration))).observe({
      type: 'longtask',
      buffered: true,
    });
  });
}

/** The durations (ms) of the long tasks since the last call, and forgets them. */
export async function takeLongTasks(page: Page): Promise<number[]> {
  return page.evaluate(() => {
    const w = window as unknown as { __long: number[] };
    const out = w.__long;
    w.__long = [];
    return out;
  });
}

/** The longest of some long tasks, for a table: "114 ms", or `none` when there were none. */
export const longest = (tasks: readonly number[], none = 'none'): string =>
  tasks.length ? `${Math.max(...tasks).toFixed(0)} ms` : none;
