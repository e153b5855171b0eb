import { describe, expect, it } from 'vitest';
import { readVectors } from '../../test-support/flash/vectors';
import { encodeFrame, FrameDecoder, MAX_BODY, type DecodeEvent } from './frame';

const { frames, sessions } = readVectors();
const frameOf = (events: DecodeEvent[]) => events.flatMap((e) => (e.kind === 'frame' ? [e.frame] : []));

describe('STK500v2 framing (docs/flashing-vectors.txt)', () => {
  it('has vectors to check', () => {
    expect(frames.length).toBeGreaterThan(5);
    expect(sessions.map((s) => s.name)).toEqual(['identify', 'write-read']);
  });

  it.each(frames)('encodes and decodes the frame of line $line', (v) => {
    expect(Array.from(encodeFrame(v.seq, v.body))).toEqual(Array.from(v.frame));
    const got = frameOf(new FrameDecoder().push(v.frame));
    expect(got).toHaveLength(1);
    expect(got[0]!.seq).toBe(v.seq);
    expect(Array.from(got[0]!.body)).toEqual(Array.from(v.body));
  });

  it("decodes every answer of the sessions, each repeating its command's byte and sequence number", () => {
    for (const s of sessions) {
      s.steps.forEach((step, i) => {
        const got = frameOf(new FrameDecoder().push(step.answer));
        expect(got, `line ${step.line}`).toHaveLength(1);
        expect(got[0]!.seq).toBe(i + 1);
        expect(got[0]!.body[0]).toBe(step.body[0]);
      });
    }
  });

  it('decodes a message split across chunks, with noise before it and two in one chunk', () => {
    const a = encodeFrame(7, Uint8Array.of(0x14, 0x00, 1, 2, 3, 0x00));
    const b = encodeFrame(8, Uint8Array.of(0x13, 0x00));
    const d = new FrameDecoder();
    const stream = Uint8Array.from([0x41, 0x0a, 0x00, ...a, ...b]);
    const got = [];
    for (let i = 0; i < stream.length; i += 3) got.push(...frameOf(d.push(stream.subarray(i, i + 3))));
    expect(got.map((f) => f.seq)).toEqual([7, 8]);
    expect(Array.from(got[0]!.body)).toEqual([0x14, 0, 1, 2, 3, 0]);
  });

  it('reports a damaged byte anywhere as a bad checksum, and finds the next message after it', () => {
    const good = encodeFrame(3, Uint8Array.of(0x06, 0x00));
    for (let i = 5; i < good.length; i++) {
      const bad = good.slice();
      bad[i] = bad[i]! ^ 0x10;
      const events = new FrameDecoder().push(Uint8Array.from([...bad, ...good]));
      expect(events.map((e) => e.kind)).toEqual(['bad-checksum', 'frame']);
    }
  });

  it('is not held by a header that cannot start a message (size 0, over MAX_BODY, wrong token)', () => {
    const good = encodeFrame(1, Uint8Array.of(0x01));
    for (const junk of [
      [0x1b, 0x01, 0x00, 0x00, 0x0e],
      [0x1b, 0x01, (MAX_BODY + 1) >> 8, (MAX_BODY + 1) & 0xff, 0x0e],
      [0x1b, 0x01, 0x00, 0x01, 0x0f],
    ]) {
      const d = new FrameDecoder();
      d.push(Uint8Array.from(junk));
      expect(d.inFrame).toBe(false);
      expect(frameOf(d.push(good))).toHaveLength(1);
    }
  });

  it('says how many bytes of a message under way are still to come, and forgets it on reset', () => {
    const f = encodeFrame(1, new Uint8Array(10).fill(0x14));
    const d = new FrameDecoder();
    d.push(f.subarray(0, 8)); // header (5) and 3 body bytes
    expect(d.inFrame).toBe(true);
    expect(d.remaining).toBe(8); // 7 body bytes and the checksum
    d.reset();
    expect(d.inFrame).toBe(false);
    expect(frameOf(d.push(f.subarray(8)))).toHaveLength(0);
  });

  it('refuses to frame what the bootloader cannot take', () => {
    expect(() => encodeFrame(256, Uint8Array.of(1))).toThrow(/0\.\.255/);
    expect(() => encodeFrame(1, new Uint8Array(0))).toThrow(/1\.\.285 bytes/);
    expect(() => encodeFrame(1, new Uint8Array(MAX_BODY + 1))).toThrow(/got 286/);
  });
});
