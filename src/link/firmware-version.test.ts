import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseIntelHex } from '../flash';
import { compareVersions, describeHandshake, handshake, imageFirmware } from './firmware-version';

const shipped = readFileSync(new URL('../../web/public/firmware/arm3r.hex', import.meta.url), 'utf8');
const config = readFileSync(new URL('../../firmware/arm3r/config.h', import.meta.url), 'utf8');
const bytes = (s: string) => Uint8Array.from(s, (c) => c.charCodeAt(0));

describe('the firmware version in an image', () => {
  it('the shipped image carries config.h’s version and protocol in its banner string', () => {
    const img = parseIntelHex(shipped);
    const version = /#define ARM3R_VERSION "([^"]+)"/.exec(config)![1];
    const protocol = Number(/#define ARM3R_PROTOCOL (\d+)/.exec(config)![1]);
    expect(imageFirmware(img.bytes.subarray(0, img.end))).toEqual({ name: 'Arm3R', version, protocol });
  });

  it('a program without the banner has none; a false start and non-text bytes are skipped', () => {
    expect(imageFirmware(bytes('blink\0\x01\x02'))).toBeNull();
    expect(imageFirmware(bytes('Arm3R \x01junk\0Arm3R 2.3.4 proto:7 caps:x\0'))).toEqual({
      name: 'Arm3R',
      version: '2.3.4',
      protocol: 7,
    });
    expect(imageFirmware(bytes('Arm3R ' + 'x'.repeat(10_000)))).toBeNull(); // no end: read at most 256
  });
});

describe('comparing versions', () => {
  it('field by field as numbers; missing fields are 0; anything else is not comparable', () => {
    expect(compareVersions('0.1.0', '0.1.0')).toBe(0);
    expect(compareVersions('0.1', '0.1.0')).toBe(0);
    expect(compareVersions('0.1.9', '0.1.10')).toBe(-1);
    expect(compareVersions('1.0.0', '0.9.9')).toBe(1);
    expect(compareVersions('0.2.0-beta', '0.1.0')).toBeNull();
    expect(compareVersions('', '0.1.0')).toBeNull();
  });

  const page = { name: 'Arm3R', version: '0.2.0', protocol: 1 };
  it('same, older, newer, by version and by protocol first', () => {
    expect(handshake({ name: 'Arm3R', version: '0.2.0', protocol: 1 }, page).kind).toBe('same');
    expect(handshake({ name: 'Arm3R', version: '0.1.0', protocol: 1 }, page)).toMatchObject({
      kind: 'older',
      usable: true,
    });
    expect(handshake({ name: 'Arm3R', version: '0.3.0', protocol: 1 }, page)).toMatchObject({
      kind: 'newer',
      usable: true,
    });
    // A different protocol decides, whatever the version says, and the page cannot drive it.
    expect(handshake({ name: 'Arm3R', version: '9.0.0', protocol: 0 }, page)).toMatchObject({
      kind: 'older',
      usable: false,
    });
    expect(
      handshake({ name: 'Arm3R', version: '0.0.1', protocol: 2 }, { ...page, protocol: 2 }),
    ).toMatchObject({
      kind: 'older',
    });
    expect(handshake({ name: 'Arm3R', version: 'my-build', protocol: 1 }, page)).toMatchObject({
      kind: 'unknown',
      usable: true,
    });
    expect(handshake({ name: 'Arm3R', version: '0.2.0', protocol: 1 }, null)).toMatchObject({
      kind: 'unknown',
      page: null,
    });
  });

  it('the words say which is older and what to do', () => {
    const older = handshake({ name: 'Arm3R', version: '0.1.0', protocol: 1 }, page);
    expect(describeHandshake(older)).toMatch(/older than this page’s Arm3R 0\.2\.0 .* Update installs/);
    const newer = handshake({ name: 'Arm3R', version: '0.3.0', protocol: 1 }, page);
    expect(describeHandshake(newer)).toMatch(/this page is older than the board’s firmware/);
    expect(describeHandshake({ kind: 'none', heard: ['Hello from my sketch'] })).toMatch(
      /it sent “Hello from my sketch” .* Install Arm3R firmware/,
    );
    expect(describeHandshake({ kind: 'none', heard: [] })).toMatch(/nothing came from it \(an empty board/);
    expect(describeHandshake(handshake(page, page))).toBeNull();
  });
});
