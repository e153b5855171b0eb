/**
 * The top view when writing, as a projected class sees it: the writing's draft is drawn only while
 * it is edited or written, a writing job zooms the view to the writing area (with "Whole reach"
 * back), and the last move's trace is not drawn under the ink. Checks read pixels and the view's
 * cm -> px mapping; nothing waits on time.
 */
import { expect, test, type Page } from '@playwright/test';
import { canvasStats, keepScreenshot, openApp, state } from './fixtures/app';

/** px per cm of the top view now. */
function scale(page: Page): Promise<number> {
  return page.evaluate(() => window.__arm3r!.toScreen(1, 0).px - window.__arm3r!.toScreen(0, 0).px);
}

/** Pixels of the top view's canvas in the trace's orange (#ea580c). */
function orangePixels(page: Page): Promise<number> {
  return page.locator('#view2d-canvas').evaluate((c: HTMLCanvasElement) => {
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4)
      if (Math.abs(d[i]! - 234) < 20 && Math.abs(d[i + 1]! - 88) < 25 && Math.abs(d[i + 2]! - 12) < 25) n++;
    return n;
  });
}

test('the writing is drawn on the top view only while edited or written; writing zooms to it, without the trace', async ({
  page,
}, info) => {
  await openApp(page);
  // At load nothing is being written: the ink layer is empty.
  expect((await canvasStats(page, '#writing-ink')).drawnShare).toBe(0);
  await expect(page.locator('#view2d-whole')).toBeHidden();
  const whole = await scale(page);
  // Editing the text shows it.
  await page.locator('#writing-text').fill('1');
  await expect.poll(async () => (await canvasStats(page, '#writing-ink')).drawnShare).toBeGreaterThan(0);
  // Focus elsewhere: hidden again.
  await page.locator('#pose-x').focus();
  await expect.poll(async () => (await canvasStats(page, '#writing-ink')).drawnShare).toBe(0);
  // A move first, so there is a last-move trace to hide.
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).job?.phase, { timeout: 30_000 }).toBe('done');
  await expect.poll(() => orangePixels(page)).toBeGreaterThan(20);
  // Writing: zoomed to the area (the "Whole reach" button shows), the trace not drawn.
  await page.locator('#writing-write').click();
  await expect.poll(async () => (await state(page)).job?.kind).toBe('writing');
  await expect(page.locator('#view2d-whole')).toBeVisible();
  expect(await scale(page)).toBeGreaterThan(whole * 2.5);
  await expect(page.locator('#writing-left')).toHaveText(/Written in/, { timeout: 60_000 });
  expect((await canvasStats(page, '#writing-ink')).drawnShare).toBeGreaterThan(0);
  expect(await orangePixels(page)).toBe(0);
  await keepScreenshot(page, '.view-top', 'topview-written.png', info);
  // Back to the whole reach.
  await page.locator('#view2d-whole').click();
  await expect(page.locator('#view2d-whole')).toBeHidden();
  expect(await scale(page)).toBeCloseTo(whole, 6);
});
