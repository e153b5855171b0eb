/**
 * How a flash can fail, each with the words the user reads and what state the board is left in.
 *
 * The Mega's bootloader lives in the boot section (0x3E000..0x3FFFF), which the lock bits Arduino
 * sets (BLB1 mode 3) protect from its own writes: whatever goes wrong while flashing, the
 * bootloader is intact and runs first after the next reset, so every failure here can be retried.
 */

export type FailureKind =
  /** The image is not Intel HEX, is empty, or does not fit the application section. */
  | 'image'
  /** Nothing answered as an STK500v2 bootloader (not a Mega, the wrong port, no bootloader). */
  | 'no-bootloader'
  /** A bootloader answered, on another chip. */
  | 'wrong-chip'
  /** The port closed mid-way (the cable came out). */
  | 'unplugged'
  /** The port stopped taking bytes: a write did not finish in its time (a wedged adapter or driver). */
  | 'stalled'
  /** The bootloader answered, then stopped answering (after retries and resets). */
  | 'no-answer'
  /** The bootloader refused a command (a status other than OK). */
  | 'refused'
  /** What was read back differs from the image (after a second write). */
  | 'verify'
  /** The user cancelled. */
  | 'cancelled';

export interface FlashFailure {
  readonly kind: FailureKind;
  /** What happened and what to do, in plain words. */
  readonly message: string;
  /** The flash address at fault (verify: the first byte that differs), when there is one. */
  readonly address?: number;
}

export const hexAddress = (a: number) => '0x' + a.toString(16).toUpperCase().padStart(5, '0');

/** Where the flash got to, in words for a message. */
export function whereItStopped(
  phase: 'start' | 'write' | 'verify' | 'leave',
  page: number,
  pages: number,
): string {
  switch (phase) {
    case 'start':
      return 'before anything was written';
    case 'write':
      return `while writing page ${page + 1} of ${pages}: the program on the board is incomplete`;
    case 'verify':
      return `while checking page ${page + 1} of ${pages}: the program was written but not fully verified`;
    case 'leave':
      return 'after the program was written and verified';
  }
}

export const BOOTLOADER_INTACT =
  'Its bootloader is intact (flash writes never reach its boot section), so installing again works';
