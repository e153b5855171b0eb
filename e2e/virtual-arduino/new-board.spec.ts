/**
 * Issue 11's Done-when, in the Virtual Arduino: a Mega with only its bootloader (no Arm3R
 * firmware) goes from plugged in to drawing "42" with only the page. Connecting finds no banner
 * and the page offers Install; Install flashes the firmware through the real bootloader and
 * connects; the Writing panel writes "42"; the ink is on the view, along the strokes.
 *
 * Slow: the flash and the writing run on the board's real time (slower on a busy machine). Only
 * what happened is asserted, never how long it took.
 */
import { expect, test } from '@playwright/test';
import { canvasStats, keepScreenshot, openApp, state } from '../fixtures/app';

// window.__arm3rWriting (the writing test hook) is typed in e2e/writing.spec.ts.

/** The largest distance (cm) of the points from the nearest segment of the strokes. */
function worstDistance(points: number[][], strokes: number[][][]): number {
  let worst = 0;
  for (const [px, py] of points) {
    let d = Infinity;
    for (const s of strokes) {
      for (let i = 0; i < s.length; i++) {
        const [ax, ay] = s[Math.max(0, i - 1)] as [number, number];
        const [bx, by] = s[i] as [number, number];
        const len2 = (bx - ax) ** 2 + (by - ay) ** 2;
        const t =
          len2 > 0 ? Math.max(0, Math.min(1, ((px! - ax) * (bx - ax) + (py! - ay) * (by - ay)) / len2)) : 0;
        d = Math.min(d, Math.hypot(px! - (ax + t * (bx - ax)), py! - (ay + t * (by - ay))));
      }
    }
    worst = Math.max(worst, d);
  }
  return worst;
}

test('a board with only its bootloader: Install from the page, connect, write "42", ink on the view', async ({
  page,
}, testInfo) => {
  test.slow();
  test.setTimeout(900_000);
  const { problems } = await openApp(page);
  // A new board: only its bootloader (as a Mega comes from the shop), plugged in.
  await page.locator('#va-erase').click();
  await page.locator('#link-select').selectOption('virtual-arduino');
  // No banner came: the page says so and offers Install.
  await expect(page.locator('#serial-fw-msg')).toContainText(
    'If it is an Arduino Mega 2560, Install Arm3R firmware puts the firmware on it',
    { timeout: 120_000 },
  );
  await expect(page.locator('#serial-fw-msg')).toHaveAttribute('data-handshake', 'none');
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  await expect(page.locator('#errors')).toContainText('did not announce itself');

  await page.locator('#va-install').click();
  await expect(page.locator('#va-flash-msg')).toHaveText(
    /^Installed Arm3R firmware: [\d,]+ bytes written and checked/,
    {
      timeout: 300_000,
    },
  );
  console.log(`new board: ${await page.locator('#va-flash-msg').textContent()}`);
  // The page connected to what it installed: its banner, the same version as the page's.
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)', { timeout: 120_000 });
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
  await expect(page.locator('#serial-fw-msg')).toBeHidden();
  // The error that said to install the firmware is gone with the install.
  await expect(page.locator('#errors')).not.toContainText('did not announce itself');

  await page.locator('#writing-text').fill('42');
  await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time/);
  const strokes = await page.evaluate(() => window.__arm3rWriting!.strokes());
  expect(strokes.length).toBeGreaterThanOrEqual(2);
  const plan = (await page.evaluate(() => window.__arm3rWriting!.plan()))!;
  await page.locator('#writing-write').click();
  await expect(page.locator('#writing-left')).toHaveText(/Written in/, { timeout: 600_000 });
  expect((await state(page)).job).toMatchObject({ kind: 'writing', phase: 'done', done: plan.setpoints });
  // The ink is what the board executed, along the strokes of "42", and it is drawn on the view.
  const ink = await page.evaluate(() => window.__arm3rWriting!.ink());
  expect(ink.length).toBeGreaterThanOrEqual(strokes.length);
  expect(worstDistance(ink.flat(), strokes)).toBeLessThanOrEqual(0.05);
  expect((await canvasStats(page, '#writing-ink')).drawnShare).toBeGreaterThan(0);
  await keepScreenshot(page, 'body', 'new-board-42.png', testInfo);
  expect(problems()).toEqual([]);
});
