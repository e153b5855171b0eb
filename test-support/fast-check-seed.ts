/**
 * Every property test runs from a fixed seed, so a run is reproducible: the same cases on every
 * machine and every run, and a failure in CI fails the same way at a desk (fast-check prints the
 * seed and path that replay it). Set ARM3R_FC_SEED to another integer to explore other cases.
 * Loaded by vitest.config.ts (setupFiles) before each test file.
 */
import fc from 'fast-check';

const fromEnv = Number.parseInt(process.env['ARM3R_FC_SEED'] ?? '', 10);
fc.configureGlobal({ seed: Number.isSafeInteger(fromEnv) ? fromEnv : 20261217 });
