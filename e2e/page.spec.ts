/**
 * The page: pose entry, joint sliders, the top view's click-to-target, the simulated arm, both
 * views drawn (screenshots kept in test-results/), accessibility basics, CSP and no third-party
 * requests.
 */
import { expect, test } from '@playwright/test';
import {
  canvasStats,
  freezeTime,
  installClock,
  keepScreenshot,
  openApp,
  playToEnd,
  runTime,
  setPose,
  state,
  waitIdle,
} from './fixtures/app';

test('the paper goal (12, 10, 90 deg): the arm moves there and the joint read-outs match IK', async ({
  page,
}) => {
  await installClock(page);
  const { problems } = await openApp(page);
  expect((await state(page)).link).toBe('idle');
  await expect(page.locator('#link-state')).toHaveText('idle');
  await setPose(page, 12, 10, 90);
  await expect(page.locator('#pose-msg')).toHaveText('Reachable.');
  const before = await state(page);
  expect(before.targetQDeg).not.toBeNull();
  const ik = before.targetQDeg!;
  // The paper's elbow-up branch for a = (10.5, 9.8, 1): (77.5, -84.8, 97.3) deg (field notes).
  expect(ik.map((v) => +v.toFixed(1))).toEqual([77.5, -84.8, 97.3]);
  // The move plays on frozen page time (fixtures/app.ts), so its trace does not depend on how
  // busy the machine is: the simulated arm reports every 10 ms of page time.
  const s = await playToEnd(page, '#pose-go');
  s.qDeg.forEach((v, j) => expect(Math.abs(v - ik[j]!)).toBeLessThan(0.05));
  for (let j = 0; j < 3; j++) {
    await expect(page.locator(`#joint-${j + 1}`)).toHaveValue(ik[j]!.toFixed(1));
  }
  await expect(page.locator('#pen-readout')).toHaveText('Pen: x = 12.00 cm, y = 10.00 cm, φ = 90.0°');
  expect(s.trace.length).toBeGreaterThan(50);
  expect(Math.hypot(s.trace.at(-1)!.x - 12, s.trace.at(-1)!.y - 10)).toBeLessThan(0.01);
  expect(problems()).toEqual([]);
});

test('an unreachable pose says why next to the fields and nothing moves', async ({ page }) => {
  await installClock(page);
  await openApp(page);
  await setPose(page, 30, 0, 0);
  await expect(page.locator('#pose-msg')).toHaveText(
    /Cannot go there: beyond reach: r = [\d.]+ cm > [\d.]+ cm/,
  );
  // Nothing moves for 400 ms of page time (every timer and frame in it run, however busy).
  await freezeTime(page);
  await page.locator('#pose-go').click();
  await runTime(page, 400);
  let s = await state(page);
  expect(s.qDeg).toEqual([0, 0, 0]);
  expect(s.playback.state).toBe('idle');
  expect(s.link).toBe('idle');
  // Reachable but outside the joint limits: names the joint and by how much.
  await setPose(page, 5, -5, -60);
  await expect(page.locator('#pose-msg')).toHaveText(/θ2 = -145.2° \(min -120°\)/);
  await page.locator('#pose-x').press('Enter');
  await runTime(page, 300);
  s = await state(page);
  expect(s.qDeg).toEqual([0, 0, 0]);
  await page.clock.resume();
  // A field that is not a number.
  await page.locator('#pose-y').fill('');
  await expect(page.locator('#pose-msg')).toHaveText('y is empty: enter a position in cm.');
  await expect(page.locator('#pose-y')).toHaveAttribute('aria-invalid', 'true');
});

test('a joint slider moves the pen read-out and the arm follows', async ({ page }) => {
  await openApp(page);
  await expect(page.locator('#pen-readout')).toHaveText('Pen: x = 21.30 cm, y = 0.00 cm, φ = 0.0°');
  const slider = page.locator('#joint-1-slider');
  await slider.focus();
  await page.keyboard.press('End'); // theta1 to its max, 180 deg
  await expect(page.locator('#pen-readout')).toHaveText('Pen: x = -21.30 cm, y = 0.00 cm, φ = 180.0°');
  await expect(page.locator('#joint-1')).toHaveValue('180.0');
  const s = await waitIdle(page);
  expect(s.qDeg[0]).toBeCloseTo(180, 3);
  // The number box accepts a value within the limits and refuses one outside.
  await page.locator('#joint-3').fill('200');
  await page.locator('#joint-3').press('Tab');
  await expect(page.locator('#joints-msg')).toHaveText(
    'θ3 = 200 deg is out of range: allowed from 0 to 150 deg.',
  );
  await page.locator('#joints-home').click();
  const h = await waitIdle(page);
  expect(h.qDeg.map((v) => Math.abs(v) < 1e-6)).toEqual([true, true, true]);
});

test('clicking and dragging in the top view sets the target and solves IK live', async ({ page }) => {
  await openApp(page);
  const canvas = page.locator('#view2d-canvas');
  const box = (await canvas.boundingBox())!;
  const at = (x: number, y: number) => page.evaluate(([x, y]) => window.__arm3r!.toScreen(x!, y!), [x, y]);
  const a = await at(8, 12);
  const b = await at(14, 6);
  await page.mouse.move(box.x + a.px, box.y + a.py);
  await page.mouse.down();
  await expect.poll(async () => Math.round((await state(page)).target.x)).toBe(8);
  for (let i = 1; i <= 8; i++) {
    await page.mouse.move(box.x + a.px + ((b.px - a.px) * i) / 8, box.y + a.py + ((b.py - a.py) * i) / 8);
  }
  await page.mouse.up();
  await expect.poll(async () => Math.round((await state(page)).target.x)).toBe(14);
  const s = await state(page);
  expect(Math.abs(s.target.y - 6)).toBeLessThan(0.3);
  expect(s.plan).not.toBeNull(); // the preview re-planned
  await expect(page.locator('#pose-x')).toHaveValue(s.target.x.toFixed(2));
  expect(s.qDeg).toEqual([0, 0, 0]); // dragging previews, it does not move the arm
  // Keyboard: arrows nudge the target, Enter goes there.
  await canvas.focus();
  await page.keyboard.press('ArrowUp');
  await expect.poll(async () => (await state(page)).target.y).toBeCloseTo(s.target.y + 0.5, 5);
  await page.keyboard.press('Enter');
  const done = await waitIdle(page);
  expect(done.qDeg).not.toEqual([0, 0, 0]);
});

for (const [w, h] of [
  [1280, 720],
  [1024, 768],
] as const) {
  test(`both views are drawn and fit at ${w}x${h} (screenshots kept)`, async ({ page }, info) => {
    await page.setViewportSize({ width: w, height: h });
    await openApp(page);
    await setPose(page, 12, 10, 90);
    await page.locator('#pose-go').click();
    await waitIdle(page);
    // Both views fully inside the window, side by side, not tiny.
    for (const sel of ['#view3d', '#view2d', '#plots']) {
      const r = (await page.locator(sel).boundingBox())!;
      expect(r.x).toBeGreaterThanOrEqual(0);
      expect(r.x + r.width).toBeLessThanOrEqual(w + 0.5);
      expect(r.y + r.height).toBeLessThanOrEqual(h + 0.5);
      expect(r.width).toBeGreaterThan(300);
      expect(r.height).toBeGreaterThan(sel === '#plots' ? 150 : 250);
    }
    for (const sel of ['#view3d-canvas', '#view2d-canvas']) {
      const st = await canvasStats(page, sel);
      expect(st.width).toBeGreaterThan(300);
      expect(st.drawnShare, `${sel} has drawn content`).toBeGreaterThan(0.05);
      expect(st.colours, `${sel} has more than a few colours`).toBeGreaterThan(20);
    }
    await keepScreenshot(page, '#view3d', `view3d-${w}x${h}.png`, info);
    await keepScreenshot(page, '#view2d', `view2d-${w}x${h}.png`, info);
    await keepScreenshot(page, 'body', `page-${w}x${h}.png`, info);
  });
}

test('every control has a visible label or name, and the page works from the keyboard', async ({ page }) => {
  const { problems } = await openApp(page);
  const unnamed = await page.locator('input, select, button, canvas[tabindex]').evaluateAll((els) =>
    els
      .filter((e) => {
        const el = e as HTMLInputElement;
        const named =
          (el.labels && el.labels.length > 0) ||
          el.getAttribute('aria-label') ||
          (el.tagName === 'BUTTON' && el.textContent!.trim());
        return !named && !el.closest('[hidden]');
      })
      .map((e) => e.outerHTML.slice(0, 80)),
  );
  expect(unnamed).toEqual([]);
  // Tab from the start reaches the pose fields and Go works with Enter.
  await page.locator('#pose-x').focus();
  await page.keyboard.press('Tab');
  await expect(page.locator('#pose-y')).toBeFocused();
  await page.locator('#pose-go').focus();
  await page.keyboard.press('Enter');
  await expect.poll(async () => (await state(page)).playback.state).not.toBe('idle');
  await waitIdle(page);
  // E-stop by keyboard (Escape) latches; clearing it lets the arm move again.
  await page.locator('#joint-2-slider').focus();
  await page.keyboard.press('Home');
  await page.keyboard.press('Escape');
  await expect(page.locator('#link-state')).toHaveText('stopped');
  await expect(page.locator('#link-clear')).toBeVisible();
  await page.locator('#link-clear').click();
  await expect(page.locator('#link-state')).toHaveText(/idle|moving/);
  expect(problems()).toEqual([]);
});

test('without Web Serial the page says why in place of the serial link', async ({ page }) => {
  await page.addInitScript(() => {
    // A browser without the API (Firefox, Safari).
    delete (Navigator.prototype as unknown as { serial?: unknown }).serial;
  });
  await openApp(page);
  await expect(page.locator('#link-note')).toContainText('no Web Serial');
  // Which browsers have it, a tablet's among them, and never "only on a desktop" (issue 18, §2).
  await expect(page.locator('#link-note')).toContainText('Chrome on Android tablets and phones');
  await expect(page.locator('#link-note')).toContainText('the Virtual Arduino work in every browser');
  await expect(page.locator('#link-note')).not.toContainText(/desktop/i);
  await expect(page.locator('#link-state')).toHaveText('idle');
});
