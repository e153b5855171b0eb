/**
 * The bootloader the page ships for the Virtual Arduino (web/public/firmware/bootloader/, GPL-2.0)
 * must be the package's file unmodified, with its licence beside it.
 */
import { readFileSync } from 'node:fs';
import { expect, it } from 'vitest';
import { BOOTLOADER_HEX } from '../../test-support/flash/flash-bench';

const dir = new URL('../../web/public/firmware/bootloader/', import.meta.url);

it('ships the Mega bootloader byte for byte as arduino-core-avr installs it, with the GPL-2.0 text and its source', () => {
  expect(readFileSync(new URL('stk500boot_v2_mega2560.hex', dir))).toEqual(readFileSync(BOOTLOADER_HEX));
  expect(readFileSync(new URL('LICENSE-GPL-2.0.txt', dir), 'utf8')).toMatch(
    /GNU GENERAL PUBLIC LICENSE\s+Version 2, June 1991/,
  );
  expect(readFileSync(new URL('README.md', dir), 'utf8')).toMatch(/github\.com\/arduino\/ArduinoCore-avr/);
});
