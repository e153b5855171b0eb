/**
 * The firmware image the page ships (web/public/firmware/arm3r.hex, committed so the page builds
 * without the AVR toolchain) must be what firmware/ builds to now: CI rebuilds it and fails here
 * when the committed one is stale. Fix: `node scripts/firmware-image.mjs`, then commit the image.
 */
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect, it } from 'vitest';
import { buildFirmware } from '../../tools/firmware-image';

it('the shipped firmware image equals a fresh build of firmware/', { timeout: 180_000 }, () => {
  const shipped = readFileSync(
    join(dirname(fileURLToPath(import.meta.url)), '../../web/public/firmware/arm3r.hex'),
    'utf8',
  );
  const fresh = buildFirmware();
  expect(
    shipped === fresh,
    'web/public/firmware/arm3r.hex is stale: run `node scripts/firmware-image.mjs` and commit it',
  ).toBe(true);
});
