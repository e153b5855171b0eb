/**
 * Offline after one visit, installable, and updates that never surprise a lesson (issue 18, §1):
 * the service worker (tools/pwa.ts) precaches the build on the first visit; with the network off
 * the page reloads from it and drives the Virtual Arduino, and flashes it; a new version is offered
 * and, asked for while a move runs, waits for the move to end.
 *
 * The other specs block service workers (playwright.config.ts); this one lets them run.
 */
import { expect, test, type Page } from '@playwright/test';
import { openApp, setPose, state } from './fixtures/app';

test.use({ serviceWorkers: 'allow' });
test.describe.configure({ timeout: 300_000 });

/** Waits until the service worker is active (its precache complete) and controls this page. */
async function controlled(page: Page): Promise<void> {
  await page.evaluate(() => navigator.serviceWorker.ready.then(() => undefined));
  await expect.poll(() => page.evaluate(() => navigator.serviceWorker.controller !== null)).toBe(true);
}

test('installable: the manifest names the app, its icons, standalone display and a start URL in scope', async ({
  page,
  request,
}) => {
  await openApp(page);
  const href = await page.locator('link[rel="manifest"]').getAttribute('href');
  expect(href).toBe('./manifest.webmanifest');
  const res = await request.get(new URL(href!, page.url()).href);
  expect(res.ok()).toBe(true);
  const m = (await res.json()) as {
    name: string;
    short_name: string;
    display: string;
    start_url: string;
    scope: string;
    theme_color: string;
    icons: { src: string; sizes: string; type: string; purpose: string }[];
  };
  expect(m.short_name).toBe('Arm3R');
  expect(m.display).toBe('standalone');
  expect(new URL(m.start_url, res.url()).href).toMatch(new RegExp(`^${new URL(m.scope, res.url()).href}`));
  // What Chromium asks of an installable app: a 192 px and a 512 px icon, and a maskable one.
  expect(m.icons.map((i) => `${i.sizes} ${i.purpose}`)).toEqual(
    expect.arrayContaining(['192x192 any', '512x512 any', '512x512 maskable']),
  );
  for (const icon of m.icons) {
    const img = await request.get(new URL(icon.src, res.url()).href);
    expect(img.ok(), icon.src).toBe(true);
    const b = await img.body();
    // A PNG of the size it claims (IHDR width and height).
    expect(b.subarray(1, 4).toString('latin1')).toBe('PNG');
    expect(`${b.readUInt32BE(16)}x${b.readUInt32BE(20)}`).toBe(icon.sizes);
  }
  await expect(page.locator('meta[name="theme-color"]')).toHaveAttribute('content', m.theme_color);
});

test('after one visit, with the network off: the page reloads, a move runs on the Virtual Arduino, and it is flashed', async ({
  page,
  context,
}) => {
  const { problems } = await openApp(page);
  // The first visit installs the worker and precaches the build; the page says so once.
  await expect(page.locator('#pwa-msg')).toHaveText(/works offline/, { timeout: 60_000 });
  await page.evaluate(() => navigator.serviceWorker.ready.then(() => undefined));

  await context.setOffline(true);
  expect(
    await page.evaluate(() =>
      fetch('https://example.invalid/').then(
        () => 'online',
        () => 'offline',
      ),
    ),
  ).toBe('offline');
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  expect(await page.evaluate(() => navigator.onLine)).toBe(false);

  // The Virtual Arduino: its worker and the firmware image come from the precache.
  await page.locator('#link-select').selectOption('virtual-arduino');
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
  await setPose(page, 12, 10, 90);
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).job?.phase, { timeout: 60_000 }).toBe('done');
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });

  // Flash it: the flasher's chunk and the image, offline too.
  await page.locator('#va-install').click();
  await expect(page.locator('#va-flash-msg')).toHaveText(
    /^Installed Arm3R firmware: [\d,]+ bytes written and checked/,
    {
      timeout: 240_000,
    },
  );
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
  expect(problems().filter((p) => !/ERR_INTERNET_DISCONNECTED|example\.invalid/.test(p))).toEqual([]);
});

test('a new version is offered, never swapped in by itself; asked for during a move, it waits for the move to end', async ({
  page,
  context,
}) => {
  await openApp(page);
  await controlled(page).catch(async () => {
    await page.reload();
    await controlled(page);
  });
  // A new deployment: the same worker with one more line (tools/e2e-next-version.ts).
  await context.addCookies([{ name: 'arm3r-next-version', value: '1', url: page.url() }]);
  await page.evaluate(() => navigator.serviceWorker.getRegistration().then((r) => r!.update()));
  await expect(page.locator('#pwa-msg')).toHaveText('A new version of Arm3R is ready.', { timeout: 60_000 });
  const firstLoad = await page.evaluate(() => performance.timeOrigin);
  // Not applied by itself: the old page is still this one.
  expect(await page.evaluate(() => performance.timeOrigin)).toBe(firstLoad);

  // A slow move, then Reload while it plays: the bar waits for it.
  await page.getByRole('radio', { name: 'Duration', exact: true }).check();
  await page.locator('#traj-duration').fill('4');
  await setPose(page, 16, 10, 45);
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
  await page.locator('#pwa-reload').click();
  await expect(page.locator('#pwa-msg')).toHaveText('The new version loads when the move has ended.');
  expect(await page.evaluate(() => performance.timeOrigin)).toBe(firstLoad);
  // When the move has ended, the new version takes over (the page reloads).
  await page.waitForEvent('load', { timeout: 60_000 });
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  expect(await page.evaluate(() => performance.timeOrigin)).not.toBe(firstLoad);
});
