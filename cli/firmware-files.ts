/**
 * The images the command line loads from the repository and the machine: our firmware as the page
 * ships it, and the Mega's own bootloader for a Virtual Arduino that flashes as a real board does.
 */
import { fileURLToPath } from 'node:url';
import { readFile } from 'node:fs/promises';
import { linkFailure } from './exit-codes';

/** The shipped Arm3R image (built from firmware/ by `npm run build`; committed). */
export const SHIPPED_HEX = fileURLToPath(new URL('../web/public/firmware/arm3r.hex', import.meta.url));

/**
 * Where Debian's arduino-core-avr installs the stk500v2 bootloader every Mega 2560 ships (GPL-2.0,
 * read from the package, never copied into this repository).
 */
export const BOOTLOADER_HEX =
  '/usr/share/arduino/hardware/arduino/avr/bootloaders/stk500v2/stk500boot_v2_mega2560.hex';

export async function shippedHex(): Promise<string> {
  try {
    return await readFile(SHIPPED_HEX, 'utf8');
  } catch (e) {
    throw linkFailure(`the firmware image ${SHIPPED_HEX} is missing (${String(e)}): run npm run build`);
  }
}

export async function bootloaderHex(): Promise<string> {
  try {
    return await readFile(BOOTLOADER_HEX, 'utf8');
  } catch {
    throw linkFailure(
      `the Mega's bootloader ${BOOTLOADER_HEX} is missing: install Debian's arduino-core-avr (bash scripts/setup.sh does)`,
    );
  }
}
