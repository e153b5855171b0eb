/**
 * Projector mode read from the back of a room (issue 18, §4). The rule (web/views/readout.ts):
 * ISO 9241-3's 16 arcmin at six image heights is a capital height of 2.8% of the image height;
 * a sans-serif's capitals are about 0.72 of its font size, so the pose, the joint angles and the
 * messages must be set at 0.028 H / 0.72 px or more. Measured at a classroom projector's native
 * 1024x768 and at 1920x1080; the arm's views get more width than in normal mode, not less; the
 * teacher's controls (Go, E-STOP) stay on screen.
 */
import { expect, test, type Page } from '@playwright/test';
import { setPose, state, waitIdle } from './fixtures/app';

const CAP = 0.028;
const CAP_OF_EM = 0.72;

async function open(page: Page, projector: boolean): Promise<void> {
  await page.goto(projector ? '/?projector=1' : '/?projector=0');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
}

for (const viewport of [
  { width: 1024, height: 768 },
  { width: 1920, height: 1080 },
]) {
  test.describe(`${viewport.width}x${viewport.height}`, () => {
    test.use({ viewport });

    test('the pose, the joint angles and the messages are large enough for the back row', async ({
      page,
    }) => {
      await open(page, true);
      const min = (CAP * viewport.height) / CAP_OF_EM;
      const sizes: Record<string, number> = {};
      for (const id of ['#readout-pose', '#readout-joints', '#readout-msg']) {
        const el = page.locator(id);
        await expect(el).toBeVisible();
        const m = await el.evaluate((e) => ({
          px: Number.parseFloat(getComputedStyle(e).fontSize),
          clipped: e.scrollWidth > e.clientWidth + 1,
        }));
        sizes[id] = m.px;
        expect(m.px, `${id} font size`).toBeGreaterThanOrEqual(min);
        expect(m.clipped, `${id} fits its line`).toBe(false);
      }
      console.log(`${viewport.width}x${viewport.height}: need ≥ ${min.toFixed(1)} px`, sizes);
      // What it says is the page's state: the pen where the followed joints put it.
      await setPose(page, 12, 10, 90);
      await page.locator('#pose-go').click();
      await waitIdle(page);
      const s = await state(page);
      await expect(page.locator('#readout-joints')).toHaveText(
        `θ ${s.qDeg.map((d) => `${d.toFixed(1)}°`).join('  ')}`,
      );
      await expect(page.locator('#readout-pose')).toHaveText('x 12.0  y 10.0 cm  φ 90.0°');
      // An unreachable target is said there too, in the same large type.
      await setPose(page, 40, 0, 0);
      await expect(page.locator('#readout-msg')).toHaveClass(/readout-bad/);
      await expect(page.locator('#readout-msg')).not.toHaveText('');
      for (const id of ['#pose-go', '#link-estop'])
        await expect(page.locator(id), id).toBeInViewport({ ratio: 1 });
    });

    test('the arm gets most of the screen, more than in normal mode at 1024 px; the read-out is projector mode’s only', async ({
      page,
    }) => {
      await open(page, false);
      await expect(page.locator('#stage-readout')).toBeHidden();
      const normal = (await page.locator('#views').boundingBox())!;
      await open(page, true);
      const projector = (await page.locator('#views').boundingBox())!;
      // At 1024 px the panels shrink to the laptop's size so the views widen (they narrowed
      // before: 308 px against 348); at 1920 the larger panels still leave the views 3/4 of it.
      if (viewport.width <= 1180) expect(projector.width).toBeGreaterThanOrEqual(normal.width);
      else expect(projector.width).toBeGreaterThan(0.75 * viewport.width);
      // The views and the read-out together take most of the screen.
      const band = (await page.locator('#stage-readout').boundingBox())!;
      expect(projector.width * (projector.height + band.height)).toBeGreaterThan(
        0.4 * viewport.width * viewport.height,
      );
    });
  });
}
