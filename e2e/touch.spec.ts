/**
 * Tablets and phones, by touch (issue 18, §2): at 768x1024 and 390x844 with a touch screen
 * (`hasTouch`, `isMobile`), every control is at least 24x24 CSS px (WCAG 2.2 target size) and Go,
 * E-STOP, Play and Write at least 44 px; E-STOP stays on screen, one tap away, whatever panel is
 * open and however far the page is scrolled; and the target is dragged in the top view, the 3D
 * view orbited with one finger and zoomed with two, a joint slider dragged, and a program's steps
 * reordered, all with touches (CDP's Input.dispatchTouchEvent: real touch points, which the page
 * receives as pointer events of type "touch").
 */
import { expect, test, type CDPSession, type Page } from '@playwright/test';
import { canvasPixels, openApp, setPose, settledPixels, state } from './fixtures/app';

type Point = { x: number; y: number };

/** One finger (or two) down at `from`, moved in `steps` to `to`, and lifted. */
async function touchDrag(cdp: CDPSession, from: Point[], to: Point[], steps = 10): Promise<void> {
  const at = (u: number) =>
    from.map((f, i) => ({ x: f.x + (to[i]!.x - f.x) * u, y: f.y + (to[i]!.y - f.y) * u, id: i }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
  for (let s = 1; s <= steps; s++)
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(s / steps) });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
}

async function openEveryPanel(page: Page): Promise<void> {
  for (const s of await page.locator('details.panel > summary').all()) {
    if (!(await s.evaluate((e) => (e.parentElement as HTMLDetailsElement).open))) await s.tap();
  }
}

const MAIN = ['#pose-go', '#link-estop', '#traj-play', '#writing-write'];

for (const viewport of [
  { width: 768, height: 1024 },
  { width: 390, height: 844 },
]) {
  test.describe(`${viewport.width}x${viewport.height} touch`, () => {
    test.use({ viewport, hasTouch: true, isMobile: true });

    test('every control is at least 24x24 px, and Go, E-STOP, Play and Write at least 44 px', async ({
      page,
    }) => {
      await openApp(page);
      await openEveryPanel(page);
      // Lazily loaded panels have drawn their controls.
      await expect(page.locator('#program-run')).toBeVisible();
      const small = await page.evaluate(() => {
        const out: string[] = [];
        for (const el of document.querySelectorAll<HTMLElement>(
          'button, input, select, textarea, summary, a[href], [role="slider"], [tabindex="0"]',
        )) {
          const r = el.getBoundingClientRect();
          // Hidden file inputs are opened by a button (the target), never touched themselves.
          if (!r.width || !r.height || el.classList.contains('visually-hidden')) continue;
          // A radio drawn as a segment covers its label: the label is the target.
          const t = el.matches('.seg input') ? el.parentElement!.getBoundingClientRect() : r;
          if (t.width < 24 || t.height < 24)
            out.push(
              `${el.tagName.toLowerCase()}#${el.id} "${el.textContent?.trim().slice(0, 20)}" ${t.width.toFixed(0)}x${t.height.toFixed(0)}`,
            );
        }
        return out;
      });
      expect(small).toEqual([]);
      for (const id of MAIN) {
        const b = (await page.locator(id).boundingBox())!;
        expect(Math.min(b.width, b.height), id).toBeGreaterThanOrEqual(44);
      }
    });

    test('E-STOP stays on screen with any panel open, scrolled to its end, and one tap stops a move', async ({
      page,
    }) => {
      await openApp(page);
      const estop = page.locator('#link-estop');
      for (const panel of await page.locator('details.panel').all()) {
        const summary = panel.locator('> summary');
        if (!(await panel.evaluate((d) => (d as HTMLDetailsElement).open))) await summary.tap();
        await page.evaluate(() => window.scrollTo(0, document.documentElement.scrollHeight));
        await expect(estop, await summary.innerText()).toBeInViewport({ ratio: 1 });
      }
      // A slow move, then the tap, from the foot of the page.
      await page.evaluate(() => window.scrollTo(0, 0));
      await page.getByRole('radio', { name: 'Duration', exact: true }).check();
      await page.locator('#traj-duration').fill('6');
      await setPose(page, 16, 10, 45);
      await page.locator('#pose-go').tap();
      await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
      await page.evaluate(() => window.scrollTo(0, document.documentElement.scrollHeight));
      await estop.tap();
      await expect.poll(async () => (await state(page)).job?.phase).toMatch(/aborted|stopped/);
      await expect.poll(async () => (await state(page)).playback.state).toBe('idle');
    });

    test('touch: drag the target, drag a joint slider, orbit and pinch the 3D view, reorder program steps', async ({
      page,
    }) => {
      await openApp(page);
      const cdp = await page.context().newCDPSession(page);

      // The top view: a finger from (16, 4) to (4, 16) cm takes the target with it.
      const canvas = page.locator('#view2d-canvas');
      await canvas.scrollIntoViewIfNeeded();
      const box = (await canvas.boundingBox())!;
      const at = async (x: number, y: number) => {
        const p = await page.evaluate(([x, y]) => window.__arm3r!.toScreen(x!, y!), [x, y]);
        return { x: box.x + p.px, y: box.y + p.py };
      };
      await touchDrag(cdp, [await at(16, 4)], [await at(4, 16)]);
      await expect
        .poll(async () => {
          const t = (await state(page)).target;
          return Math.hypot(t.x - 4, t.y - 16);
        })
        .toBeLessThan(0.6);

      // A joint slider, by a finger along it.
      const slider = page.locator('#joint-1-slider');
      await slider.scrollIntoViewIfNeeded();
      const before = (await state(page)).qDeg[0]!;
      const s = (await slider.boundingBox())!;
      const y = s.y + s.height / 2;
      // Where the thumb is (the value's fraction of the range, 8 px in from each end), and a
      // finger from there a third of the track towards the far end.
      const f = await slider.evaluate(
        (el: HTMLInputElement) => (Number(el.value) - Number(el.min)) / (Number(el.max) - Number(el.min)),
      );
      const x0 = s.x + 8 + f * (s.width - 16);
      const x1 = x0 + (f < 0.5 ? 1 : -1) * s.width * 0.3;
      await touchDrag(cdp, [{ x: x0, y }], [{ x: x1, y }]);
      await expect
        .poll(async () => Math.abs((await state(page)).qDeg[0]! - before), { timeout: 15_000 })
        .toBeGreaterThan(5);

      // The 3D view (a tab on a phone): one finger orbits, two fingers pinch-zoom, Reset undoes it.
      await page.evaluate(() => window.scrollTo(0, 0));
      if (viewport.width < 600) await page.locator('#show-3d').tap();
      const view = page.locator('#view3d-canvas');
      const pixels = () => canvasPixels(view);
      const start = await settledPixels(view);
      const v = (await view.boundingBox())!;
      const c = { x: v.x + v.width / 2, y: v.y + v.height / 2 };
      await touchDrag(cdp, [c], [{ x: c.x + 60, y: c.y - 40 }]);
      await expect.poll(pixels).not.toBe(start);
      const orbited = await settledPixels(view);
      await touchDrag(
        cdp,
        [
          { x: c.x - 20, y: c.y },
          { x: c.x + 20, y: c.y },
        ],
        [
          { x: c.x - 90, y: c.y },
          { x: c.x + 90, y: c.y },
        ],
      );
      await expect.poll(pixels).not.toBe(orbited);
      await page.locator('#view3d-reset').tap();
      await expect.poll(pixels).toBe(start);

      // The Program panel: two steps, the second moved up by a tap.
      await page.locator('#panel-program > summary').tap();
      await setPose(page, 12, 10, 90);
      await page.locator('#program-add').tap();
      await setPose(page, 16, 6, 45);
      await page.locator('#program-add').tap();
      const labels = () => page.locator('.program-step .step-label').allInnerTexts();
      await expect.poll(async () => (await labels()).length).toBe(2);
      const [first, second] = await labels();
      await page.getByRole('button', { name: 'Move step 2 up' }).tap();
      await expect.poll(labels).toEqual([second, first]);
    });
  });
}
