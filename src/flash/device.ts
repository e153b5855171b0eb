/**
 * The chip the flasher writes, and the chips it may meet instead.
 *
 * ATmega2560 (datasheet 2549Q, sections 29.5 and 30.6): 256 kB of flash in 1024 pages of 256
 * bytes (128 words); the Arduino Mega's fuses give an 8 kB boot section at 0x3E000..0x3FFFF with
 * the boot reset vector at its start (BOOTSZ = 00, BOOTRST programmed), so the application
 * section a bootloader may write is 0x00000..0x3DFFF: 253,952 bytes, 992 pages. Signature
 * 1E 98 01.
 */

export interface ChipGeometry {
  readonly name: string;
  readonly signature: readonly [number, number, number];
  /** Flash page size in bytes. */
  readonly pageBytes: number;
  /** Bytes a bootloader may write, from address 0 (the application section). */
  readonly appBytes: number;
  /** Whether load-address needs its extended bit (flash above 64 k words). */
  readonly extendedAddress: boolean;
}

export const ATMEGA2560: ChipGeometry = {
  name: 'ATmega2560',
  signature: [0x1e, 0x98, 0x01],
  pageBytes: 256,
  appBytes: 0x3e000,
  extendedAddress: true,
};

/** Signatures of AVRs an Arduino user is likely to have plugged in instead, with the board. */
const KNOWN: readonly { readonly sig: number; readonly chip: string; readonly board: string | null }[] = [
  { sig: 0x1e9801, chip: 'ATmega2560', board: 'a Mega 2560' },
  { sig: 0x1e9703, chip: 'ATmega1280', board: 'an older Mega' },
  { sig: 0x1e9802, chip: 'ATmega2561', board: null },
  { sig: 0x1e950f, chip: 'ATmega328P', board: 'an Uno or a Nano' },
  { sig: 0x1e9514, chip: 'ATmega328', board: 'an Uno clone' },
  { sig: 0x1e9406, chip: 'ATmega168', board: 'an old Diecimila or Nano' },
  { sig: 0x1e9587, chip: 'ATmega32U4', board: 'a Leonardo or a Micro' },
  { sig: 0x1e9705, chip: 'ATmega1284P', board: null },
  { sig: 0x1e9609, chip: 'ATmega644', board: null },
  { sig: 0x1e960a, chip: 'ATmega644P', board: null },
  { sig: 0x1e9702, chip: 'ATmega128', board: null },
];

const hex2 = (b: number) => b.toString(16).toUpperCase().padStart(2, '0');

/** "ATmega328P (an Uno or a Nano?)" or "an unknown chip (signature 1E 95 99)". */
export function describeSignature(sig: readonly number[]): string {
  const value = ((sig[0] ?? 0) << 16) | ((sig[1] ?? 0) << 8) | (sig[2] ?? 0);
  const known = KNOWN.find((k) => k.sig === value);
  const hex = sig.map(hex2).join(' ');
  if (!known) return `an unknown chip (signature ${hex})`;
  return known.board ? `an ${known.chip} (${known.board}?)` : `an ${known.chip} (signature ${hex})`;
}

export function sameSignature(a: readonly number[], b: readonly number[]): boolean {
  return a.length === b.length && a.every((x, i) => x === b[i]);
}
