import { describe, expect, it } from 'vitest';
import { ProgramOutput } from './program-output';

const bytes = (s: string) => new TextEncoder().encode(s);

describe('ProgramOutput (what a flashed program prints, bounded)', () => {
  it('shows text with LF, CRLF and CR line ends, UTF-8 split across chunks, and control bytes as U+FFFD', () => {
    const o = new ProgramOutput();
    expect(o.empty).toBe(true);
    o.push(bytes('ready\r\nline 2\rline 3\nT='));
    const e = bytes('é');
    o.push(e.subarray(0, 1));
    o.push(e.subarray(1));
    o.push(Uint8Array.of(0x01, 0xff, 0x09, 0x41));
    expect(o.text()).toBe('ready\nline 2\nline 3\nT=é\ufffd\ufffd\tA');
    expect(o.bytes).toBe(29);
  });

  it('keeps only the last lines, and a bounded part of a long line', () => {
    const o = new ProgramOutput({ maxLines: 3, maxLineChars: 5 });
    for (let i = 0; i < 1000; i++) o.push(bytes(`${i}\n`));
    expect(o.text()).toBe('997\n998\n999');
    expect(o.dropped).toBe(997);
    o.push(bytes('x'.repeat(100_000)));
    expect(o.text()).toBe('998\n999\nxxxxx…');
  });
});
