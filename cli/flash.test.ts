/**
 * `arm3r flash --virtual`: src/flash's flashImage through the command line onto a Virtual Arduino
 * that has only the Mega's real stk500v2 bootloader (the image the page ships, or Debian's), on
 * simulated time; then our firmware's banner comes up.
 */
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { runCli, scratchDir } from '../test-support/cli/run-cli';
import { buildFixture } from '../test-support/virtual-arduino/avr-fixtures/build';

const dir = scratchDir();

describe('arm3r flash --virtual', { timeout: 600_000 }, () => {
  it('installs the shipped firmware through the real bootloader, verifies it, and the board starts it', async () => {
    const r = await runCli(['flash', '--virtual'], dir);
    expect(r.code).toBe(0);
    expect(r.out).toMatch(
      /^Flashed \d+ bytes \(\d+ pages\) to the Virtual Arduino through its bootloader AVRISP_2 .* and verified them: [\d.]+ s \(write [\d.]+ s, verify [\d.]+ s\)\.\n/,
    );
    expect(r.out).toMatch(/The board started: Arm3R \d+\.\d+\.\d+ proto:\d+ caps:[^\n]*crc16\n/);
    // Progress on stderr: the image, each phase, every tenth of the bytes written and verified.
    expect(r.err).toMatch(/^image: .*web\/public\/firmware\/arm3r\.hex\nsync\n/);
    expect(r.err).toMatch(/^write: 50% \(\d+ of \d+ bytes\)$/m);
    expect(r.err).toMatch(/^verify: 100% \(\d+ of \d+ bytes\)$/m);
    expect(r.err).toMatch(/^done$/m);
  });

  it('--hex with a student’s own program: prints what it prints on its serial port', async () => {
    writeFileSync(join(dir, 'echo.hex'), buildFixture('uart_echo'));
    const r = await runCli(['flash', '--virtual', '--hex', 'echo.hex'], dir);
    expect(r.code).toBe(0);
    expect(r.out).toMatch(/^Flashed \d+ bytes \(\d+ pages\) to the Virtual Arduino/);
    expect(r.out).toMatch(
      /\nThe board started its program; what it printed on its serial port in its first 3 s:\nready\n$/,
    );
    expect(r.out).not.toMatch(/Arm3R banner/);
  });

  it('refuses a file that is not Intel HEX as bad usage (exit 2), before touching a board', async () => {
    writeFileSync(join(dir, 'blink.hex'), 'this is not a hex file\n');
    const r = await runCli(['flash', '--virtual', '--hex', 'blink.hex'], dir);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(/^image: blink\.hex\narm3r: --hex: /);
    expect(r.err).not.toMatch(/sync/);
  });

  it.each([
    [['flash'], /say which board: --port <path> .* or --virtual/],
    [['flash', '--virtual', '--hex', 'none.hex'], /--hex: cannot read none\.hex \(ENOENT\)/],
    [['flash', '--port', '/dev/ttyACM0', '--baud', 'fast'], /It must be a number from 1200 to 2000000 baud/],
  ])('%j is bad usage (exit 2)', async (argv, message) => {
    const r = await runCli(argv, dir);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(message);
  });

  it('--help says what it does and the exit codes', async () => {
    const r = await runCli(['flash', '--help'], dir);
    expect(r.code).toBe(0);
    expect(r.out).toMatch(/^Usage: arm3r flash \[options\]/);
    expect(r.out).toMatch(/Exit codes: 0 flashed and verified/);
  });
});
