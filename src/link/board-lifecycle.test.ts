/** The board lifecycle on its own, on simulated time: banner, probe, protocol, the host's reset. */
import { describe, expect, it } from 'vitest';
import { manualClock } from '../../test-support/clock';
import { crc16, hex4, parseReply } from '../protocol';
import { BoardLifecycle } from './board-lifecycle';
import type { LinkError } from './link-error';

const framed = (t: string) => `${t}*${hex4(crc16(t))}`;

function lifecycle() {
  const clock = manualClock();
  const written: { text: string; evenResetting: boolean }[] = [];
  const abandoned: string[] = [];
  const b = new BoardLifecycle(
    { bannerTimeoutMs: 3000, probeTimeoutMs: 1000 },
    {
      clock,
      write: (text, evenResetting = false) => written.push({ text, evenResetting }),
      abandon: (r) => abandoned.push(r),
      closed: () => false,
    },
  );
  const hear = (t: string) => b.hear(framed(t), parseReply(framed(t)));
  return { b, clock, written, abandoned, hear };
}

const flush = () => new Promise((r) => setTimeout(r, 0));

describe('BoardLifecycle', () => {
  it('adopts the banner’s sizes, bounded (rx 32..255, queue 1..255)', async () => {
    const { b, hear } = lifecycle();
    hear('Arm3R 0.1.0 proto:1 caps:rx=64,queue=16');
    const banner = await b.awaitBanner(
      () => null,
      () => undefined,
    );
    expect(banner.version).toBe('0.1.0');
    expect([b.rxBytes, b.queueSize]).toEqual([64, 16]);
    expect(b.bounds()).toEqual({ queue: 16, rx: 64, limits: null });
  });

  it('no banner: asks with $I once, then fails saying what it heard', async () => {
    const { b, clock, written, hear } = lifecycle();
    const failed: string[] = [];
    const started = b
      .awaitBanner(
        () => null,
        (e) => failed.push(e.kind),
      )
      .catch((e: LinkError) => e);
    hear('hello from another sketch');
    clock.advance(3000);
    await flush();
    expect(written).toEqual([{ text: '\n$I\n', evenResetting: false }]);
    clock.advance(1000);
    const e = (await started) as LinkError;
    expect(e.kind).toBe('no-banner');
    expect(e.message).toMatch(/did not announce itself within 4\.0 s: it sent “hello from another sketch\*/);
    expect(failed).toEqual(['no-banner']);
  });

  it('the $I answer ([INFO:...]) counts as the banner; another protocol is refused', async () => {
    const { b, hear } = lifecycle();
    hear('[INFO:Arm3R 0.2.0 proto:2 caps:rx=128,queue=32]');
    await expect(
      b.awaitBanner(
        () => null,
        () => undefined,
      ),
    ).rejects.toMatchObject({
      kind: 'protocol',
      message: expect.stringMatching(/speaking protocol 2; this page speaks protocol 1/),
    });
  });

  it('the host’s reset: nothing but the probe is written, and no banner gives the board up', () => {
    const { b, clock, written, abandoned } = lifecycle();
    b.setJointLimits([{ min: 0, max: 1 }]);
    expect(b.expectReset()).toBe(true);
    expect(b.expectReset()).toBe(false);
    expect(b.resetting).toBe(true);
    expect(b.bounds().limits).toBeNull(); // settings not saved are gone with the reset
    clock.advance(3000);
    expect(written).toEqual([{ text: '\n$I\n', evenResetting: true }]);
    clock.advance(1000);
    expect(abandoned).toEqual([
      expect.stringMatching(/did not start again after the reset: no Arm3R banner within 4\.0 s/),
    ]);
    expect(b.resetting).toBe(false);
  });

  it('a banner during the host’s reset ends the wait, reported as expected', () => {
    const { b, clock, abandoned } = lifecycle();
    b.expectReset();
    const banner = parseReply(framed('Arm3R 0.1.0 proto:1 caps:rx=100,queue=20'));
    if (banner.kind !== 'banner') throw new Error('not a banner');
    expect(b.reset(banner)).toBe(true);
    expect([b.rxBytes, b.queueSize]).toEqual([100, 20]);
    clock.advance(10_000);
    expect(abandoned).toEqual([]);
    expect(b.reset(null)).toBe(false); // a reset the host did not ask for
  });
});
