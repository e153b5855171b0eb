/**
 * The page at the four window sizes a class meets (issue 10, section 2): where Go and the top view
 * are, the header's height, whether E-STOP is on screen with the page scrolled to its end, the top
 * view's scale and how tall 2 cm letters are there, at the whole reach and zoomed while writing.
 *
 *   npx vite build --mode e2e --outDir ../dist-e2e && npx vite preview --outDir ../dist-e2e --port <port> &
 *   npx tsx bench/layout-figures.ts http://127.0.0.1:<port>/
 *
 * Needs the e2e build (window.__arm3r.toScreen) and a Chromium: the one the e2e tests launch,
 * with their flags (test-support/chromium.ts).
 */
import { chromium } from '@playwright/test';
import { chromiumLaunchOptions } from '../test-support/chromium';

const url = process.argv[2] ?? 'http://127.0.0.1:4207/';
const SIZES = [
  [1280, 720],
  [1024, 768],
  [768, 1024],
  [390, 844],
] as const;
const browser = await chromium.launch(chromiumLaunchOptions);

console.log(
  '| window | header px | Go top px | top view (x, y, w x h) px | page height px | E-STOP on screen at the end | px per cm | 2 cm letters px (whole / writing) |',
);
console.log('|---|---|---|---|---|---|---|---|');
for (const [width, height] of SIZES) {
  const page = await browser.newPage({ viewport: { width, height } });
  await page.goto(url);
  await page.waitForSelector('body[data-ready=true]');
  const box = (sel: string) =>
    page.locator(sel).evaluate((e) => {
      const r = e.getBoundingClientRect();
      return [r.x, r.y, r.width, r.height].map(Math.round);
    });
  const header = (await box('.topbar'))[3];
  const go = (await box('#pose-go'))[1];
  const view = await box('#view2d-canvas');
  const pageH = await page.evaluate(() => document.documentElement.scrollHeight);
  await page.evaluate(() => {
    document.getElementById('controls')!.scrollTop = 1e6;
    window.scrollTo(0, document.documentElement.scrollHeight);
  });
  const estop = await page.locator('#link-estop').evaluate((e) => {
    const r = e.getBoundingClientRect();
    return (
      r.top >= 0 &&
      r.bottom <= innerHeight &&
      document.elementFromPoint(r.x + r.width / 2, r.y + r.height / 2) === e
    );
  });
  const pxPerCm = () =>
    page.evaluate(() => window.__arm3r!.toScreen(1, 0).px - window.__arm3r!.toScreen(0, 0).px);
  const whole = await pxPerCm();
  // Writing "42" (2 cm letters, the default): the view zooms to what is written.
  await page.locator('#writing-text').fill('42');
  await page.locator('#writing-write').click();
  await page.waitForFunction(() => window.__arm3r!.state().job?.kind === 'writing');
  const zoomed = await pxPerCm();
  await page.locator('#writing-abort').click();
  console.log(
    `| ${width}x${height} | ${header} | ${go} | (${view.join(', ')}) | ${pageH} | ${estop ? 'yes' : 'no'} | ${whole.toFixed(1)} | ${(2 * whole).toFixed(0)} / ${(2 * zoomed).toFixed(0)} |`,
  );
  await page.close();
}
await browser.close();
