/**
 * What the service worker costs (issue 18, §1: "the service worker's own cost is measured"):
 * against a preview of the production build,
 *
 *   npx vite build && npx vite preview --port 4330 &
 *   node --import tsx bench/pwa.ts http://127.0.0.1:4330/
 *
 * prints the worker's own files (sw.js and the Workbox runtime it imports), the precache (entries
 * and bytes, from sw.js's manifest), the page's JS for registering it (the lazy web/pwa chunk),
 * the time from registering to offline-ready on a first visit (the precache download, on
 * localhost), and `arm3r:ready` on a first visit, a second visit online (served by the worker)
 * and a second visit offline. Five fresh browser contexts each; medians. The load average is
 * printed beside the figures: on a shared machine they are upper bounds.
 */
import { loadavg } from 'node:os';
import { chromium, type Browser } from '@playwright/test';
import { chromiumLaunchOptions } from '../test-support/chromium';

const url = process.argv[2];
if (!url) throw new Error('usage: node --import tsx bench/pwa.ts <url>');
const RUNS = 5;
const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)]!;

async function once(browser: Browser) {
  const context = await browser.newContext();
  const page = await context.newPage();
  let pwaChunk = 0;
  let firstVisit = true;
  page.on('response', (r) => {
    if (firstVisit && /\/assets\/(pwa|workbox-window)[^/]*\.js$/.test(r.url())) {
      void r.body().then((b) => (pwaChunk += b.length));
    }
  });
  const mark = (name: string) =>
    page.evaluate((n) => performance.getEntriesByName(n)[0]?.startTime ?? null, name);
  await page.goto(url!);
  await page.waitForFunction(() => performance.getEntriesByName('arm3r:offline-ready').length > 0, null, {
    timeout: 120_000,
  });
  const first = { ready: (await mark('arm3r:ready'))!, reg: (await mark('arm3r:sw-register'))! };
  const offlineReady = (await mark('arm3r:offline-ready'))! - first.reg;
  firstVisit = false;
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const controlled = await page.evaluate(() => navigator.serviceWorker.controller !== null);
  const second = (await mark('arm3r:ready'))!;
  await context.setOffline(true);
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const offline = (await mark('arm3r:ready'))!;
  await context.close();
  return { first: first.ready, offlineReady, second, offline, controlled, pwaChunk };
}

const browser = await chromium.launch(chromiumLaunchOptions);
const sw = await (await fetch(new URL('sw.js', url))).text();
// generateSW's worker loads the Workbox runtime as an AMD module: define(["./workbox-<hash>"], ...).
const runtime = /define\(\["\.\/(workbox-\w+)"\]/.exec(sw);
if (!runtime) throw new Error('sw.js does not name its Workbox runtime');
const runtimeBytes = (await (await fetch(new URL(`${runtime[1]!}.js`, url))).arrayBuffer()).byteLength;
const entries = [...sw.matchAll(/url:"([^"]+)"/g)].map((m) => m[1]!);
let precacheBytes = 0;
for (const e of entries) precacheBytes += (await (await fetch(new URL(e, url))).arrayBuffer()).byteLength;
const runs = [];
for (let i = 0; i < RUNS; i++) runs.push(await once(browser));
await browser.close();

console.log(
  `load average ${loadavg()
    .map((l) => l.toFixed(1))
    .join(' ')}; ${RUNS} fresh contexts, medians`,
);
console.log(`| figure | measured |`);
console.log(`|---|---:|`);
console.log(
  `| sw.js + Workbox runtime (raw) | ${(sw.length / 1024).toFixed(1)} kB + ${(runtimeBytes / 1024).toFixed(1)} kB |`,
);
console.log(`| precache | ${entries.length} entries, ${(precacheBytes / 1024).toFixed(0)} kB |`);
console.log(
  `| registration code in the page (lazy chunk, raw) | ${(median(runs.map((r) => r.pwaChunk)) / 1024).toFixed(1)} kB |`,
);
console.log(
  `| register → offline ready, first visit | ${median(runs.map((r) => r.offlineReady)).toFixed(0)} ms |`,
);
console.log(`| arm3r:ready, first visit (network) | ${median(runs.map((r) => r.first)).toFixed(0)} ms |`);
console.log(
  `| arm3r:ready, second visit (from the worker) | ${median(runs.map((r) => r.second)).toFixed(0)} ms |`,
);
console.log(`| arm3r:ready, second visit offline | ${median(runs.map((r) => r.offline)).toFixed(0)} ms |`);
console.log(
  `| second visit controlled by the worker | ${runs.every((r) => r.controlled) ? 'yes, every run' : 'NO'} |`,
);
