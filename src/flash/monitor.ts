/**
 * Keeping the stock Mega bootloader's `!!!` monitor shut, on images of any content.
 *
 * stk500boot.c (main loop, `#ifdef ENABLE_MONITOR`, always on for the ATmega2560) does this for
 * every byte it reads, before it parses it:
 *
 *   rcvdCharCntr++;                                   // unsigned int: 16 bits on the AVR
 *   if ((c == '!') && (rcvdCharCntr < 10)) {
 *     if (++exPointCntr == 3) { RunMonitor(); ... }  // leaves programming for a text monitor
 *   } else exPointCntr = 0;
 *
 * `rcvdCharCntr` starts at 0 when the bootloader starts (a reset) and is never cleared, so after
 * the k-th byte received since the reset it holds k mod 65536: the check is open for the ten
 * bytes k = 65536 m + 0..9, for every m (for m = 0 only k = 1..9), and any other byte, or any
 * byte outside those ten, sets `exPointCntr` back to 0. So the monitor starts exactly when three
 * consecutive bytes among those ten are `!` (0x21). A page write carries 256 image bytes in a row,
 * so an image with `!!!` in the page that is on the wire when the 65,536th byte goes out stops
 * the flash there (a 70 kB image of `!`: at page 241), with nothing a resend can change: every
 * attempt after a reset meets the same byte at the same count.
 *
 * Between messages the bootloader is looking for a message start (0x1B) and skips every other
 * byte (it still counts it). So we never let a message's bytes sit where the window can be: any
 * message that would overlap it goes out behind zeros that fill it (zeros never start a message
 * and are not `!`). The window's place in our stream is known up to how many of our bytes the
 * bootloader did not receive (it may have come up part-way through the sign-ons before the one
 * it answered: `unsure`) or received from before its reset (still on the wire when we reset:
 * `early`), and a margin for what we cannot see; the zeros cover all of it. The first window
 * (m = 0) holds only sign-on and identification, which have no `!!!`.
 *
 * The cost is at most one message plus the window's spread (under 330 bytes, about 28 ms at
 * 115200 baud) per 65,536 bytes sent; images under about 60 kB never reach a window.
 */

/** The monitor's counter wraps here (16 bits). */
export const MONITOR_PERIOD = 0x10000;
/** Counter values 0..9 (after its increment) let `!` count toward the three. */
export const MONITOR_WINDOW = 10;
/** Bytes of margin either side for bytes we cannot account for (noise at a reset). */
export const MONITOR_MARGIN = 16;

/** The bootloader's count, as far as the host can know it. */
export interface MonitorCount {
  /** Bytes written since the board's last reset (or since the port opened, without one). */
  readonly sent: number;
  /** Of those, how many the bootloader may not have received (it counts that many fewer). */
  readonly unsure: number;
  /** Bytes it may have received from before its reset (it counts that many more). */
  readonly early: number;
}

/**
 * How many zeros to send before a message of `length` bytes so that none of its bytes can reach
 * the bootloader while its monitor check is open (0 almost always).
 */
export function monitorPadding(count: MonitorCount, length: number): number {
  const first = count.sent + 1;
  const last = count.sent + length;
  // Our byte at position q is the bootloader's byte q - lost, lost in [-early, unsure]: the window
  // 65536 m + 0..9 can be at any of our positions from 65536 m - early to 65536 m + 9 + unsure.
  const before = count.early + MONITOR_MARGIN;
  const after = MONITOR_WINDOW - 1 + count.unsure + MONITOR_MARGIN;
  const mFrom = Math.max(1, Math.floor((first - after) / MONITOR_PERIOD));
  const mTo = Math.floor((last + before) / MONITOR_PERIOD);
  for (let m = mFrom; m <= mTo; m++) {
    const lo = m * MONITOR_PERIOD - before;
    const hi = m * MONITOR_PERIOD + after;
    if (last >= lo && first <= hi) return hi - count.sent;
  }
  return 0;
}

/**
 * The stock bootloader's monitor check on a stream, byte for byte (for tests and tools): the
 * index in `bytes` of the byte that would start the monitor, or -1. `counter` is its count before
 * the first byte (bytes it received since its reset).
 */
export function monitorTrigger(bytes: Uint8Array, counter = 0): number {
  let c = counter & 0xffff;
  let run = 0;
  for (let i = 0; i < bytes.length; i++) {
    c = (c + 1) & 0xffff;
    if (bytes[i] === 0x21 && c < MONITOR_WINDOW) {
      if (++run === 3) return i;
    } else run = 0;
  }
  return -1;
}
