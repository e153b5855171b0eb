import { describe, expect, it } from 'vitest';
import { HexFormatError, parseIntelHex } from './intel-hex';
import { imageBytes } from './flash';
import { ATMEGA2560 } from './device';

/** A record with its checksum computed. */
function rec(count: number, addr: number, type: number, data: number[]): string {
  const bytes = [count, addr >> 8, addr & 0xff, type, ...data];
  const sum = (0x100 - (bytes.reduce((a, b) => a + b, 0) & 0xff)) & 0xff;
  return ':' + [...bytes, sum].map((b) => b.toString(16).toUpperCase().padStart(2, '0')).join('');
}
const EOF = ':00000001FF';
const app = { limit: ATMEGA2560.appBytes, region: "the Mega 2560's application section" };

describe('parseIntelHex (bounded)', () => {
  it('places data, reports start and end, accepts CRLF, blanks and lower case', () => {
    const text = [
      '',
      rec(2, 0x0100, 0, [0xab, 0xcd]).toLowerCase() + '  ',
      rec(1, 0x0010, 0, [7]),
      EOF,
      '',
    ].join('\r\n');
    const img = parseIntelHex(text, { limit: 0x200 });
    expect(img.start).toBe(0x10);
    expect(img.end).toBe(0x102);
    expect([img.bytes[0x10], img.bytes[0x100], img.bytes[0x101], img.bytes[0x11]]).toEqual([
      7, 0xab, 0xcd, 0xff,
    ]);
  });

  it('accepts lines ended by a lone CR (old Mac tools) and by a mix, counting lines the same', () => {
    const records = [rec(2, 0x0100, 0, [0xab, 0xcd]), rec(1, 0x0010, 0, [7]), EOF];
    for (const text of [
      records.join('\r'),
      records.join('\r') + '\r',
      `${records[0]}\r${records[1]}\n${records[2]}\r\n`,
    ]) {
      const img = parseIntelHex(text, { limit: 0x200 });
      expect([img.start, img.end, img.bytes[0x10], img.bytes[0x101]]).toEqual([0x10, 0x102, 7, 0xcd]);
    }
    // Line numbers count CR, LF and CRLF each as one line end (and a CRLF not as two).
    const bad = [rec(1, 0, 0, [1]), '', ':0100000G42BD', EOF];
    expect(() => parseIntelHex(bad.join('\r'), app)).toThrow(/^Intel HEX line 3: '0G' is not a hex byte$/);
    expect(() => parseIntelHex(bad.join('\r\n'), app)).toThrow(/^Intel HEX line 3: /);
  });

  it('skips a UTF-8 byte-order mark at the start (as text, or as its three bytes read as Latin-1)', () => {
    const text = [rec(1, 0x0003, 0, [9]), EOF].join('\r\n');
    expect(parseIntelHex('\ufeff' + text, app).bytes[3]).toBe(9);
    expect(parseIntelHex('\u00ef\u00bb\u00bf' + text, app).bytes[3]).toBe(9);
    // Only at the start: inside the file it is not a record.
    expect(() => parseIntelHex(`${rec(1, 0, 0, [1])}\n\ufeff${EOF}`, app)).toThrow(
      /line 2: a record starts with ':'/,
    );
  });

  it('stays linear on a file of CRs and on one long line (no rescanning per line)', () => {
    // 4 MiB of lone CRs: 4 million empty lines, one pass.
    expect(() => parseIntelHex('\r'.repeat(4 * 1024 * 1024 - 20) + EOF)).toThrow(/holds no data records/);
    expect(() => parseIntelHex(':' + '0'.repeat(4 * 1024 * 1024 - 2))).toThrow(
      /the record is 4194303 characters/,
    );
  });

  it('refuses data in the boot section, naming the line and the section', () => {
    const text = [rec(2, 0, 2, [0x30, 0x00]), rec(4, 0xe000, 0, [1, 2, 3, 4]), EOF].join('\n');
    expect(() => parseIntelHex(text, app)).toThrow(
      "Intel HEX line 2: data at 0x3E000..0x3E003 runs past the Mega 2560's application section (which ends at 0x3DFFF)",
    );
    // The last byte of the application section is fine.
    const last = [rec(2, 0, 4, [0x00, 0x03]), rec(2, 0xdffe, 0, [1, 2]), EOF].join('\n');
    expect(parseIntelHex(last, app).end).toBe(0x3e000);
  });

  it.each([
    [
      'not HEX at all',
      'hello world\n',
      /line 1: a record starts with ':', got 'hello worl' \(is this an Intel HEX file\?\)/,
    ],
    ['a bad digit', `:0100000G42BD\n${EOF}`, /line 1: '0G' is not a hex byte/],
    ['an odd length', `:010000004\n${EOF}`, /line 1: a record is an even number/],
    ['a wrong count', `:0200000042BC\n${EOF}`, /line 1: record says 2 data bytes but holds 1/],
    [
      'a wrong checksum',
      `${rec(1, 0, 0, [0x42]).slice(0, -2)}00\n${EOF}`,
      /line 1: checksum 00 is wrong \(expected BD\)/,
    ],
    ['an unknown type', `${rec(0, 0, 6, [])}\n${EOF}`, /line 1: record type 0x06 is not one of/],
    [
      'a short address record',
      `${rec(1, 0, 4, [1])}\n${EOF}`,
      /line 1: an extended linear address record has 2 data bytes/,
    ],
    ['no end record', rec(1, 0, 0, [1]), /line 1: the file ends without an end-of-file record/],
    ['data after the end', `${EOF}\n${rec(1, 0, 0, [1])}`, /line 2: data after the end-of-file record/],
    ['no data', `${EOF}\n`, /Intel HEX: the file holds no data records/],
    [
      'a byte given twice',
      `${rec(2, 0, 0, [1, 2])}\n${rec(1, 1, 0, [3])}\n${EOF}`,
      /line 2: data at 0x00001 was already given/,
    ],
    [
      'an overlong line',
      `:${'0'.repeat(600)}\n${EOF}`,
      /line 1: the record is 601 characters; one is at most 521/,
    ],
  ])('refuses %s with a message naming the line', (_name, text, message) => {
    expect(() => parseIntelHex(text, app)).toThrow(HexFormatError);
    expect(() => parseIntelHex(text, app)).toThrow(message);
  });

  it('refuses a file past its size and record limits before parsing it', () => {
    expect(() => parseIntelHex('x'.repeat(101), { maxChars: 100 })).toThrow(
      /Intel HEX: the file is 101 characters; an image for the 262144-byte flash is at most 100/,
    );
    const many = Array.from({ length: 11 }, (_, i) => rec(1, i, 0, [i])).join('\n') + `\n${EOF}`;
    expect(() => parseIntelHex(many, { maxRecords: 10 })).toThrow(/line 11: more than 10 records/);
  });

  it('accepts a file at the size limit and the largest image (the whole application section)', () => {
    expect(() => parseIntelHex('\n'.repeat(4 * 1024 * 1024 - 20) + EOF)).toThrow(/holds no data records/);
    const lines: string[] = [];
    for (let a = 0; a < 0x3e000; a += 16) {
      if (a % 0x10000 === 0) lines.push(rec(2, 0, 4, [0, a >> 16]));
      lines.push(rec(16, a & 0xffff, 0, new Array<number>(16).fill(a & 0xff)));
    }
    lines.push(EOF);
    expect(parseIntelHex(lines.join('\n'), app).end).toBe(0x3e000);
  });
});

describe('imageBytes (what flashImage takes)', () => {
  it('turns HEX text into the bytes from address 0 to its end', () => {
    const b = imageBytes([rec(2, 4, 0, [9, 8]), EOF].join('\n'), ATMEGA2560);
    expect(Array.from(b as Uint8Array)).toEqual([0xff, 0xff, 0xff, 0xff, 9, 8]);
  });

  it('says what is wrong with a file that is not an image, and hints at an IDE export with the bootloader', () => {
    expect(imageBytes('PK\u0003\u0004', ATMEGA2560)).toMatchObject({
      kind: 'image',
      message: expect.stringMatching(
        /^This is not an image Arm3R can install: Intel HEX line 1: a record starts with ':'/,
      ),
    });
    const withBoot = [rec(2, 0, 0, [1, 2]), rec(2, 0, 4, [0, 3]), rec(2, 0xe000, 0, [1, 2]), EOF].join('\n');
    expect(imageBytes(withBoot, ATMEGA2560)).toMatchObject({
      kind: 'image',
      message: expect.stringMatching(
        /runs past the ATmega2560's application section \(253,952 bytes\).*“with_bootloader”/,
      ),
    });
  });

  it('takes raw bytes that fit, and refuses empty or oversized ones', () => {
    expect(imageBytes(new Uint8Array(10), ATMEGA2560)).toBeInstanceOf(Uint8Array);
    expect(imageBytes(new Uint8Array(0), ATMEGA2560)).toMatchObject({
      kind: 'image',
      message: 'The image is empty.',
    });
    expect(imageBytes(new Uint8Array(0x3e001), ATMEGA2560)).toMatchObject({
      kind: 'image',
      message:
        "The image is 253,953 bytes; it does not fit the ATmega2560's application section (253,952 bytes).",
    });
  });
});
