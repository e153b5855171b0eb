/**
 * CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, no reflection, no final XOR.
 * The checksum of every protocol line in both directions (docs/protocol.md section 2);
 * crc16('123456789') = 0x29B1. Characters are taken as bytes (the protocol is ASCII).
 */
export function crc16(text: string): number {
  let c = 0xffff;
  for (let i = 0; i < text.length; i++) {
    c ^= (text.charCodeAt(i) & 0xff) << 8;
    for (let b = 0; b < 8; b++) c = c & 0x8000 ? ((c << 1) ^ 0x1021) & 0xffff : (c << 1) & 0xffff;
  }
  return c;
}

/** Four upper-case hex digits, as the protocol writes a CRC. */
export const hex4 = (v: number): string => v.toString(16).toUpperCase().padStart(4, '0');

/** `text*XXXX`: text with its CRC appended. */
export const withCrc = (text: string): string => `${text}*${hex4(crc16(text))}`;
