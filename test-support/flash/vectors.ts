/**
 * docs/flashing-vectors.txt, read: the STK500v2 frames and the conversations with the real
 * bootloader that the codec test and the bootloader test both check.
 */
import { readFileSync } from 'node:fs';

export interface FrameVector {
  readonly line: number;
  readonly seq: number;
  readonly body: Uint8Array;
  readonly frame: Uint8Array;
}

export interface SessionStep {
  readonly line: number;
  /** The body the host sends. */
  readonly body: Uint8Array;
  /** The whole message the bootloader answers. */
  readonly answer: Uint8Array;
}

export interface SessionVector {
  readonly name: string;
  readonly steps: readonly SessionStep[];
}

const bytes = (s: string, line: number) => {
  if (!/^[0-9A-F]{2}( [0-9A-F]{2})*$/.test(s))
    throw new Error(`flashing-vectors.txt:${line}: bad bytes '${s}'`);
  return Uint8Array.from(s.split(' '), (x) => parseInt(x, 16));
};

export function readVectors(): { frames: FrameVector[]; sessions: SessionVector[] } {
  const text = readFileSync(new URL('../../docs/flashing-vectors.txt', import.meta.url), 'utf8');
  const frames: FrameVector[] = [];
  const sessions: SessionVector[] = [];
  let open: { name: string; steps: SessionStep[] } | null = null;
  let pending: { line: number; body: Uint8Array } | null = null;
  text.split('\n').forEach((raw, i) => {
    const line = i + 1;
    if (raw === '' || raw.startsWith('#')) return;
    const f = raw.split('\t');
    const fail = () => new Error(`flashing-vectors.txt:${line}: cannot read '${raw}'`);
    switch (f[0]) {
      case 'frame':
        if (f.length !== 4) throw fail();
        frames.push({ line, seq: parseInt(f[1]!, 16), body: bytes(f[2]!, line), frame: bytes(f[3]!, line) });
        return;
      case 'session':
        open = { name: f[1]!, steps: [] };
        return;
      case '>':
        if (!open || pending) throw fail();
        pending = { line, body: bytes(f[1]!, line) };
        return;
      case '<':
        if (!open || !pending) throw fail();
        open.steps.push({ ...pending, answer: bytes(f[1]!, line) });
        pending = null;
        return;
      case 'end':
        if (!open || pending) throw fail();
        sessions.push(open);
        open = null;
        return;
      default:
        throw fail();
    }
  });
  return { frames, sessions };
}
