/**
 * The Arm3R firmware image the page ships (web/public/firmware/arm3r.hex, built from firmware/),
 * fetched once: what Install and Update write, and, read from its own banner string, the version
 * the board's banner is compared with on connect (src/link/firmware-version.ts).
 */
import { imageFirmware, type FirmwareId } from '../../src/link/firmware-version';

export interface ShippedFirmware {
  /** The Intel HEX text, as flashImage takes it. */
  readonly hex: string;
  /** Its name, version and protocol; null if its banner could not be found. */
  readonly id: FirmwareId | null;
}

/** Where the page keeps its image (beside index.html). */
export const ARM3R_HEX_PATH = 'firmware/arm3r.hex';

let loading: Promise<ShippedFirmware> | null = null;

/** The shipped image; rejects with a message if it cannot be fetched (and tries again next time). */
export function shippedFirmware(): Promise<ShippedFirmware> {
  loading ??= (async () => {
    const url = new URL(ARM3R_HEX_PATH, document.baseURI).href;
    let hex: string;
    try {
      const r = await fetch(url);
      if (!r.ok) throw new Error(`HTTP ${r.status}`);
      hex = await r.text();
    } catch (e) {
      throw new Error(
        `The page could not load its firmware image (${url}: ${e instanceof Error ? e.message : String(e)}). Reload the page.`,
        { cause: e },
      );
    }
    // The Intel HEX reader comes with the flasher, fetched only when an image is needed.
    const { ATMEGA2560, parseIntelHex } = await import('../../src/flash');
    const img = parseIntelHex(hex, { limit: ATMEGA2560.appBytes });
    return { hex, id: imageFirmware(img.bytes.subarray(0, img.end)) };
  })();
  loading.catch(() => (loading = null));
  return loading;
}
