import { describe, expect, it } from 'vitest';
import { HexFormatError, parseIntelHex, toProgramWords } from './hex';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';

/** A record with its checksum computed. */
function rec(count: number, addr: number, type: number, data: number[]): string {
  const bytes = [count, addr >> 8, addr & 0xff, type, ...data];
  const sum = (0x100 - (bytes.reduce((a, b) => a + b, 0) & 0xff)) & 0xff;
  return ':' + [...bytes, sum].map((b) => b.toString(16).toUpperCase().padStart(2, '0')).join('');
}
const EOF = ':00000001FF';

describe('parseIntelHex', () => {
  it('places data records, erased bytes are 0xFF, and reports the end', () => {
    const img = parseIntelHex([rec(4, 0x0010, 0, [1, 2, 3, 4]), EOF].join('\n'), 64);
    expect(Array.from(img.bytes.subarray(0x0e, 0x16))).toEqual([0xff, 0xff, 1, 2, 3, 4, 0xff, 0xff]);
    expect(img.end).toBe(0x14);
  });

  it('applies extended linear (04) and segment (02) addresses, above 64 kB as on the 2560', () => {
    const text = [
      rec(2, 0, 4, [0x00, 0x01]),
      rec(2, 0x0004, 0, [0xaa, 0xbb]),
      rec(2, 0, 2, [0x20, 0x00]),
      rec(1, 1, 0, [0xcc]),
      EOF,
    ].join('\r\n');
    const img = parseIntelHex(text);
    expect(img.bytes[0x10004]).toBe(0xaa);
    expect(img.bytes[0x10005]).toBe(0xbb);
    expect(img.bytes[0x20001]).toBe(0xcc);
    expect(img.end).toBe(0x20002);
  });

  it('rejects a bad checksum, naming the line and the right value', () => {
    const good = rec(1, 0, 0, [0x42]);
    const bad = good.slice(0, -2) + '00';
    expect(() => parseIntelHex(`${bad}\n${EOF}`)).toThrow(HexFormatError);
    expect(() => parseIntelHex(`${bad}\n${EOF}`)).toThrow(/line 1: checksum 00 is wrong \(expected BD\)/);
  });

  it('rejects a missing end record, a missing colon, a short record and data past the flash', () => {
    expect(() => parseIntelHex(rec(1, 0, 0, [1]))).toThrow(/without an end-of-file record/);
    expect(() => parseIntelHex(`x${rec(1, 0, 0, [1]).slice(1)}\n${EOF}`)).toThrow(/starts with ':'/);
    expect(() => parseIntelHex(`:0100000001\n${EOF}`)).toThrow(/says 1 data bytes but holds 0/);
    expect(() => parseIntelHex(`${rec(4, 62, 0, [1, 2, 3, 4])}\n${EOF}`, 64)).toThrow(
      /runs past the 64-byte flash/,
    );
    expect(() => parseIntelHex(`${EOF}\n${rec(1, 0, 0, [1])}`)).toThrow(/after the end-of-file/);
  });

  it('loads an avr-gcc build: the reset vector is a JMP, words are little-endian', () => {
    const img = parseIntelHex(buildFixture('uart_echo'));
    const words = toProgramWords(img);
    expect(words.length).toBe(0x20000);
    // JMP k is 1001 010k kkkk 110k: first word 0x940C for k < 64 k words.
    expect(words[0]).toBe(0x940c);
    expect(img.end).toBeGreaterThan(0xe4); // past the 57 vectors x 4 bytes
    expect(img.end).toBeLessThan(2048);
  });
});
