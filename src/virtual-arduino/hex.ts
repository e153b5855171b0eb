/**
 * Intel HEX to the Virtual Arduino's flash: the flasher's bounded parser (src/flash/intel-hex.ts),
 * over the whole 256 kB by default, and the image as avr8js wants it.
 */
import { parseIntelHex as parseBounded, type FlashImage } from '../flash/intel-hex';

export { HexFormatError, type FlashImage } from '../flash/intel-hex';

/**
 * Parses Intel HEX text into a flash image of `size` bytes (default: the Mega's 256 kB), erased
 * bytes 0xFF. Throws HexFormatError (naming the line) for anything malformed or past `size`.
 */
export function parseIntelHex(text: string, size = 0x40000): FlashImage {
  return parseBounded(text, { limit: size });
}

/** The flash image as avr8js wants it: 16-bit little-endian words. */
export function toProgramWords(image: FlashImage): Uint16Array {
  const words = new Uint16Array(image.bytes.length >> 1);
  new Uint8Array(words.buffer).set(image.bytes.subarray(0, words.length * 2));
  return words;
}
