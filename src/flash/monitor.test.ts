/**
 * The stock bootloader's `!!!` monitor (src/flash/monitor.ts): its check, the padding that keeps
 * our messages clear of it, and images of `!` flashed end to end through the real bootloader in
 * avr8js, on simulated time.
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { flashBench, type FlashBench } from '../../test-support/flash/flash-bench';
import type { ByteTransport } from '../link/transport';
import { flashImage, type FlashResult } from './index';
import { MONITOR_PERIOD, MONITOR_WINDOW, monitorPadding, monitorTrigger } from './monitor';

const bang = (n: number) => new Uint8Array(n).fill(0x21);

describe('the monitor check, as stk500boot.c makes it', () => {
  it('opens for received bytes 1..9, then for the ten from every 65,536th on', () => {
    expect(monitorTrigger(bang(3))).toBe(2);
    expect(monitorTrigger(Uint8Array.of(0, 0, 0, 0, 0, 0, 0x21, 0x21, 0x21))).toBe(8);
    // Bytes 8, 9, 10: the 10th is past the check, so only two count.
    expect(monitorTrigger(Uint8Array.of(0, 0, 0, 0, 0, 0, 0, 0x21, 0x21, 0x21))).toBe(-1);
    const s = new Uint8Array(70_000);
    s.set(bang(3), MONITOR_PERIOD - 1); // the 65,536th..65,538th bytes: counter 0, 1, 2
    expect(monitorTrigger(s)).toBe(MONITOR_PERIOD + 1);
    const t = new Uint8Array(70_000);
    t.set(bang(3), MONITOR_PERIOD + 8); // counter 9, 10, 11: closed again
    expect(monitorTrigger(t)).toBe(-1);
  });

  it('padding puts every byte of a message outside the window, wherever the count is', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 0, max: 3 * MONITOR_PERIOD }),
        fc.integer({ min: 7, max: 291 }),
        fc.integer({ min: 0, max: 200 }),
        fc.integer({ min: 0, max: 400 }),
        (sent, length, unsure, early) => {
          const pad = monitorPadding({ sent, unsure, early }, length);
          const first = sent + pad + 1;
          for (let lost = -early; lost <= unsure; lost++) {
            for (const q of [first, first + length - 1]) {
              const c = q - lost;
              const m = Math.round(c / MONITOR_PERIOD);
              if (m >= 1) {
                // No byte of the message lands on a counter value 0..9 (the window), nor across it.
                const lo = m * MONITOR_PERIOD;
                const inside = (x: number) => x >= lo && x < lo + MONITOR_WINDOW;
                if (inside(first - lost) || inside(first + length - 1 - lost)) return false;
                if (first - lost < lo && first + length - 1 - lost >= lo + MONITOR_WINDOW) return false;
              }
            }
          }
          // And it costs nothing away from the window.
          return pad <= length + unsure + early + 2 * 16 + MONITOR_WINDOW;
        },
      ),
    );
    expect(monitorPadding({ sent: 1000, unsure: 7, early: 0 }, 272)).toBe(0);
  });
});

/** The host's end of the cable, keeping a copy of every byte written; the first `drop` are lost. */
function recording(inner: ByteTransport, drop = 0): { transport: ByteTransport; sent: number[] } {
  const sent: number[] = [];
  let toDrop = drop;
  return {
    sent,
    transport: {
      write: (bytes) => {
        sent.push(...bytes);
        const k = Math.min(toDrop, bytes.length);
        toDrop -= k;
        return k === bytes.length ? Promise.resolve() : inner.write(bytes.subarray(k));
      },
      onData: (l) => inner.onData(l),
      onClose: (l) => inner.onClose(l),
      close: () => inner.close(),
    },
  };
}

async function flashBang(
  bench: FlashBench,
  image: Uint8Array,
  transport: ByteTransport,
): Promise<FlashResult> {
  return bench.settle(
    flashImage(transport, image, { clock: bench.clock, reset: () => bench.reset() }),
    120_000,
  );
}

describe('images of `!` through the real bootloader', { timeout: 600_000 }, () => {
  it('flashes and verifies a 70 kB image of `!` (the monitor used to start at page 241)', async () => {
    const bench = flashBench();
    const image = bang(70 * 1024);
    const rec = recording(bench.transport());
    const r = await flashBang(bench, image, rec.transport);
    if (!r.ok) throw new Error(r.failure.message);
    console.log('[flash !]', JSON.stringify(r.report));
    expect(r.report).toMatchObject({ pages: 280, rounds: 1, recoveries: 0, restarts: 0, left: true });
    expect(Array.from(bench.board.rig.vm.flashBytes().subarray(0, image.length))).toEqual(Array.from(image));
    // The stream would not start the monitor had the bootloader missed any of the bytes before
    // the sign-on it answered (the first one, here: none), or up to 16 more.
    const stream = Uint8Array.from(rec.sent);
    for (let lost = 0; lost <= 16; lost++)
      expect(monitorTrigger(stream.subarray(lost)), `lost ${lost}`).toBe(-1);
    // Without the padding it would have: the same bytes, zeros before messages left out.
    expect(stream.length).toBeGreaterThan(MONITOR_PERIOD + 10);
  });

  it('flashes one too when the first 9 bytes after the reset are lost (the board still starting up)', async () => {
    // The first sign-on and two bytes of the second are lost, so the bootloader answers the
    // third and counts 9 bytes fewer than we sent: the window sits elsewhere in our stream.
    const bench = flashBench();
    const image = bang(62 * 1024);
    image.fill(0xff, 0, 1000);
    const rec = recording(bench.transport(), 9);
    const r = await flashBang(bench, image, rec.transport);
    if (!r.ok) throw new Error(r.failure.message);
    expect(r.report.recoveries).toBe(0);
    expect(Array.from(bench.board.rig.vm.flashBytes().subarray(0, image.length))).toEqual(Array.from(image));
  });
});
