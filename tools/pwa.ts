/**
 * The Progressive Web App: the manifest (installable: name, icons, theme, standalone) and the
 * service worker that precaches everything the page needs, so that after one visit a class with
 * no network still has all of it: the bundle and its lazy chunks, the workers (planner, programs,
 * the Virtual Arduino), the shipped firmware image and the Mega's bootloader image (the Virtual
 * Arduino and the flasher), the icons, the scripting API's types. The fonts are data in the bundle.
 *
 * Why vite-plugin-pwa (Workbox's generateSW under it): the precache list must name every file the
 * build emits with its content hash, and stay right as chunks come and go; the plugin takes it from
 * Vite's own bundle at build time, and Workbox's precaching (revisioned entries, atomic install,
 * old caches cleaned up) is the well-kept way to do it. A hand-written worker would need its own
 * list and its own cache versioning, which is exactly what goes stale.
 *
 * Updates: `registerType: 'prompt'`. A new worker installs in the background and then waits; the
 * page offers to reload (web/pwa/), and the new version takes over only when the user says so and
 * no move, program or flash is running. Never `skipWaiting` by itself: that would swap the chunks
 * under a running page (a lazy chunk of the old version would no longer be found).
 */
import type { VitePWAOptions } from 'vite-plugin-pwa';

export const PWA_OPTIONS: Partial<VitePWAOptions> = {
  registerType: 'prompt',
  // The page registers the worker itself, after it is ready (web/pwa/register.ts), so the first
  // load does not wait for it.
  injectRegister: false,
  manifestFilename: 'manifest.webmanifest',
  manifest: {
    name: 'Arm3R: drive a 3R robot arm',
    short_name: 'Arm3R',
    description:
      'Drive a 3R planar robot arm from the browser: kinematics, trajectories, writing, a simulated arm, the Virtual Arduino and a real board over Web Serial.',
    lang: 'en',
    start_url: './',
    scope: './',
    display: 'standalone',
    orientation: 'any',
    background_color: '#f1f5f9',
    theme_color: '#2563eb',
    categories: ['education'],
    icons: [
      { src: 'icons/icon-192.png', sizes: '192x192', type: 'image/png', purpose: 'any' },
      { src: 'icons/icon-512.png', sizes: '512x512', type: 'image/png', purpose: 'any' },
      { src: 'icons/icon-maskable-512.png', sizes: '512x512', type: 'image/png', purpose: 'maskable' },
    ],
  },
  workbox: {
    // Everything the build emits: JS (page, chunks, workers), CSS, HTML, the firmware and
    // bootloader images (.hex), the icons, the API's types.
    globPatterns: ['**/*.{js,css,html,hex,png,webmanifest,d.ts}'],
    // A share link is the page with a query or hash: any navigation is the one page.
    navigateFallback: 'index.html',
    cleanupOutdatedCaches: true,
    // The main chunk is the largest file (under 1 MB); anything over 3 MB would be a mistake.
    maximumFileSizeToCacheInBytes: 3 * 1024 * 1024,
    // Only the page's own files: nothing else is fetched by the page.
    runtimeCaching: [],
  },
};
