/**
 * After a flash from the page: connect to what was installed and check its banner, or give the
 * board back to the page's link when nothing was written. Shared by the Virtual Arduino's target
 * and Web Serial's (one code path).
 */
import type { FlashResult } from '../../src/flash';
import type { App } from '../state/app';
import type { FlashJob } from './controller';

/** Failures that leave the board's program as it was, so the link can be opened on it again. */
const NOTHING_WRITTEN = new Set(['image', 'no-bootloader', 'wrong-chip']);

/**
 * @param wasConnected whether the page's link was open on this board before the flash
 * @returns a note for the result's message (the banner the page connected to)
 */
export async function reconnectAfterFlash(
  app: App,
  connectionId: string,
  result: FlashResult,
  job: FlashJob,
  wasConnected: boolean,
): Promise<string | undefined> {
  if (result.ok && job.arm3r) {
    // The errors shown before (no banner: install the firmware) are answered now.
    app.dismissErrors();
    await app.connect(connectionId);
    const fw = app.state.link.firmware;
    return fw
      ? `Connected: the board says ${fw.name} ${fw.version} (protocol ${fw.protocol}).`
      : `The page could not connect to it afterwards: ${app.state.link.message ?? 'no banner came'}.`;
  }
  if (!result.ok && wasConnected && NOTHING_WRITTEN.has(result.failure.kind)) await app.connect(connectionId);
  return undefined;
}
