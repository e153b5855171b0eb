import { defineConfig, devices } from '@playwright/test';
import { chromiumLaunchOptions } from './test-support/chromium';

// ARM3R_E2E_PORT lets two checkouts run their e2e suites at once without one reusing the
// other's preview server.
const port = Number(process.env.ARM3R_E2E_PORT ?? 4173);

export default defineConfig({
  // e2e/ and examples/ (tests written as a teacher would, on window.arm3r only: examples/README.md).
  testDir: '.',
  testMatch: ['e2e/**/*.spec.ts', 'examples/**/*.spec.ts'],
  outputDir: 'test-results',
  fullyParallel: true,
  // One worker per core, on CI and off it alike (Playwright's default off CI is half the cores:
  // one on two). Every test holds on a busy machine (Playwright's clock, the simulated boards'
  // own time, assertions on content), so two browsers on two cores are safe, and twice as fast.
  workers: '100%',
  forbidOnly: true,
  retries: 0,
  timeout: 60_000,
  reporter: [['list'], ['html', { open: 'never', outputFolder: 'playwright-report' }]],
  use: {
    baseURL: `http://127.0.0.1:${port}/`,
    viewport: { width: 1280, height: 720 },
    trace: 'retain-on-failure',
    // The page registers a service worker (tools/pwa.ts) that precaches the whole build on every
    // first visit; in a test that is a second copy of every file fetched behind its back, and a
    // page served by it is not seen by page.route. Only e2e/offline.spec.ts, which is about it,
    // lets it run.
    serviceWorkers: 'block',
    screenshot: 'only-on-failure',
  },
  projects: [
    {
      name: 'chromium',
      use: {
        ...devices['Desktop Chrome'],
        viewport: { width: 1280, height: 720 },
        // The system Chromium where there is one, with the flags the benchmarks use too.
        launchOptions: chromiumLaunchOptions,
      },
    },
  ],
  webServer: {
    // The e2e build (--mode e2e) carries the test hooks (web/test-hooks/); it goes to its own
    // folder so dist/ only ever holds the production build.
    command: `npx vite build --mode e2e --outDir ../dist-e2e --emptyOutDir --logLevel warn && npx vite preview --mode e2e --outDir ../dist-e2e --port ${port} --strictPort`,
    url: `http://127.0.0.1:${port}/`,
    reuseExistingServer: !process.env.CI,
    timeout: 120_000,
  },
});
