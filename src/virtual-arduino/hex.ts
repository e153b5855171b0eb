/**
 * Intel HEX (what avr-objcopy -O ihex writes, and what avrdude flashes) to a flash image.
 *
 * avr8js does not ship a loader (its demo has one; the package does not export it), so this is
 * ours. A record is `:LLAAAATT<data>CC`: LL data bytes at address AAAA, record type TT, and a
 * checksum CC that makes the bytes of the record sum to 0 mod 256. Types handled: 00 data,
 * 01 end of file, 02 extended segment address (base = value x 16), 04 extended linear address
 * (base = value << 16); 03 and 05 (start address) carry no flash content and are skipped.
 * Errors name the line and what was expected.
 */

export class HexFormatError extends Error {
  constructor(
    readonly line: number,
    message: string,
  ) {
    super(`Intel HEX line ${line}: ${message}`);
    this.name = 'HexFormatError';
  }
}

export interface FlashImage {
  /** The flash contents, erased bytes 0xFF, `size` bytes long. */
  readonly bytes: Uint8Array;
  /** One past the highest address written: the program's size in bytes. */
  readonly end: number;
}

/**
 * Parses Intel HEX text into a flash image of `size` bytes (default: the Mega's 256 kB).
 * Throws HexFormatError for a malformed record, a bad checksum, data past `size`, or a file
 * without its end-of-file record.
 */
export function parseIntelHex(text: string, size = 0x40000): FlashImage {
  const bytes = new Uint8Array(size).fill(0xff);
  let base = 0;
  let end = 0;
  let sawEof = false;
  const lines = text.split(/\r?\n/);
  for (let i = 0; i < lines.length; i++) {
    const n = i + 1;
    const line = lines[i]!.trim();
    if (line === '') continue;
    if (sawEof) throw new HexFormatError(n, 'data after the end-of-file record (:00000001FF)');
    if (line[0] !== ':') throw new HexFormatError(n, `a record starts with ':', got '${line.slice(0, 10)}'`);
    const hex = line.slice(1);
    if (hex.length < 10 || hex.length % 2 !== 0 || !/^[0-9A-Fa-f]+$/.test(hex)) {
      throw new HexFormatError(n, 'a record is an even number (at least 10) of hex digits after the colon');
    }
    const rec = new Uint8Array(hex.length / 2);
    for (let k = 0; k < rec.length; k++) rec[k] = parseInt(hex.slice(2 * k, 2 * k + 2), 16);
    const count = rec[0]!;
    if (rec.length !== count + 5) {
      throw new HexFormatError(n, `record says ${count} data bytes but holds ${rec.length - 5}`);
    }
    const sum = rec.reduce((a, b) => a + b, 0) & 0xff;
    if (sum !== 0) {
      const expected = (rec[rec.length - 1]! - sum) & 0xff;
      throw new HexFormatError(
        n,
        `checksum ${hex.slice(-2)} is wrong (expected ${expected.toString(16).toUpperCase().padStart(2, '0')})`,
      );
    }
    const addr = (rec[1]! << 8) | rec[2]!;
    const type = rec[3]!;
    const data = rec.subarray(4, 4 + count);
    switch (type) {
      case 0x00: {
        const at = base + addr;
        if (at + count > size) {
          throw new HexFormatError(n, `data at 0x${at.toString(16)} runs past the ${size}-byte flash`);
        }
        bytes.set(data, at);
        end = Math.max(end, at + count);
        break;
      }
      case 0x01:
        sawEof = true;
        break;
      case 0x02:
        if (count !== 2) throw new HexFormatError(n, 'an extended segment address record has 2 data bytes');
        base = ((data[0]! << 8) | data[1]!) << 4;
        break;
      case 0x04:
        if (count !== 2) throw new HexFormatError(n, 'an extended linear address record has 2 data bytes');
        base = ((data[0]! << 8) | data[1]!) * 0x10000;
        break;
      case 0x03:
      case 0x05:
        break;
      default:
        throw new HexFormatError(n, `record type ${type} is not one of 00, 01, 02, 03, 04, 05`);
    }
  }
  if (!sawEof)
    throw new HexFormatError(lines.length, 'the file ends without an end-of-file record (:00000001FF)');
  return { bytes, end };
}

/** The flash image as avr8js wants it: 16-bit little-endian words. */
export function toProgramWords(image: FlashImage): Uint16Array {
  const words = new Uint16Array(image.bytes.length >> 1);
  new Uint8Array(words.buffer).set(image.bytes.subarray(0, words.length * 2));
  return words;
}
