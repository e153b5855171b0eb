/**
 * The flasher's bad cases against the real Mega 2560 bootloader in avr8js, on simulated time:
 * each ends with a clear message and a board a retry can flash, or recovers by itself. A small
 * image keeps them quick: the uart_echo test program (it prints "ready" when it runs) and a
 * table of random bytes, 6 pages.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { flashBench, testImage, type FlashBench } from '../../test-support/flash/flash-bench';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';
import { faultyTransport } from '../../test-support/virtual-arduino/fault-transport';
import type { ByteTransport } from '../link/transport';
import { CMD } from './commands';
import { encodeFrame, FrameDecoder } from './frame';
import { flashImage, type FlashOptions, type FlashResult } from './index';

/** The board starts with the Arm3R firmware on it (the image the page ships). */
const arm3rHex = () => readFileSync(new URL('../../web/public/firmware/arm3r.hex', import.meta.url), 'utf8');
const image = testImage(buildFixture('uart_echo'), 6);

function flash(
  bench: FlashBench,
  options: FlashOptions & { transport?: ByteTransport; image?: Uint8Array | string } = {},
): Promise<FlashResult> {
  return bench.settle(
    flashImage(options.transport ?? bench.transport(), options.image ?? image, {
      clock: bench.clock,
      reset: () => bench.reset(),
      ...options,
    }),
    120_000,
  );
}

/** The board's flash holds the image, and the program on it runs. */
async function expectFlashedAndRunning(bench: FlashBench): Promise<void> {
  expect(Array.from(bench.board.rig.vm.flashBytes().subarray(0, image.length))).toEqual(Array.from(image));
  let text = bench.takeText();
  await bench.run(1500, () => (text += bench.takeText()).includes('ready\n'));
  expect(text).toContain('ready\n');
}

/** A transport that rewrites whole messages each way (`edit` returns the body to send instead). */
function editing(
  inner: ByteTransport,
  edit: { toBoard?: (body: Uint8Array) => Uint8Array; toHost?: (body: Uint8Array) => Uint8Array },
): ByteTransport {
  const fromBoard = new FrameDecoder();
  return {
    write: (bytes) => {
      const f = new FrameDecoder().push(bytes)[0];
      if (!edit.toBoard || f?.kind !== 'frame') return inner.write(bytes);
      return inner.write(encodeFrame(f.frame.seq, edit.toBoard(f.frame.body)));
    },
    onData: (l) =>
      inner.onData((bytes) => {
        if (!edit.toHost) return l(bytes);
        for (const e of fromBoard.push(bytes)) {
          if (e.kind === 'frame') l(encodeFrame(e.frame.seq, edit.toHost(e.frame.body)));
        }
      }),
    onClose: (l) => inner.onClose(l),
    close: () => inner.close(),
  };
}

/** When the write reaches page `page`, calls `fn` once (from onProgress). */
const atPage = (page: number, fn: () => void): FlashOptions['onProgress'] => {
  let done = false;
  return (p) => {
    if (!done && p.phase === 'write' && p.done >= page * 256) {
      done = true;
      fn();
    }
  };
};

describe('flashImage: bad cases on the real bootloader', { timeout: 600_000 }, () => {
  it('says no bootloader answered on a board without one (after two resets), and sends nothing else', async () => {
    const bench = flashBench({ app: arm3rHex(), noBootloader: true });
    const t0 = bench.now();
    const r = await flash(bench);
    expect(r).toEqual({
      ok: false,
      failure: {
        kind: 'no-bootloader',
        message: expect.stringMatching(
          /^No bootloader answered on this port after 2 resets\. Is it an Arduino Mega 2560/,
        ),
      },
    });
    // Two 1 s windows, not a retry for ever.
    expect(bench.now() - t0).toBeLessThan(2200);
  });

  it('takes a board that echoes what it gets (a serial echo sketch, no bootloader) for no bootloader', async () => {
    const bench = flashBench({ app: buildFixture('uart_echo'), noBootloader: true });
    await bench.run(5); // the echo program is running
    const r = await flash(bench);
    expect(!r.ok && r.failure.kind).toBe('no-bootloader');
  });

  it('refuses another chip in plain words before writing anything', async () => {
    const bench = flashBench({ app: arm3rHex() });
    let index = 0;
    const uno = [0x1e, 0x95, 0x0f];
    const t = editing(bench.transport(), {
      toBoard: (b) => {
        if (b[0] === CMD.READ_SIGNATURE_ISP) index = b[4]!;
        return b;
      },
      toHost: (b) => (b[0] === CMD.READ_SIGNATURE_ISP ? Uint8Array.of(b[0], 0, uno[index]!, 0) : b),
    });
    const before = bench.board.rig.vm.flashBytes();
    const r = await flash(bench, { transport: t });
    expect(r).toEqual({
      ok: false,
      failure: {
        kind: 'wrong-chip',
        message:
          'This board is an ATmega328P (an Uno or a Nano?): Arm3R needs a Mega 2560 (ATmega2560). Nothing was written.',
      },
    });
    expect(bench.board.rig.vm.flashBytes()).toEqual(before);
  });

  it('unplugged mid-write: says the bootloader is intact, and a retry after replugging works', async () => {
    const bench = flashBench({ app: arm3rHex() });
    const r = await flash(bench, {
      onProgress: atPage(3, () => bench.unplug('the USB cable was unplugged')),
    });
    expect(r.ok).toBe(false);
    expect(!r.ok && r.failure).toEqual({
      kind: 'unplugged',
      message:
        'The port closed (the USB cable was unplugged) while writing page 4 of 6: the program on the board is incomplete. ' +
        'Its bootloader is intact (flash writes never reach its boot section), so installing again works: plug the board back in and install again.',
    });
    const again = await flash(bench, { transport: bench.replug() });
    expect(again.ok).toBe(true);
    await expectFlashedAndRunning(bench);
  });

  it('cancelled: stops at once with where it stopped, and a retry works', async () => {
    const bench = flashBench({ app: arm3rHex() });
    const ac = new AbortController();
    const r = await flash(bench, { signal: ac.signal, onProgress: atPage(2, () => ac.abort()) });
    expect(!r.ok && r.failure.kind).toBe('cancelled');
    expect(!r.ok && r.failure.message).toMatch(
      /^Cancelled while writing page 3 of 6: .* installing again works\.$/,
    );
    const again = await flash(bench);
    expect(again.ok).toBe(true);
    await expectFlashedAndRunning(bench);
  });

  it.each([
    { rate: 0.01, direction: 'to-host' as const, seed: 11 },
    { rate: 0.002, direction: 'both' as const, seed: 12 },
  ])(
    '$rate of the bytes damaged ($direction): resends until every page is written and verified',
    async (noise) => {
      // docs/flashing.md 3.1: noise toward the board at 1% breaks this bootloader itself.
      const bench = flashBench({ app: arm3rHex() });
      const noisy = faultyTransport(bench.transport(), noise, noise.seed);
      const r = await flash(bench, { transport: noisy });
      if (!r.ok) throw new Error(r.failure.message);
      console.log(
        `[flash ${noise.rate} ${noise.direction}]`,
        JSON.stringify({ ...r.report, noise: noisy.stats }),
      );
      expect(noisy.stats.damagedToBoard + noisy.stats.damagedToHost).toBeGreaterThan(10);
      expect(r.report.resends).toBeGreaterThan(5);
      await expectFlashedAndRunning(bench);
    },
  );

  it('a reset mid-write (the board restarts its bootloader): verify finds it, the second round writes it right', async () => {
    const bench = flashBench({ app: arm3rHex() });
    const r = await flash(bench, { onProgress: atPage(3, () => bench.board.pressReset()) });
    if (!r.ok) throw new Error(r.failure.message);
    expect(r.report.rounds).toBe(2);
    await expectFlashedAndRunning(bench);
  });

  it('a verify mismatch (two damaged bytes the XOR misses): found, written again; if it stays, says where', async () => {
    // Flip the same bit of two data bytes of page 2's write: the checksum still matches.
    const spoil = (times: number) => (b: Uint8Array) => {
      if (b[0] !== CMD.PROGRAM_FLASH_ISP || times <= 0) return b;
      const data = b.subarray(10);
      if (data[0] !== image[512] || data[1] !== image[513]) return b;
      times--;
      const c = b.slice();
      c[10 + 17] = c[10 + 17]! ^ 0x04;
      c[10 + 18] = c[10 + 18]! ^ 0x04;
      return c;
    };
    const bench = flashBench({ app: arm3rHex() });
    const once = await flash(bench, { transport: editing(bench.transport(), { toBoard: spoil(1) }) });
    expect(once.ok && once.report.rounds).toBe(2);
    await expectFlashedAndRunning(bench);

    const always = await flash(bench, { transport: editing(bench.transport(), { toBoard: spoil(99) }) });
    expect(always).toEqual({
      ok: false,
      failure: {
        kind: 'verify',
        address: 512 + 17,
        message: expect.stringMatching(
          /^The board's flash differs from the image at 0x00211 after writing it 3 times\./,
        ),
      },
    });
  });

  it('a slow host (25 ms each way on every message) flashes; a stall past the bootloader’s 5 s recovers by a reset', async () => {
    const slow = flashBench({ app: arm3rHex(), latencyMs: 25 });
    const r = await flash(slow);
    if (!r.ok) throw new Error(r.failure.message);
    expect(r.report.timeouts).toBe(0);
    await expectFlashedAndRunning(slow);

    // The host stops for 6 s at page 3: the bootloader gives up and starts the half-written
    // program, which does not answer; the flasher resets the board and writes it all again.
    const bench = flashBench({ app: arm3rHex() });
    let held = false;
    const stalling: ByteTransport = {
      ...bench.transport(),
      write: async (bytes) => {
        if (held) {
          held = false;
          await new Promise<void>((res) => bench.clock.setTimeout(res, 6000));
        }
        return bench.transport().write(bytes);
      },
    };
    const s = await flash(bench, { transport: stalling, onProgress: atPage(3, () => (held = true)) });
    if (!s.ok) throw new Error(s.failure.message);
    expect(s.report.recoveries).toBe(1);
    await expectFlashedAndRunning(bench);
  });
  it('a write the port never finishes (a wedged adapter): stopped as stalled within its bound, nothing hangs', async () => {
    const bench = flashBench({ app: arm3rHex() });
    const inner = bench.transport();
    let writes = 0;
    const wedged: ByteTransport = {
      // From the 12th message on (page 3 or so), the port takes nothing and never says so.
      write: (b) => (++writes >= 12 ? new Promise<void>(() => undefined) : inner.write(b)),
      onData: (l) => inner.onData(l),
      onClose: (l) => inner.onClose(l),
      close: () => inner.close(),
    };
    const t0 = bench.now();
    const r = await bench.settle(
      flashImage(wedged, image, { clock: bench.clock, reset: () => bench.reset() }),
      15_000,
    );
    expect(r).toEqual({
      ok: false,
      failure: {
        kind: 'stalled',
        message: expect.stringMatching(
          /^The port stopped taking bytes \(a write to the port did not finish within 10\.\d s\) while writing page \d of 6: .*unplug the board, plug it back in and install again\.$/,
        ),
      },
    });
    // Its wire time plus 10 s, on the board's clock: not the 300 s and more it used to wait.
    expect(bench.now() - t0).toBeLessThan(11_000);
  });

  it('a reset that fails or never finishes: says so, carries on without resets, and flashes', async () => {
    for (const reset of [
      () => Promise.reject(new Error('Inappropriate ioctl for device')),
      () => new Promise<void>(() => undefined),
    ]) {
      const bench = flashBench({ app: arm3rHex() });
      await bench.reset(); // opening the port reset it
      const notices: string[] = [];
      const r = await flash(bench, { reset, onNotice: (m) => notices.push(m) });
      expect(r.ok).toBe(true);
      expect(notices).toHaveLength(1);
      expect(notices[0]).toMatch(
        /^The port cannot reset the board \((Inappropriate ioctl for device|it did not finish within 0.5 s)\); carrying on without resets/,
      );
      await expectFlashedAndRunning(bench);
    }
  });
});
