/**
 * Where the Arm3R firmware's build lands, and building it, for Node tests and benchmarks
 * (`make -C firmware`, which needs gcc-avr, avr-libc and arduino-core-avr).
 */
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, rmdirSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');

/** The Intel HEX image `make -C firmware` writes. */
export function firmwareHexPath(): string {
  return join(root, 'firmware', 'build', 'arm3r.hex');
}

const sleep = (ms: number) => Atomics.wait(new Int32Array(new SharedArrayBuffer(4)), 0, 0, ms);

/**
 * Runs `fn` holding a lock directory, so test files running in parallel do not run make in the
 * same folder at once (mkdir is atomic). A lock older than two minutes is taken to be stale.
 */
function withLock<T>(dir: string, fn: () => T): T {
  for (let waited = 0; ; waited += 50) {
    try {
      mkdirSync(dir);
      break;
    } catch {
      try {
        if (Date.now() - statSync(dir).mtimeMs > 120_000) rmdirSync(dir);
      } catch {
        // gone meanwhile: try again
      }
      if (waited > 180_000) throw new Error(`waited 3 minutes for ${dir}; remove it if no build is running`);
      sleep(50);
    }
  }
  try {
    return fn();
  } finally {
    rmdirSync(dir);
  }
}

/** Builds the firmware (make is incremental: quick when nothing changed) and returns its HEX. */
export function buildFirmware(): string {
  withLock(join(tmpdir(), 'arm3r-firmware-make.lock'), () =>
    execFileSync('make', ['-s', '-C', join(root, 'firmware')], { stdio: 'pipe' }),
  );
  const hex = firmwareHexPath();
  if (!existsSync(hex)) throw new Error(`make -C firmware did not produce ${hex}`);
  return readFileSync(hex, 'utf8');
}
