/**
 * What a student is told, and where: the elbow menu offers only what the arm can do and honours
 * or refuses a choice with why; a custom arm's bad field is named as the page names it, under the
 * field, marked invalid; a paper figure that switches the arm says so and offers the way back; the
 * arm a pose is solved for is named after a reload; an E-stop is said once. Checks are on content.
 */
import { expect, test, type Page } from '@playwright/test';
import { openApp, setPose, state, waitIdle } from './fixtures/app';

async function openSettings(page: Page): Promise<void> {
  const panel = page.locator('#panel-settings');
  if ((await panel.getAttribute('open')) === null) await panel.locator('summary').click();
}

test('the elbow menu: elbow down is not offered on the paper arm, and a forced choice is refused with why', async ({
  page,
}) => {
  await openApp(page);
  await expect(page.locator('#pose-elbow option[value="down"]')).toBeDisabled();
  await expect(page.locator('#pose-elbow option[value="up"]')).toBeEnabled();
  await expect(page.locator('#pose-elbow-note')).toHaveText(
    "Elbow down needs θ2 > 0°; this arm's θ2 is in [-120, 0]°, so it goes elbow up.",
  );
  await setPose(page, 12, 10, 90);
  await expect(page.locator('#pose-msg')).toHaveText('Reachable.');
  // The message follows the choice.
  await page.locator('#pose-elbow').selectOption('up');
  await expect(page.locator('#pose-msg')).toHaveText('Reachable elbow up, as chosen.');
  // A share link or saved settings can still carry 'down': refused, the menu marked, nothing moves.
  await page.locator('#pose-elbow').evaluate((el: HTMLSelectElement) => {
    el.value = 'down';
    el.dispatchEvent(new Event('change'));
  });
  await expect(page.locator('#pose-msg')).toHaveText(
    "Cannot go there elbow down: this arm's θ2 range has no elbow-down pose; choose “nearest to now” or elbow up.",
  );
  await expect(page.locator('#pose-elbow')).toHaveAttribute('aria-invalid', 'true');
  await page.locator('#pose-go').click();
  await expect(page.locator('#traj-info')).toHaveText('No move planned.');
  const s = await state(page);
  expect(s.qDeg).toEqual([0, 0, 0]);
  expect(s.playback.state).toBe('idle');
});

test('an arm with θ2 either side of 0: both elbows offered; a chosen elbow is honoured, or refused naming the joint', async ({
  page,
}) => {
  await openApp(page);
  await openSettings(page);
  await page.locator('#settings-arm').selectOption('custom');
  await page.locator('#custom-name').fill('Both elbows');
  await page.locator('#custom-max2').fill('120');
  await page.locator('#custom-apply').click();
  await expect(page.locator('#settings-status')).toHaveText('Arm: Both elbows.');
  await expect(page.locator('#pose-elbow option[value="down"]')).toBeEnabled();
  await expect(page.locator('#pose-elbow-note')).toHaveText('');
  await page.locator('#pose-elbow').selectOption('down');
  // (12, 10, 90°) elbow down needs θ1 = -3.7°: refused, not moved on elbow up.
  await setPose(page, 12, 10, 90);
  await expect(page.locator('#pose-msg')).toHaveText(
    'Cannot go there: elbow down would need θ1 = -3.7° (min 0°).',
  );
  await expect(page.locator('#pose-elbow')).toHaveAttribute('aria-invalid', 'true');
  // (5, 15, 150°) has both branches within the limits: the chosen one is the one driven to.
  await setPose(page, 5, 15, 150);
  await expect(page.locator('#pose-msg')).toHaveText('Reachable elbow down, as chosen.');
  await expect(page.locator('#pose-ik')).toHaveText('IK: θ = (30.0, 79.3, 40.8)° · elbow down');
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).playback.state).not.toBe('idle');
  const s = await waitIdle(page);
  expect(s.qDeg.map((v) => Math.round(v))).toEqual([30, 79, 41]);
});

test('a custom arm’s bad field: named as the page names it, under the field, the field marked invalid', async ({
  page,
}) => {
  await openApp(page);
  await openSettings(page);
  await page.locator('#settings-arm').selectOption('custom');
  await page.locator('#custom-a1').fill('0');
  await page.locator('#custom-max3').fill('-10');
  await page.locator('#custom-apply').click();
  await expect(page.locator('#custom-a1')).toHaveAttribute('aria-invalid', 'true');
  await expect(page.locator('#custom-a1')).toHaveAttribute('aria-describedby', 'custom-a1-msg');
  await expect(page.locator('#custom-a1-msg')).toHaveText(
    'a1 = 0 cm is out of range: allowed more than 0 and at most 200 cm.',
  );
  await expect(page.locator('#custom-max3-msg')).toHaveText('θ3 max must be more than its min (0°).');
  await expect(page.locator('#custom-a2')).toHaveAttribute('aria-invalid', 'false');
  await expect(page.locator('#settings-errors')).not.toContainText('linksCm');
  expect((await state(page)).arm).toBe('Paper (Table 1)');
  // Corrected, the mark goes.
  await page.locator('#custom-a1').fill('10');
  await expect(page.locator('#custom-a1')).toHaveAttribute('aria-invalid', 'false');
  await expect(page.locator('#custom-a1-msg')).toHaveText('');
});

test('a paper figure that switches the arm says so, offers the way back, and the page names the arm after a reload', async ({
  page,
}) => {
  await openApp(page);
  await expect(page.locator('#pose-arm')).toHaveText('Arm: Paper (Table 1), a = (10.5, 9.8, 1) cm.');
  await page.locator('#panel-examples > summary').click();
  await page.locator('#example-fig13').click();
  await expect(page.locator('#example-view')).toHaveAttribute('data-state', 'done', { timeout: 30_000 });
  await expect(page.locator('#example-arm-note')).toContainText(
    'This figure uses the arm “Paper, 10 cm pen holder”: a3 = 10 cm (was 1), θ2 in [-165, 0]° (was [-120, 0]°).',
  );
  await expect(page.locator('#example-arm-note')).toContainText('keeps it in this browser');
  // Saving is debounced (and flushed when the page goes): wait until it is written, however late
  // a busy machine runs the timer.
  await expect
    .poll(() => page.evaluate(() => localStorage.getItem('arm3r.settings.v1') ?? ''))
    .toContain('paper-pen-holder');
  // After a reload the pose panel says which arm (12, 10, 90°) is solved for, and that it is not the default.
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  await expect(page.locator('#pose-arm')).toContainText(
    'Arm: Paper, 10 cm pen holder, a = (10.5, 9.8, 10) cm',
  );
  await expect(page.locator('#pose-arm')).toContainText('not the default “Paper (Table 1)”');
  // The way back, from the figure's view.
  await page.locator('#panel-examples > summary').click();
  await page.locator('#example-fig14').click();
  await expect(page.locator('#example-view')).toHaveAttribute('data-state', 'done', { timeout: 30_000 });
  await expect(page.locator('#example-arm-note')).toHaveCount(0); // already on its arm: nothing to say
  await page.locator('#example-fig10').click();
  await expect(page.locator('#example-view')).toHaveAttribute('data-state', 'done', { timeout: 30_000 });
  await page.locator('#example-arm-back').click();
  await expect(page.locator('#example-arm-note')).toHaveText('Back to “Paper, 10 cm pen holder”.');
  expect((await state(page)).arm).toBe('Paper, 10 cm pen holder');
});

test('Figs 6-7 draw where they can be seen: the plots are scrolled into view', async ({ page }) => {
  await openApp(page);
  await page.locator('#panel-examples > summary').click();
  for (const id of ['fig6', 'fig7']) {
    await page.locator(`#example-${id}`).click();
    await expect(page.locator('#example-view')).toHaveAttribute('data-state', 'done', { timeout: 30_000 });
    await expect(page.locator('#example-profile figure').first()).toBeInViewport();
  }
});

test('an E-stop is said once: in the alert bar, not again in the header', async ({ page }) => {
  await openApp(page);
  await page.keyboard.press('Escape');
  await expect(page.locator('#link-state')).toHaveText('stopped');
  await expect(page.locator('#errors')).toContainText('E-STOP: the arm holds still');
  await expect(page.locator('#link-msg')).toHaveText('');
  await expect(page.locator('#link-clear')).toBeVisible();
  // One row: the header does not grow.
  const header = (await page.locator('.topbar').boundingBox())!;
  expect(header.height).toBeLessThanOrEqual(52);
});

test('the Virtual Arduino: its start pose explained, its LCD’s fields explained, no “0.00×” before its speed is measured', async ({
  page,
}) => {
  await openApp(page);
  await page.locator('#link-select').selectOption('virtual-arduino');
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 30_000 });
  await expect(page.locator('#va-start')).toHaveText(
    'The board started its servos centred, at θ = (90, -90, 90)°, so the arm is drawn there, not at the page’s home (0, 0, 0)°: the page shows where the board says the arm is. Home moves it there.',
  );
  await expect(page.locator('#va-lcd-key')).toBeVisible();
  await expect(page.locator('#va-lcd-key')).toContainText('Q = free places in its move queue');
  await expect(page.locator('#va-figures')).not.toContainText('0.00×');
});

test('the Trajectory panel: the boundary conditions folded by default; a line says what Play does', async ({
  page,
}) => {
  await openApp(page);
  await expect(page.locator('#traj-advanced')).not.toHaveAttribute('open');
  await expect(page.locator('#traj-qd0-1')).toBeHidden();
  await expect(page.locator('#traj-play-note')).toHaveText(
    'Plan only draws the move. Play drives the arm along it: Simulated arm (no hardware).',
  );
  await page.locator('#traj-advanced > summary').click();
  await expect(page.locator('#traj-qd0-1')).toBeVisible();
});
