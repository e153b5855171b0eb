/**
 * Go always explains (issue 16, section 3): a move the servos cannot follow says why next to Go
 * and offers Stretch to fit there, at a laptop's size and on a tablet by touch; the cruise speed's
 * range is never shown in the other space's unit; "12,5" is 12.5 in an English-locale browser; a
 * percent-encoded share link is read and a mangled one is refused with why; the 3D view's Reset
 * view brings back the start view; a pulled Virtual Arduino cable is said once, with what to do.
 */
import { expect, test, type Locator, type Page } from '@playwright/test';
import { canvasPixels, openApp, settledPixels, state, waitIdle } from './fixtures/app';
import { connectVirtual } from './virtual-arduino/va';

/** Press a control as the device would: a tap on a touch screen, a click elsewhere. */
async function press(l: Locator, touch: boolean): Promise<void> {
  await (touch ? l.tap() : l.click());
}

/** Choose a segmented option (Profile, Space) by its value. */
async function choose(page: Page, name: string, value: string, touch: boolean): Promise<void> {
  await press(page.locator(`label:has(input[name="${name}"][value="${value}"])`), touch);
}

const CASES = [
  {
    what: 'a typed 0.2 s',
    set: async (page: Page) => page.locator('#traj-duration').fill('0.2'),
    why: /^Reachable, but Go cannot move there: 0\.2 s is too fast for θ\d: .*; ([\d.]+) s is the shortest\. Stretch to fit sets the Trajectory panel’s Duration to \1 s\.$/,
  },
  {
    what: 'LSPB on a Cartesian line from home at the default 2 s',
    set: async (page: Page, touch: boolean) => {
      await choose(page, 'traj-profile', 'lspb', touch);
      await choose(page, 'traj-space', 'cartesian', touch);
    },
    why: /^Reachable, but Go cannot move there: 2 s is too fast for θ\d: .*; ([\d.]+) s is the shortest\. Stretch to fit sets the Trajectory panel’s Duration to \1 s\.$/,
  },
] as const;

const DEVICES = [
  { name: '1280x720', viewport: { width: 1280, height: 720 }, touch: false },
  // A classroom projector's native size, in projector mode (large type, folded panels).
  { name: '1024x768 projector', viewport: { width: 1024, height: 768 }, touch: false, projector: true },
  { name: '768x1024 touch', viewport: { width: 768, height: 1024 }, touch: true },
  { name: '390x844 touch', viewport: { width: 390, height: 844 }, touch: true },
] as const;

for (const d of DEVICES) {
  test.describe(`at ${d.name}`, () => {
    test.use({ viewport: d.viewport, hasTouch: d.touch, isMobile: d.touch });

    for (const c of CASES) {
      test(`Go with ${c.what} says why next to Go, and Stretch to fit there makes it go`, async ({
        page,
      }) => {
        if ('projector' in d)
          await page.addInitScript(() => localStorage.setItem('arm3r.display.projector', '1'));
        const { problems } = await openApp(page);
        if ('projector' in d) {
          await expect(page.locator('html')).toHaveClass(/\bprojector\b/);
          // Projector mode folds the Trajectory panel: the teacher opens it to set the move.
          await page.locator('details:has(#traj-duration) > summary').click();
        }
        const before = await state(page);
        await c.set(page, d.touch);
        const go = page.locator('#pose-go');
        const msg = page.locator('#pose-msg');
        const stretch = page.locator('#pose-stretch');
        await press(go, d.touch);
        // The reason and the way out are on screen where Go was pressed, not at the field below.
        await expect(msg).toHaveText(c.why);
        await expect(msg).toHaveClass(/msg-bad/);
        await expect(go).toBeInViewport({ ratio: 1 });
        await expect(msg).toBeInViewport({ ratio: 1 });
        await expect(stretch).toBeInViewport({ ratio: 1 });
        // Nothing moved.
        const refused = await state(page);
        expect(refused.qDeg).toEqual(before.qDeg);
        expect(refused.playback.state).toBe('idle');
        const shortest = (await msg.innerText()).match(c.why)![1]!;

        await press(stretch, d.touch);
        await expect(page.locator('#traj-duration')).toHaveValue(String(Number(shortest)));
        await expect(msg).toHaveText('Reachable.');
        await expect(stretch).toBeHidden();
        await press(go, d.touch);
        await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
        const done = await waitIdle(page, 30_000);
        done.qDeg.forEach((v, j) => expect(v).toBeCloseTo(before.targetQDeg![j]!, 0));
        expect(problems()).toEqual([]);
      });
    }
  });
}

test('after a refused Cartesian line, the cruise speed range is never in deg/s under a cm/s label', async ({
  page,
}) => {
  await openApp(page);
  await choose(page, 'traj-profile', 'lspb', false);
  await expect(page.locator('#traj-v-range')).toHaveText(/deg\/s for this move/);
  await choose(page, 'traj-space', 'cartesian', false);
  // From home at 2 s the line is refused (the start needs time).
  await expect(page.locator('#traj-duration-msg')).toHaveText(/too fast/);
  await expect(page.locator('label[for="traj-v"]')).toHaveText(/cm\/s along the line/);
  await expect(page.locator('#traj-v-range')).toHaveText('plan a move to see the allowed range (cm/s)');
  await expect(page.locator('#traj-v-range')).not.toContainText('deg/s');
  // Once it plans, the range is the line's, in cm/s.
  await page.locator('#traj-stretch').click();
  await expect(page.locator('#traj-v-range')).toHaveText(/^allowed [\d.]+ to [\d.]+ cm\/s for this move/);
});

test('"12,5" typed in an English-locale browser is 12.5; a comma and a point together are refused with why', async ({
  page,
}) => {
  await openApp(page);
  expect(await page.evaluate(() => navigator.language)).toMatch(/^en/);
  const x = page.locator('#pose-x');
  await x.fill('');
  await x.pressSequentially('12,5');
  await expect.poll(async () => (await state(page)).target.x).toBe(12.5);
  await expect(page.locator('#pose-msg')).toHaveText(/^Reachable/);
  // (Typed key by key it reads 1.234 on the way, as it should: one comma, no point.)
  await x.fill('1,234.5');
  await expect(page.locator('#pose-msg')).toHaveText(
    'x must be a position in cm, got “1,234.5”: write one decimal point or one decimal comma, no thousands separators (like 12.5 or 12,5).',
  );
  await expect(x).toHaveAttribute('aria-invalid', 'true');
  expect((await state(page)).target.x).toBe(12.5);
  // The duration field reads the same way (one helper for every number field).
  await page.locator('#traj-duration').fill('');
  await page.locator('#traj-duration').pressSequentially('2,5');
  await expect(page.locator('#traj-info')).toContainText('2.50 s');
  // The arrow keys still step a number field.
  await page.locator('#traj-duration').press('ArrowUp');
  await expect(page.locator('#traj-duration')).toHaveValue('2.6');
  await expect(page.locator('#traj-info')).toContainText('2.60 s');
});

test('a share link whose = and & a chat app percent-encoded is read; a mangled one is refused with why', async ({
  page,
}) => {
  await page.goto('/#v%3D1%26to%3D14%2C6%2C30%26T%3D3');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  await expect(page.locator('#settings-status')).toHaveText(
    'Loaded the arm and the move from the share link.',
  );
  const s = await state(page);
  [14, 6, 30].forEach((v, i) => expect([s.target.x, s.target.y, s.target.phiDeg][i]).toBeCloseTo(v, 9));

  for (const [fragment, why] of [
    ['#v%253D1%2526to%253D14%252C6%252C30', /escaped twice on its way here/],
    ['#v=1&amp;to=14,6,30', /'&' arrived as "&amp;"/],
    ['#v1&to', /is not a share link: it has no parameters/],
  ] as const) {
    await page.evaluate((f) => (location.hash = f), fragment);
    await expect(page.locator('#errors')).toContainText(why);
    await expect(page.locator('#errors')).toBeInViewport();
    await expect(page.locator('#settings-errors')).toContainText(why);
  }
});

for (const d of [DEVICES[0], DEVICES[2]]) {
  test.describe(`at ${d.name}`, () => {
    test.use({ viewport: d.viewport, hasTouch: d.touch, isMobile: d.touch });

    test('Reset view brings the 3D view back after an orbit', async ({ page }) => {
      await openApp(page);
      // A phone shows one view at a time: the 3D one is a tab.
      if (d.viewport.width < 600) await press(page.locator('#show-3d'), d.touch);
      const canvas = page.locator('#view3d-canvas');
      const pixels = () => canvasPixels(canvas);
      // The start view, once it is drawn and stays so.
      const start = await settledPixels(canvas);
      const box = (await canvas.boundingBox())!;
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down();
      await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2 - 80, { steps: 8 });
      await page.mouse.up();
      await expect.poll(pixels).not.toBe(start);
      const reset = page.locator('#view3d-reset');
      await expect(reset).toBeInViewport({ ratio: 1 });
      await press(reset, d.touch);
      await expect.poll(pixels).toBe(start);
    });
  });
}

test('a pulled Virtual Arduino cable is said once, in full, saying to press Connect', async ({ page }) => {
  await connectVirtual(page);
  await page.locator('#va-unplug').click();
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  const said =
    'Disconnected: the Virtual Arduino’s cable was unplugged (any move stops; the board runs on): press Connect to plug it back in.';
  await expect(page.locator('#errors')).toContainText(said);
  // Once: not again (cut off) in the connection bar, nor in the Serial link panel.
  await expect(page.locator('#link-msg')).toHaveText('');
  await expect(page.locator('#serial-msg')).toHaveText('');
  const text = await page.locator('body').innerText();
  expect(text.split('cable was unplugged').length - 1).toBe(1);
  // And Connect does what it says.
  await page.locator('#link-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 30_000 });
});
