/**
 * A fault-injecting ByteTransport: wraps any transport (the Virtual Arduino's, a test's) and
 * damages bytes on the wire, the way line noise on a long USB-serial cable does, for the
 * fault-injection tests (issue 5, section 3) and the e2e build's test hooks (web/test-hooks/).
 *
 * Each byte, in the directions chosen, is damaged with probability `rate`, independently: one of
 * its eight bits flips (a single-bit error, the usual result of noise on an 8N1 line). The random
 * numbers come from a seeded generator (mulberry32), so a failing run can be repeated. The
 * settings are read on every byte, so a test can switch the noise on and off mid-session.
 */
import type { ByteTransport } from '../../src/link/transport';
import { mulberry32 } from '../../src/math/random';

export interface FaultSettings {
  /** Probability that a byte is damaged, 0..1 (0 = a clean wire). */
  rate: number;
  /** Which way the noise acts (default both). */
  direction?: 'both' | 'to-board' | 'to-host';
}

export interface FaultStats {
  /** Bytes that crossed the wire each way, and how many of them were damaged. */
  toBoard: number;
  toHost: number;
  damagedToBoard: number;
  damagedToHost: number;
}

export interface FaultyTransport extends ByteTransport {
  readonly stats: FaultStats;
  readonly settings: FaultSettings;
}

export function faultyTransport(inner: ByteTransport, settings: FaultSettings, seed = 1): FaultyTransport {
  if (!(settings.rate >= 0 && settings.rate <= 1))
    throw new RangeError(`the fault rate must be a probability from 0 to 1, got ${settings.rate}`);
  const random = mulberry32(seed);
  const stats: FaultStats = { toBoard: 0, toHost: 0, damagedToBoard: 0, damagedToHost: 0 };
  const acts = (dir: 'to-board' | 'to-host') => {
    const d = settings.direction ?? 'both';
    return settings.rate > 0 && (d === 'both' || d === dir);
  };
  const damage = (bytes: Uint8Array, dir: 'to-board' | 'to-host'): Uint8Array => {
    if (dir === 'to-board') stats.toBoard += bytes.length;
    else stats.toHost += bytes.length;
    if (!acts(dir)) return bytes;
    let out: Uint8Array | null = null;
    for (let i = 0; i < bytes.length; i++) {
      if (random() >= settings.rate) continue;
      out ??= Uint8Array.from(bytes);
      out[i] = out[i]! ^ (1 << Math.floor(random() * 8));
      if (dir === 'to-board') stats.damagedToBoard++;
      else stats.damagedToHost++;
    }
    return out ?? bytes;
  };
  return {
    stats,
    settings,
    write: (bytes) => inner.write(damage(bytes, 'to-board')),
    onData: (listener) => inner.onData((b) => listener(damage(b, 'to-host'))),
    onClose: (listener) => inner.onClose(listener),
    close: () => inner.close(),
  };
}
