/**
 * Reset board and the bootloader's wait, on the Mega's real bootloader (stk500v2, as real Megas
 * ship) and the real Arm3R firmware in avr8js (test-support/link/firmware-link.ts), on the
 * board's simulated clock. The bootloader listens about 835 ms after a reset, and a byte in that
 * time keeps it listening until 5 s pass without one: the host must say nothing from the pulse
 * to the banner.
 */
import { describe, expect, it } from 'vitest';
import { connection, firmwareHex, opened, sweep } from '../../test-support/link/firmware-connection';
import { firmwareLink, type FirmwareLink } from '../../test-support/link/firmware-link';
import { frameLine } from '../protocol';
import type { SerialLinkConnection } from './connection';
import { BOOT_WAIT_MS } from './session';

/** The board's time is simulated: a test takes seconds of it, whatever the machine's load. */
const FIRMWARE = { timeout: 300_000 };

const sleep = (link: FirmwareLink, ms: number) => new Promise<void>((r) => link.clock.setTimeout(r, ms));

/**
 * Reset board's DTR pulse as the page gives it (web/connection/webserial.ts, pulseReset): DTR
 * off, 50 ms, on (the Mega's capacitor resets it), 50 ms. `pulses` gets when each reset came.
 */
function pulser(link: () => FirmwareLink, pulses: number[]) {
  return async () => {
    await sleep(link(), 50);
    pulses.push(link().now());
    link().reset();
    await sleep(link(), 50);
  };
}

/** A connection whose Reset board resets the board (the DTR pulse), with when each came. */
async function board(session = {}) {
  const pulses: number[] = [];
  let link: FirmwareLink | null = null;
  const r = await opened({ bootloader: true }, session, { resetBoard: pulser(() => link!, pulses) });
  link = r.link;
  return { ...r, pulses };
}

/** The connection's states, in order, without repeats. */
function states(c: SerialLinkConnection): string[] {
  const seen: string[] = [];
  c.subscribe((s) => {
    if (seen.at(-1) !== s.state) seen.push(s.state);
  });
  return seen;
}

/** Host writes the board heard from `from` until the firmware's next start (its banner). */
function heardInWait(link: FirmwareLink, from: number): number[] {
  const start = link.board.starts().find((t) => t > from) ?? Infinity;
  return link.board.heardAt().filter((t) => t >= from && t < start);
}

describe('Reset board', FIRMWARE, () => {
  it('connected: nothing is written from the pulse to the banner, so the bootloader starts the firmware; the link resynchronises at N0', async () => {
    const { link, c, pulses } = await board();
    await link.run(1000); // polling at 5 Hz
    const seen = states(c);
    const before = link.written().length;
    const starts = link.board.starts().length;
    const reset = c.resetBoard();
    await link.settle(reset, 200);
    expect(pulses).toHaveLength(1);
    expect(c.status().state).toBe('connecting');
    expect(c.status().message).toMatch(/Resetting the board/);
    await link.run(BOOT_WAIT_MS - 50);
    expect(link.written().length).toBe(before); // not one byte during the bootloader's wait
    await link.run(3000, { until: () => c.status().state === 'idle' });
    expect(heardInWait(link, pulses[0]!)).toEqual([]);
    expect(link.board.starts()).toHaveLength(starts + 1); // the bootloader started the firmware
    expect(link.board.starts().at(-1)! - pulses[0]!).toBeGreaterThanOrEqual(BOOT_WAIT_MS - 50);
    expect(c.status().state).toBe('idle');
    expect(c.status().message).toMatch(/The board was reset and has started again/);
    expect(seen).toEqual(['connecting', 'idle']);
    expect(link.writtenLines().slice(-2)).toEqual([frameLine(0, '$I'), frameLine(1, '$L')]);
    await link.run(5000); // and the link stays up, polled
    expect(c.status().state).toBe('idle');
  });

  it('a board slow to start again (its banner 2.5 s after the pulse) does not trip the silence rule (1 s here): the wait is not silence', async () => {
    const { link, c, pulses } = await board({ silenceMs: 1000 });
    const reset = c.resetBoard();
    const until = link.now() + 2500;
    link.holdUntil(until); // the board's bytes reach the host only then
    await link.settle(reset, 200);
    await link.run(4000, { until: () => c.status().state !== 'connecting' });
    expect(link.now()).toBeGreaterThanOrEqual(until);
    expect(c.status().state).toBe('idle');
    expect(heardInWait(link, pulses[0]!)).toEqual([]);
  });

  it('mid-stream: the run ends saying the board was reset, no cancel or stop byte, and nothing more is streamed', async () => {
    const { link, c, pulses } = await board();
    const run = c.run(sweep(300));
    await link.run(400);
    const reset = c.resetBoard();
    await link.run(50);
    expect(await run).toMatchObject({
      completed: false,
      reason: expect.stringMatching(/was reset \(Reset board\)/),
    });
    await link.settle(reset, 200);
    await link.run(4000, { until: () => c.status().state !== 'connecting' });
    expect(c.status().state).toBe('idle');
    expect(link.written()).not.toContain('\x18');
    expect(link.written()).not.toContain('^');
    expect(heardInWait(link, pulses[0]!)).toEqual([]);
    expect((await link.board.status()).queued).toBe(0);
  });

  it('a board that does not start again (nothing comes back after the pulse): asked once with $I after 3 s, then given up saying so', async () => {
    let mute = false;
    const pulses: number[] = [];
    let link: FirmwareLink | null = null;
    const r = await opened(
      { bootloader: true, toHost: (l) => (mute ? new Uint8Array(0) : l) },
      {},
      { resetBoard: pulser(() => link!, pulses) },
    );
    link = r.link;
    const c = r.c;
    const before = link.written().length;
    const reset = c.resetBoard();
    mute = true; // the board answers nothing from now on (as an empty one after its bootloader)
    await link.settle(reset, 200);
    await link.run(2800);
    expect(link.written().length).toBe(before);
    await link.run(1400);
    expect(link.written().slice(before)).toBe('\n$I\n\n^');
    expect(c.status().state).toBe('disconnected');
    expect(c.status().message).toMatch(/did not start again after the reset: no Arm3R banner within 4\.0 s/);
    expect(c.status().message).toMatch(/Install the Arm3R firmware/);
  });

  it('disconnected: Reset board opens the port and pulses before waiting for the banner', async () => {
    // Powered up, the firmware running, its banner lost to a port not yet open.
    const link = firmwareLink(firmwareHex(), { bootloader: true, portClosed: true });
    await link.run(BOOT_WAIT_MS + 500);
    const pulses: number[] = [];
    const c = connection(
      link,
      {},
      {
        openTransport: async () => (link.openPort(), link.transport),
        resetBoard: pulser(() => link, pulses),
      },
    );
    await link.settle(c.resetBoard(), 4000);
    await link.run(4000, { until: () => c.status().state !== 'connecting' });
    expect(pulses).toHaveLength(1);
    expect(c.status().state).toBe('idle');
    expect(link.board.starts()).toHaveLength(2); // power-on, and after the pulse
    expect(heardInWait(link, pulses[0]!)).toEqual([]);
  });

  it('a link without a reset line says to press the board’s button', async () => {
    const { c } = await opened();
    await expect(c.resetBoard()).rejects.toThrow(/press the reset button on the board/);
  });
});

describe('the real bootloader (why the host keeps quiet)', FIRMWARE, () => {
  it('a byte in the bootloader’s wait keeps the board there 5 s: what polling through a reset would do', async () => {
    const link = firmwareLink(firmwareHex(), { bootloader: true });
    await link.run(300);
    await link.transport.write(Uint8Array.of(0x3f));
    await link.run(5000);
    expect(link.board.starts()).toEqual([]);
    await link.run(1000);
    expect(link.board.starts()).toHaveLength(1);
  });
});
