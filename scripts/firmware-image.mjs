#!/usr/bin/env node
/**
 * The firmware image the page ships for the Virtual Arduino: builds firmware/ (make, with Debian's
 * gcc-avr, avr-libc and arduino-core-avr) and copies build/arm3r.hex to
 * web/public/firmware/arm3r.hex, which is committed so the page builds without the AVR toolchain.
 *
 *   node scripts/firmware-image.mjs           build and update the shipped image (npm run build)
 *   node scripts/firmware-image.mjs --check   build and fail if the shipped image differs (CI)
 *
 * Without avr-gcc it keeps the committed image and says so (--check then fails: CI has the
 * toolchain, scripts/setup.sh installs it). The build is reproducible: the same sources and
 * compiler give the same HEX in any folder (no paths or dates end up in the flash image).
 */
import { execFileSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const built = join(root, 'firmware', 'build', 'arm3r.hex');
const shipped = join(root, 'web', 'public', 'firmware', 'arm3r.hex');
const check = process.argv.includes('--check');

let haveToolchain = true;
try {
  execFileSync('avr-gcc', ['--version'], { stdio: 'ignore' });
} catch {
  haveToolchain = false;
}
if (!haveToolchain) {
  const msg = `firmware image: avr-gcc not found; ${existsSync(shipped) ? 'keeping the committed' : 'there is no'} ${relative(root, shipped)}`;
  if (check || !existsSync(shipped)) {
    console.error(`${msg} (install gcc-avr, avr-libc and arduino-core-avr: bash scripts/setup.sh)`);
    process.exit(1);
  }
  console.warn(msg);
  process.exit(0);
}
execFileSync('make', ['-s', '-C', join(root, 'firmware'), 'build/arm3r.hex'], { stdio: 'inherit' });
const fresh = readFileSync(built);
const same = existsSync(shipped) && Buffer.compare(fresh, readFileSync(shipped)) === 0;
if (check) {
  if (!same) {
    console.error(
      `firmware image: ${relative(root, shipped)} differs from a fresh build of firmware/. ` +
        'Run `node scripts/firmware-image.mjs` and commit the result.',
    );
    process.exit(1);
  }
  console.log(`firmware image: ${relative(root, shipped)} matches a fresh build (${fresh.length} bytes)`);
} else if (!same) {
  mkdirSync(dirname(shipped), { recursive: true });
  copyFileSync(built, shipped);
  console.log(`firmware image: updated ${relative(root, shipped)} (${fresh.length} bytes)`);
}
