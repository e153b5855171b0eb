import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    include: [
      'src/**/*.test.ts',
      'web/**/*.test.ts',
      'test-support/**/*.test.ts',
      'firmware/**/*.test.ts',
      'scripts/**/*.test.ts',
      'cli/**/*.test.ts',
    ],
    environment: 'node',
    // One test file per core. Vitest's default leaves one core free (one worker on two cores),
    // which ran the suite's simulated boards (avr8js, CPU-bound) one file at a time; every test
    // holds on a busy machine (simulated time, no wall-clock assertions), so both cores can work.
    maxWorkers: '100%',
    // Property tests from a fixed seed (fast-check), so every run checks the same cases.
    setupFiles: ['test-support/fast-check-seed.ts'],
    // A backstop against hangs, not a speed check: on a busy two-core machine a test that takes
    // 1 s when quiet can take 10 s or more, and the default 5 s failed such tests.
    testTimeout: 60_000,
    hookTimeout: 180_000,
    reporters: ['default'],
  },
});
