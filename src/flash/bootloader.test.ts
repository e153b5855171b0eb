/**
 * The flasher against the real Mega 2560 bootloader (stk500boot_v2_mega2560.hex from Debian's
 * arduino-core-avr) running in avr8js, on simulated time.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { flashBench } from '../../test-support/flash/flash-bench';
import { readVectors } from '../../test-support/flash/vectors';
import { encodeFrame } from './frame';
import { flashImage } from './index';
import { parseIntelHex } from './intel-hex';

const appHex = readFileSync(new URL('../../web/public/firmware/arm3r.hex', import.meta.url), 'utf8');

describe('docs/flashing-vectors.txt against the real bootloader', () => {
  it.each(readVectors().sessions)('the bootloader answers session $name byte for byte', async (session) => {
    const bench = flashBench();
    await bench.run(10);
    let got: number[] = [];
    bench.transport().onData((b) => got.push(...b));
    for (const [i, step] of session.steps.entries()) {
      got = [];
      await bench.transport().write(encodeFrame(i + 1, step.body));
      await bench.run(40, () => got.length >= step.answer.length);
      expect(got, `line ${step.line}`).toEqual(Array.from(step.answer));
    }
  });
});

describe('flashImage on the real bootloader', () => {
  it('writes, verifies and starts the Arm3R firmware on a board with only its bootloader', async () => {
    const calibration = Uint8Array.from({ length: 64 }, (_, i) => (i * 37) & 0xff);
    const bench = flashBench({ eeprom: calibration });
    const progress: string[] = [];
    const r = await bench.settle(
      flashImage(bench.transport(), appHex, {
        clock: bench.clock,
        reset: () => bench.reset(),
        onProgress: (p) => progress.push(`${p.phase}:${p.done}`),
      }),
      20_000,
    );
    if (!r.ok) throw new Error(r.failure.message);
    console.log('[flash]', JSON.stringify(r.report));
    const img = parseIntelHex(appHex);
    const pages = Math.ceil(img.end / 256);
    expect(r.report).toMatchObject({
      pages,
      bytes: pages * 256,
      bootloader: 'AVRISP_2 2.10',
      rounds: 1,
      left: true,
    });
    expect(r.report.signature).toEqual([0x1e, 0x98, 0x01]);
    // On simulated time, so a fixed figure: avrdude -c wiring writes and verifies 98 pages in
    // 6.1 s (docs/flashing.md, section 5); per page we must not be slower.
    expect(r.report.ms.total / pages).toBeLessThan(6100 / 98);
    expect(progress[0]).toBe('sync:0');
    expect(progress).toContain('write:12800');
    expect(progress.at(-1)).toBe(`done:${pages * 256}`);
    // EEPROM (the calibration) is not touched by flashing.
    expect(Array.from(bench.board.rig.vm.eeprom.subarray(0, 64))).toEqual(Array.from(calibration));
    expect(Array.from(bench.board.rig.vm.flashBytes().subarray(0, img.end))).toEqual(
      Array.from(img.bytes.subarray(0, img.end)),
    );
    // The bootloader starts the application: its banner follows.
    let text = bench.takeText();
    await bench.run(2000, () => (text += bench.takeText()).includes('Arm3R 0.1.0'));
    expect(text).toMatch(/Arm3R 0\.1\.0 proto:1/);
  }, 600_000);
});
