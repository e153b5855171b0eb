/**
 * Intel HEX (what avr-objcopy -O ihex and the Arduino IDE write, what avrdude flashes) to a flash
 * image, bounded for input from a user's file.
 *
 * A record is `:LLAAAATT<data>CC`: LL data bytes at address AAAA, record type TT, and a checksum
 * CC that makes the bytes of the record sum to 0 mod 256. Types: 00 data, 01 end of file,
 * 02 extended segment address (base = value x 16), 04 extended linear address (base = value x
 * 65536); 03 and 05 (start address) carry no flash content and are skipped.
 *
 * Limits, each refused with a message naming the line: the text's length (`maxChars`), the
 * number of records, a line's length (a record holds at most 255 data bytes), every address
 * inside [0, `limit`) (for flashing, the Mega 2560's application section), no byte written twice.
 * Lines end in LF, CRLF or a lone CR (old Mac tools, some editors), and a UTF-8 byte-order
 * mark at the start is skipped. One pass over the text (each character is looked at a bounded
 * number of times), so the cost is linear in its length.
 */

export class HexFormatError extends Error {
  constructor(
    /** 1-based line number (0 when the whole file is at fault). */
    readonly line: number,
    message: string,
  ) {
    super(line > 0 ? `Intel HEX line ${line}: ${message}` : `Intel HEX: ${message}`);
    this.name = 'HexFormatError';
  }
}

export interface FlashImage {
  /** The flash contents, erased bytes 0xFF, `limit` bytes long. */
  readonly bytes: Uint8Array;
  /** One past the highest address written: the program's size in bytes. */
  readonly end: number;
  /** The lowest address written. */
  readonly start: number;
}

export interface HexLimits {
  /** Addresses must lie in [0, limit) (default: the Mega's 256 kB of flash). */
  readonly limit?: number;
  /** What the region is called in messages (default "the 262144-byte flash"). */
  readonly region?: string;
  /** Longest text accepted, in characters (default 4 MiB). */
  readonly maxChars?: number;
  /** Most records accepted (default 300,000: a full 2560 in 1-byte records, and then some). */
  readonly maxRecords?: number;
}

/** The longest record: colon, count, address, type, 255 data bytes, checksum = 521 characters. */
const MAX_RECORD_CHARS = 1 + 2 * (1 + 2 + 1 + 255 + 1);

const hex = (n: number, digits = 0) => '0x' + n.toString(16).toUpperCase().padStart(digits, '0');

/** Value of hex digit `c` (a char code), or -1. */
function nibble(c: number): number {
  if (c >= 48 && c <= 57) return c - 48;
  if (c >= 65 && c <= 70) return c - 55;
  if (c >= 97 && c <= 102) return c - 87;
  return -1;
}

/** A whitespace character allowed around a record (space, tab). */
const isBlank = (c: number) => c === 32 || c === 9;

/** U+FEFF, the byte-order mark a UTF-8 file may start with (read as UTF-8 or as Latin-1). */
const BOM = '\ufeff';
const BOM_LATIN1 = '\u00ef\u00bb\u00bf';

export function parseIntelHex(text: string, limits: HexLimits = {}): FlashImage {
  const limit = limits.limit ?? 0x40000;
  const region = limits.region ?? `the ${limit}-byte flash`;
  const maxChars = limits.maxChars ?? 4 * 1024 * 1024;
  const maxRecords = limits.maxRecords ?? 300_000;
  if (text.length > maxChars) {
    throw new HexFormatError(
      0,
      `the file is ${text.length.toLocaleString('en')} characters; an image for ${region} is at most ${maxChars.toLocaleString('en')}`,
    );
  }
  const bytes = new Uint8Array(limit).fill(0xff);
  const written = new Uint8Array(limit);
  const rec = new Uint8Array(260);
  let base = 0;
  let start = Infinity;
  let end = 0;
  let records = 0;
  let sawEof = false;
  let line = 0;
  let pos = text.startsWith(BOM) ? BOM.length : text.startsWith(BOM_LATIN1) ? BOM_LATIN1.length : 0;
  while (pos <= text.length) {
    // The line runs to the next CR or LF (a CR directly followed by LF ends it as one).
    let nl = pos;
    while (nl < text.length) {
      const c = text.charCodeAt(nl);
      if (c === 10 || c === 13) break;
      nl++;
    }
    line++;
    // Trim blanks at both ends without copying the line.
    let a = pos;
    let b = nl;
    pos = nl + (text.charCodeAt(nl) === 13 && text.charCodeAt(nl + 1) === 10 ? 2 : 1);
    while (a < b && isBlank(text.charCodeAt(a))) a++;
    while (b > a && isBlank(text.charCodeAt(b - 1))) b--;
    if (a === b) continue;
    if (sawEof) throw new HexFormatError(line, 'data after the end-of-file record (:00000001FF)');
    if (++records > maxRecords) {
      throw new HexFormatError(line, `more than ${maxRecords.toLocaleString('en')} records`);
    }
    if (text.charCodeAt(a) !== 58) {
      throw new HexFormatError(
        line,
        `a record starts with ':', got '${text.slice(a, Math.min(b, a + 10))}' (is this an Intel HEX file?)`,
      );
    }
    const digits = b - a - 1;
    if (digits > MAX_RECORD_CHARS - 1) {
      throw new HexFormatError(
        line,
        `the record is ${digits + 1} characters; one is at most ${MAX_RECORD_CHARS}`,
      );
    }
    if (digits < 10 || digits % 2 !== 0) {
      throw new HexFormatError(
        line,
        'a record is an even number (at least 10) of hex digits after the colon',
      );
    }
    const n = digits / 2;
    let sum = 0;
    for (let k = 0; k < n; k++) {
      const hi = nibble(text.charCodeAt(a + 1 + 2 * k));
      const lo = nibble(text.charCodeAt(a + 2 + 2 * k));
      if (hi < 0 || lo < 0) {
        throw new HexFormatError(line, `'${text.slice(a + 1 + 2 * k, a + 3 + 2 * k)}' is not a hex byte`);
      }
      rec[k] = (hi << 4) | lo;
      sum += rec[k]!;
    }
    const count = rec[0]!;
    if (n !== count + 5) throw new HexFormatError(line, `record says ${count} data bytes but holds ${n - 5}`);
    if ((sum & 0xff) !== 0) {
      const expected = (rec[n - 1]! - sum) & 0xff;
      throw new HexFormatError(
        line,
        `checksum ${text.slice(b - 2, b).toUpperCase()} is wrong (expected ${expected.toString(16).toUpperCase().padStart(2, '0')})`,
      );
    }
    const addr = (rec[1]! << 8) | rec[2]!;
    const type = rec[3]!;
    switch (type) {
      case 0x00: {
        const at = base + addr;
        if (count === 0) break;
        if (at + count > limit) {
          throw new HexFormatError(
            line,
            `data at ${hex(at, 5)}..${hex(at + count - 1, 5)} runs past ${region} (which ends at ${hex(limit - 1, 5)})`,
          );
        }
        for (let k = 0; k < count; k++) {
          if (written[at + k]) {
            throw new HexFormatError(
              line,
              `data at ${hex(at + k, 5)} was already given by an earlier record`,
            );
          }
          written[at + k] = 1;
          bytes[at + k] = rec[4 + k]!;
        }
        start = Math.min(start, at);
        end = Math.max(end, at + count);
        break;
      }
      case 0x01:
        sawEof = true;
        break;
      case 0x02:
        if (count !== 2)
          throw new HexFormatError(line, 'an extended segment address record has 2 data bytes');
        base = ((rec[4]! << 8) | rec[5]!) * 16;
        break;
      case 0x04:
        if (count !== 2) throw new HexFormatError(line, 'an extended linear address record has 2 data bytes');
        base = ((rec[4]! << 8) | rec[5]!) * 0x10000;
        break;
      case 0x03:
      case 0x05:
        break;
      default:
        throw new HexFormatError(line, `record type ${hex(type, 2)} is not one of 00, 01, 02, 03, 04, 05`);
    }
  }
  if (!sawEof) throw new HexFormatError(line, 'the file ends without an end-of-file record (:00000001FF)');
  if (end === 0) throw new HexFormatError(0, 'the file holds no data records');
  return { bytes, end, start };
}
