/**
 * Reset board and the bootloader's wait, on the fake firmware with its bootloader modelled (as
 * the real one measures: it listens 835 ms after a reset, and a byte in that time keeps it
 * listening until 5 s pass without one). The host must say nothing from the pulse to the banner.
 * reset-board.real.test.ts does the same against the real bootloader and firmware in avr8js.
 */
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { connection, opened, sweep } from '../../test-support/link/fake-connection';
import { fakeLink, type FakeLink } from '../../test-support/link/fake-link';
import { frameLine } from '../protocol';
import type { SerialLinkConnection } from './connection';
import { BOOT_WAIT_MS } from './session';

beforeEach(() => {
  vi.useFakeTimers({ now: 2_000_000 });
});
afterEach(() => {
  vi.useRealTimers();
});

const MEGA = { bootloaderWaitMs: BOOT_WAIT_MS, bannerDelayMs: 5 };

/** A connection whose Reset board resets the fake board (the DTR pulse). */
async function board(options = {}, session = {}) {
  let pulses = 0;
  let link: FakeLink | null = null;
  const r = await opened({ ...MEGA, ...options }, session, {
    resetBoard: async () => {
      pulses++;
      link!.reset();
    },
  });
  link = r.link;
  return { ...r, pulses: () => pulses };
}

/** The connection's states, in order, without repeats. */
function states(c: SerialLinkConnection): string[] {
  const seen: string[] = [];
  c.subscribe((s) => {
    if (seen.at(-1) !== s.state) seen.push(s.state);
  });
  return seen;
}

describe('Reset board', () => {
  it('connected: nothing is written from the pulse to the banner, so the bootloader starts the firmware; the link resynchronises at N0', async () => {
    const { link, c, pulses } = await board();
    await vi.advanceTimersByTimeAsync(1000); // polling at 5 Hz
    const seen = states(c);
    const before = link.written().length;
    const starts = link.fw.stats.starts.length;
    const reset = c.resetBoard();
    await vi.advanceTimersByTimeAsync(1);
    await reset;
    expect(pulses()).toBe(1);
    expect(c.status().state).toBe('connecting');
    expect(c.status().message).toMatch(/Resetting the board/);
    await vi.advanceTimersByTimeAsync(BOOT_WAIT_MS - 10);
    expect(link.written().length).toBe(before); // not one byte during the bootloader's wait
    await vi.advanceTimersByTimeAsync(400);
    expect(link.fw.stats.bootloaderBytes).toBe(0);
    expect(link.fw.stats.starts).toHaveLength(starts + 1);
    expect(c.status().state).toBe('idle');
    expect(c.status().message).toMatch(/The board was reset and has started again/);
    expect(seen).toEqual(['connecting', 'idle']);
    expect(link.writtenLines().slice(-2)).toEqual([frameLine(0, '$I'), frameLine(1, '$L')]);
    await vi.advanceTimersByTimeAsync(5000); // and the link stays up, polled
    expect(c.status().state).toBe('idle');
    link.stop();
  });

  it('a slow bootloader (2.5 s) does not trip the silence rule (1 s here): the wait is not silence', async () => {
    const { link, c } = await board({ bootloaderWaitMs: 2500 }, { silenceMs: 1000 });
    const reset = c.resetBoard();
    await vi.advanceTimersByTimeAsync(2700);
    await reset;
    expect(c.status().state).toBe('idle');
    expect(link.fw.stats.bootloaderBytes).toBe(0);
    link.stop();
  });

  it('mid-stream: the run ends saying the board was reset, no cancel or stop byte, and nothing more is streamed', async () => {
    const { link, c } = await board();
    const run = c.run(sweep(300));
    await vi.advanceTimersByTimeAsync(400);
    const reset = c.resetBoard();
    await vi.advanceTimersByTimeAsync(50);
    expect(await run).toMatchObject({
      completed: false,
      reason: expect.stringMatching(/was reset \(Reset board\)/),
    });
    await reset;
    await vi.advanceTimersByTimeAsync(1000);
    expect(c.status().state).toBe('idle');
    expect(link.written()).not.toContain('\x18');
    expect(link.written()).not.toContain('^');
    expect(link.fw.stats.bootloaderBytes).toBe(0);
    expect(link.fw.state().queued).toBe(0);
    link.stop();
  });

  it('a board that does not start again (no firmware): asked once with $I after 3 s, then given up saying so', async () => {
    const { link, c } = await board();
    const before = link.written().length;
    const reset = c.resetBoard();
    link.stop(); // the board answers nothing from now on (as an empty one after its bootloader)
    await vi.advanceTimersByTimeAsync(2900);
    await reset;
    expect(link.written().length).toBe(before);
    await vi.advanceTimersByTimeAsync(1400);
    expect(link.written().slice(before)).toBe('\n$I\n\n^');
    expect(c.status().state).toBe('disconnected');
    expect(c.status().message).toMatch(/did not start again after the reset: no Arm3R banner within 4\.0 s/);
    expect(c.status().message).toMatch(/Install the Arm3R firmware/);
  });

  it('disconnected: Reset board opens the port and pulses before waiting for the banner', async () => {
    const link = fakeLink(MEGA);
    let pulses = 0;
    const c = connection(link, {}, { resetBoard: async () => void (pulses++, link.reset()) });
    const p = c.resetBoard();
    await vi.advanceTimersByTimeAsync(BOOT_WAIT_MS + 200);
    await p;
    expect(pulses).toBe(1);
    expect(c.status().state).toBe('idle');
    expect(link.fw.stats.bootloaderBytes).toBe(0);
    link.stop();
  });

  it('a link without a reset line says to press the board’s button', async () => {
    const { link, c } = await opened();
    await expect(c.resetBoard()).rejects.toThrow(/press the reset button on the board/);
    link.stop();
  });
});

describe('the bootloader model (why the host keeps quiet)', () => {
  it('a byte in the bootloader’s wait keeps the board there 5 s: what polling through a reset would do', async () => {
    const link = fakeLink(MEGA);
    await vi.advanceTimersByTimeAsync(300);
    await link.transport.write(Uint8Array.of(0x3f));
    await vi.advanceTimersByTimeAsync(5000);
    expect(link.fw.stats.starts).toEqual([]);
    await vi.advanceTimersByTimeAsync(400);
    expect(link.fw.stats.starts).toHaveLength(1);
    expect(link.fw.stats.bootloaderBytes).toBe(1);
    link.stop();
  });
});
