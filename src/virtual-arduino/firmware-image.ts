/**
 * Where the Arm3R firmware's build lands, and building it, for Node tests and benchmarks
 * (`make -C firmware`, which needs gcc-avr, avr-libc and arduino-core-avr).
 */
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '../..');

/** The Intel HEX image `make -C firmware` writes. */
export function firmwareHexPath(): string {
  return join(root, 'firmware', 'build', 'arm3r.hex');
}

/** Builds the firmware (make is incremental: quick when nothing changed) and returns its HEX. */
export function buildFirmware(): string {
  execFileSync('make', ['-s', '-C', join(root, 'firmware')], { stdio: 'pipe' });
  const hex = firmwareHexPath();
  if (!existsSync(hex)) throw new Error(`make -C firmware did not produce ${hex}`);
  return readFileSync(hex, 'utf8');
}
