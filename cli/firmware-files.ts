/**
 * The images the command line loads from the repository: our firmware and the Mega's own
 * bootloader (for a Virtual Arduino that flashes as a real board does), as the page ships them.
 */
import { fileURLToPath } from 'node:url';
import { readFile } from 'node:fs/promises';
import { linkFailure } from './exit-codes';

/** The shipped Arm3R image (built from firmware/ by `npm run build`; committed). */
export const SHIPPED_HEX = fileURLToPath(new URL('../web/public/firmware/arm3r.hex', import.meta.url));

/**
 * The stk500v2 bootloader every Mega 2560 ships (GPL-2.0), as the page ships it for its Virtual
 * Arduino: unmodified, separate from our MIT code, with its licence and source beside it
 * (web/public/firmware/bootloader/README.md).
 */
export const SHIPPED_BOOTLOADER_HEX = fileURLToPath(
  new URL('../web/public/firmware/bootloader/stk500boot_v2_mega2560.hex', import.meta.url),
);
/** The same image where Debian's arduino-core-avr installs it, when the repository's is missing. */
export const DEBIAN_BOOTLOADER_HEX =
  '/usr/share/arduino/hardware/arduino/avr/bootloaders/stk500v2/stk500boot_v2_mega2560.hex';

export async function shippedHex(): Promise<string> {
  try {
    return await readFile(SHIPPED_HEX, 'utf8');
  } catch (e) {
    throw linkFailure(`the firmware image ${SHIPPED_HEX} is missing (${String(e)}): run npm run build`);
  }
}

export async function bootloaderHex(): Promise<string> {
  for (const path of [SHIPPED_BOOTLOADER_HEX, DEBIAN_BOOTLOADER_HEX]) {
    try {
      return await readFile(path, 'utf8');
    } catch {
      // try the next place
    }
  }
  throw linkFailure(
    `the Mega's bootloader is in neither ${SHIPPED_BOOTLOADER_HEX} nor ${DEBIAN_BOOTLOADER_HEX} (Debian's arduino-core-avr)`,
  );
}
