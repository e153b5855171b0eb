/**
 * Speed (issue 10 section 2, issue 9 section 1): the plan's servo check is shown where the
 * duration is typed. A move the servos cannot follow is refused next to the field, which is marked
 * invalid; "Stretch to fit" applies the shortest duration that fits; the field is disabled under
 * "as fast as the servos allow"; share links with a duration outside one sample period to 300 s
 * are answered with the range, never planned.
 */
import { expect, test, type Page } from '@playwright/test';
import { keepScreenshot, openApp, setPose, state } from './fixtures/app';

const duration = (page: Page) => page.locator('#traj-duration');
const durationMsg = (page: Page) => page.locator('#traj-duration-msg');
// The trajectory panel's (the pose panel offers the same next to Go: e2e/go-explains.spec.ts).
const stretch = (page: Page) =>
  page.locator('#panel-trajectory').getByRole('button', { name: 'Stretch to fit' });

async function planWith(page: Page, profile: string, space: string, seconds: string): Promise<void> {
  await page.getByRole('radio', { name: profile, exact: true }).check();
  await page.getByRole('radio', { name: space, exact: true }).check();
  await page.getByRole('radio', { name: 'Duration', exact: true }).check();
  await duration(page).fill(seconds);
  await setPose(page, 12, 10, 90);
  await page.locator('#traj-plan').click();
}

test('a 0.2 s quintic is refused at the duration; Stretch to fit makes it one the servos can follow', async ({
  page,
}, info) => {
  const { problems } = await openApp(page);
  await planWith(page, 'Quintic', 'Joint', '0.2');
  await expect(durationMsg(page)).toHaveText(
    '0.2 s is too fast for θ3: it needs 14015 °/s², the servo does 1719 °/s²; 0.58 s is the shortest.',
  );
  await expect(duration(page)).toHaveAttribute('aria-invalid', 'true');
  await expect(duration(page)).toHaveAttribute('aria-describedby', 'traj-duration-msg');
  await expect(durationMsg(page)).toHaveClass(/msg-bad/);
  // Said once: next to the field, not again in the panel's message line.
  await expect(page.locator('#traj-msg')).toHaveText('');
  expect((await state(page)).plan).toBeNull();
  await keepScreenshot(page, '#panel-trajectory', 'too-fast.png', info);

  await stretch(page).click();
  await expect(duration(page)).toHaveValue('0.58');
  await expect(duration(page)).toHaveAttribute('aria-invalid', 'false');
  await expect(durationMsg(page)).toHaveText(
    /^The servos can follow it: θ3 uses \d+% of its acceleration\.$/,
  );
  await expect(stretch(page)).toBeHidden();
  await expect.poll(async () => (await state(page)).plan?.duration).toBe(0.58);
  await keepScreenshot(page, '#panel-trajectory', 'stretched.png', info);
  expect(problems()).toEqual([]);
});

test('the LSPB Cartesian line of 2 s from home: refused with why (θ2 leaves full stretch), then stretched', async ({
  page,
}) => {
  await openApp(page);
  await planWith(page, 'LSPB', 'Cartesian line', '2');
  await expect(durationMsg(page)).toHaveText(/^2 s is too fast for θ2: .*; [\d.]+ s is the shortest\.$/);
  await expect(duration(page)).toHaveAttribute('aria-invalid', 'true');
  await stretch(page).click();
  await expect.poll(async () => (await state(page)).plan?.space).toBe('cartesian');
  await expect(duration(page)).toHaveAttribute('aria-invalid', 'false');
  const s = await state(page);
  expect(s.plan!.duration).toBeGreaterThan(2);
  expect(Number(await duration(page).inputValue())).toBe(s.plan!.duration);
});

test('as fast as the servos allow: the duration field is disabled and the check says what sets the time', async ({
  page,
}) => {
  await openApp(page);
  await setPose(page, 12, 10, 90);
  await page.getByRole('radio', { name: 'As fast as the servos allow' }).check();
  await expect(duration(page)).toBeDisabled();
  await expect(durationMsg(page)).toHaveText(
    /^As fast as the servos allow: [\d.]+ s, set by θ\d's (speed|acceleration)\.$/,
  );
  await page.getByRole('radio', { name: 'Duration', exact: true }).check();
  await expect(duration(page)).toBeEnabled();
});

test('a duration typed outside one sample period to 300 s is refused with the range', async ({ page }) => {
  await openApp(page);
  await page.getByRole('radio', { name: 'Duration', exact: true }).check();
  await duration(page).fill('0.001');
  await expect(durationMsg(page)).toHaveText(
    'duration = 0.001 s is out of range: allowed from 0.02 to 300 s.',
  );
  await expect(duration(page)).toHaveAttribute('aria-invalid', 'true');
  await duration(page).fill('3600');
  await expect(durationMsg(page)).toHaveText(/allowed from 0.02 to 300 s\.$/);
});

for (const [link, T] of [
  ['#v=1&to=12,10,90&profile=quintic&T=0.001', '0.001'],
  ['#v=1&to=12,10,90&profile=lspb&T=1e-300', '1e-300'],
  ['#v=1&to=12,10,90&profile=cubic&T=1e-300', '1e-300'],
  ['#v=1&to=12,10,90&T=3600&space=cartesian', '3600'],
] as const) {
  test(`the share link ${link} is answered with the range, not an ok plan`, async ({ page }) => {
    await page.goto('/' + link);
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
    const errors = page.locator('#settings-errors');
    await expect(errors).toContainText('The share link was refused; nothing was loaded from it:');
    await expect(errors).toContainText(`"T" must be a duration at least 0.02 and at most 300 s; got ${T}`);
    // Nothing of the link was planned: the page keeps its own duration.
    const s = await state(page);
    expect(s.plan === null || s.plan.duration === 2).toBe(true);
    expect(s.plan?.samples ?? 0).toBeLessThan(1000);
  });
}

for (const [w, h] of [
  [1280, 720],
  [1024, 768],
  [768, 1024],
  [390, 844],
] as const) {
  test(`at ${w}x${h} the refusal and Stretch to fit sit by the duration, inside the panel`, async ({
    page,
  }, info) => {
    await page.setViewportSize({ width: w, height: h });
    await openApp(page);
    await planWith(page, 'Quintic', 'Joint', '0.2');
    await expect(durationMsg(page)).toContainText('0.2 s is too fast for θ3');
    // Scrolled to the bottom of the screen, below any pinned view, as a student scrolls to it.
    await durationMsg(page).evaluate((el) => el.scrollIntoView({ block: 'end' }));
    const panel = (await page.locator('#panel-trajectory').boundingBox())!;
    for (const el of [duration(page), durationMsg(page), stretch(page)]) {
      await expect(el).toBeVisible();
      const b = (await el.boundingBox())!;
      expect(b.x).toBeGreaterThanOrEqual(panel.x - 1);
      expect(b.x + b.width).toBeLessThanOrEqual(panel.x + panel.width + 1);
    }
    // The message is right below the field (nothing else between them).
    const field = (await duration(page).boundingBox())!;
    const msg = (await durationMsg(page).boundingBox())!;
    expect(msg.y - (field.y + field.height)).toBeLessThan(40);
    // Nothing covers the message or the button (the pinned arm views on a tablet or phone).
    for (const el of [durationMsg(page), stretch(page)]) {
      const uncovered = await el.evaluate((e) => {
        const r = e.getBoundingClientRect();
        const hit = document.elementFromPoint(r.x + r.width / 2, r.y + r.height / 2);
        return hit !== null && (hit === e || e.contains(hit));
      });
      expect(uncovered).toBe(true);
    }
    const path = info.outputPath(`speed-${w}x${h}.png`);
    await page.screenshot({ path });
    await info.attach(`speed-${w}x${h}.png`, { path, contentType: 'image/png' });
  });
}
