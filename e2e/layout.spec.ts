/**
 * The page at the four window sizes a class meets (a laptop, a 1024 projector, a tablet upright, a
 * phone): E-STOP on screen wherever the page is scrolled, the arm in sight while Go is pressed,
 * the top view's axis labels apart and inside the view, projector mode (toggle, remembered, the
 * address parameter), and axe-core finding no accessibility violation. Screenshots are kept in
 * test-results/. Nothing here waits on time: every check is on the laid-out page.
 */
import AxeBuilder from '@axe-core/playwright';
import { expect, test, type Page, type TestInfo } from '@playwright/test';
import { openApp, waitIdle } from './fixtures/app';

const SIZES = [
  { width: 1280, height: 720 },
  { width: 1024, height: 768 },
  { width: 768, height: 1024 },
  { width: 390, height: 844 },
] as const;

type Box = { x: number; y: number; width: number; height: number };

/** The part of a box inside the window, as a share of the box (0..1). */
function shownShare(b: Box, vw: number, vh: number): number {
  const w = Math.max(0, Math.min(b.x + b.width, vw) - Math.max(b.x, 0));
  const h = Math.max(0, Math.min(b.y + b.height, vh) - Math.max(b.y, 0));
  return b.width * b.height > 0 ? (w * h) / (b.width * b.height) : 0;
}

/** Whether the element is what a pointer at its centre would hit (nothing covers it). */
function hitAtCentre(page: Page, selector: string): Promise<boolean> {
  return page.locator(selector).evaluate((el) => {
    const r = el.getBoundingClientRect();
    const hit = document.elementFromPoint(r.x + r.width / 2, r.y + r.height / 2);
    return hit === el || el.contains(hit);
  });
}

/** Scroll the page and the controls column (a desktop scrolls that column alone) to their ends. */
async function scrollToEnd(page: Page): Promise<void> {
  await page.evaluate(() => {
    document.getElementById('controls')!.scrollTop = 1e6;
    window.scrollTo(0, document.documentElement.scrollHeight);
  });
}

async function expectEstopOnScreen(page: Page, vw: number, vh: number): Promise<void> {
  const b = (await page.locator('#link-estop').boundingBox())!;
  expect(shownShare(b, vw, vh)).toBe(1);
  expect(await hitAtCentre(page, '#link-estop')).toBe(true);
}

async function keepPage(page: Page, name: string, info: TestInfo): Promise<void> {
  const path = info.outputPath(name);
  await page.screenshot({ path });
  await info.attach(name, { path, contentType: 'image/png' });
}

/** The axis labels' boxes in the top view, and the view canvas's box. */
async function axisLabels(page: Page) {
  return page.evaluate(() => {
    const canvas = document.getElementById('view2d-canvas')!.getBoundingClientRect();
    const labels = [...document.querySelectorAll<HTMLElement>('#view2d .axis-label')].map((e) => {
      const r = e.getBoundingClientRect();
      return { text: e.textContent!, x: r.x, y: r.y, width: r.width, height: r.height };
    });
    return { canvas: { x: canvas.x, y: canvas.y, width: canvas.width, height: canvas.height }, labels };
  });
}

function overlaps(a: Box, b: Box): boolean {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

for (const size of SIZES) {
  test.describe(`at ${size.width}x${size.height}`, () => {
    test.use({ viewport: size });

    test('E-STOP stays on screen and the arm is in sight while Go is pressed', async ({ page }, info) => {
      const { problems } = await openApp(page);
      await keepPage(page, `page-${size.width}.png`, info);
      await expectEstopOnScreen(page, size.width, size.height);
      await scrollToEnd(page);
      await expectEstopOnScreen(page, size.width, size.height);
      await keepPage(page, `page-${size.width}-scrolled.png`, info);
      // Back to Go: Go and the top view are both wholly on screen and uncovered.
      await page.locator('#pose-go').scrollIntoViewIfNeeded();
      const go = (await page.locator('#pose-go').boundingBox())!;
      expect(shownShare(go, size.width, size.height)).toBe(1);
      expect(await hitAtCentre(page, '#pose-go')).toBe(true);
      const view = (await page.locator('#view2d-canvas').boundingBox())!;
      expect(shownShare(view, size.width, size.height)).toBe(1);
      expect(view.width).toBeGreaterThan(300);
      expect(view.height).toBeGreaterThan(200);
      expect(await hitAtCentre(page, '#view2d-canvas')).toBe(true);
      // Pressing Go scrolls nothing away: the view is where it was, in sight, while the arm moves.
      await page.locator('#pose-go').click();
      await expect
        .poll(async () => (await page.evaluate(() => window.__arm3r!.state())).playback.state)
        .not.toBe('idle');
      const during = (await page.locator('#view2d-canvas').boundingBox())!;
      expect(shownShare(during, size.width, size.height)).toBe(1);
      expect(problems()).toEqual([]);
    });

    test('the top view’s axis labels are apart, in order and inside the view', async ({ page }) => {
      await openApp(page);
      const { canvas, labels } = await axisLabels(page);
      const values = labels.filter((l) => /^-?\d+$/.test(l.text));
      expect(values.length).toBeGreaterThanOrEqual(6);
      for (const l of labels) {
        expect(l.x).toBeGreaterThanOrEqual(canvas.x - 0.5);
        expect(l.y).toBeGreaterThanOrEqual(canvas.y - 0.5);
        expect(l.x + l.width).toBeLessThanOrEqual(canvas.x + canvas.width + 0.5);
        expect(l.y + l.height).toBeLessThanOrEqual(canvas.y + canvas.height + 0.5);
      }
      for (let i = 0; i < labels.length; i++)
        for (let j = i + 1; j < labels.length; j++)
          expect(overlaps(labels[i]!, labels[j]!), `${labels[i]!.text} and ${labels[j]!.text}`).toBe(false);
      // The legend is a strip under the drawing, not over it.
      const legend = (await page.locator('.view-top .legend').boundingBox())!;
      expect(legend.y).toBeGreaterThanOrEqual(canvas.y + canvas.height - 0.5);
    });

    test('axe-core finds no accessibility violation', async ({ page }) => {
      await openApp(page);
      const normal = await new AxeBuilder({ page }).analyze();
      expect(normal.violations.map((v) => `${v.id}: ${v.nodes.map((n) => n.target).join(' ')}`)).toEqual([]);
      await page.goto('/?projector=1');
      await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
      const projected = await new AxeBuilder({ page }).analyze();
      expect(projected.violations.map((v) => `${v.id}: ${v.nodes.map((n) => n.target).join(' ')}`)).toEqual(
        [],
      );
    });
  });
}

test.describe('projector mode', () => {
  test('the header toggle: large type, panels folded but the pose, views larger; remembered', async ({
    page,
  }, info) => {
    await openApp(page);
    const before = (await page.locator('#view2d-canvas').boundingBox())!;
    const type = () => page.evaluate(() => parseFloat(getComputedStyle(document.documentElement).fontSize));
    const normalType = await type();
    const toggle = page.locator('#projector-toggle');
    await expect(toggle).toHaveAttribute('aria-pressed', 'false');
    await toggle.click();
    await expect(toggle).toHaveAttribute('aria-pressed', 'true');
    await expect(page.locator('html')).toHaveClass(/projector/);
    expect(await type()).toBeGreaterThanOrEqual(normalType * 1.3);
    await expect(page.locator('#panel-pose')).toHaveAttribute('open', '');
    await expect(page.locator('#panel-joints')).not.toHaveAttribute('open');
    await expect(page.locator('#panel-trajectory')).not.toHaveAttribute('open');
    expect(new URL(page.url()).searchParams.get('projector')).toBe('1');
    const after = (await page.locator('#view2d-canvas').boundingBox())!;
    // Larger, though the read-out band above them (e2e/projector.spec.ts) takes some of the height.
    expect(after.height).toBeGreaterThan(before.height);
    await expect(page.locator('#stage-readout')).toBeVisible();
    await keepPage(page, 'projector-1280.png', info);
    // Remembered across a visit without the parameter.
    await page.goto('/');
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
    await expect(page.locator('html')).toHaveClass(/projector/);
    // Turned off: the panels open again as they were, the address drops the parameter.
    await page.locator('#projector-toggle').click();
    await expect(page.locator('html')).not.toHaveClass(/projector/);
    await expect(page.locator('#panel-joints')).toHaveAttribute('open', '');
    expect(new URL(page.url()).searchParams.get('projector')).toBeNull();
  });

  test('a bookmark with ?projector=1 turns it on, ?projector=0 off', async ({ page }) => {
    await page.goto('/?projector=1');
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
    await expect(page.locator('html')).toHaveClass(/projector/);
    await expect(page.locator('#projector-toggle')).toHaveAttribute('aria-pressed', 'true');
    await page.goto('/?projector=0');
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
    await expect(page.locator('html')).not.toHaveClass(/projector/);
  });
});

test('on a phone one view at a time: the switch shows the 3D view in the top view’s place', async ({
  page,
}, info) => {
  await page.setViewportSize({ width: 390, height: 844 });
  const app = await openApp(page);
  await expect(page.locator('#view2d-canvas')).toBeVisible();
  await expect(page.locator('#view3d canvas')).toBeHidden();
  const top = (await page.locator('#view2d-canvas').boundingBox())!;
  await page.locator('#show-3d').click();
  await expect(page.locator('#show-3d')).toHaveAttribute('aria-pressed', 'true');
  await expect(page.locator('#view2d-canvas')).toBeHidden();
  const three = (await page.locator('#view3d canvas').boundingBox())!;
  expect(three.width).toBeGreaterThan(300);
  expect(Math.abs(three.y - top.y)).toBeLessThan(60);
  await keepPage(page, 'phone-3d.png', info);
  // A move while the top view is hidden (its canvas is 0x0) is drawn there when it is shown again,
  // with nothing in the error bar (drawing a 0x0 canvas threw, and the page showed the exception).
  await page.locator('#pose-go').click();
  await waitIdle(page);
  await page.locator('#show-top').click();
  await expect(page.locator('#view2d-canvas')).toBeVisible();
  await expect(page.locator('#errors')).toBeEmpty();
  expect(app.problems()).toEqual([]);
});
