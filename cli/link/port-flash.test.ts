/**
 * `arm3r flash --port` without a board: the command's flashOnPort on serialport's MockBinding,
 * bridged to a Virtual Arduino with only the Mega's real bootloader, on the board's simulated
 * clock; the port cannot set DTR/RTS, as a pty or some USB adapters cannot.
 */
import { afterEach, describe, expect, it } from 'vitest';
import { SerialPortMock } from 'serialport';
import { bootloaderHex } from '../../test-support/flash/flash-bench';
import { mockPortTo, withoutModemSignals } from '../../test-support/cli/mock-port';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';
import { CliError } from '../exit-codes';
import { flashOnPort } from '../commands/flash';
import { serialTransport, type PortLike } from './serial-transport';
import { BoardDesk } from '../../src/virtual-arduino/desk';

const PATH = '/dev/ttyPTY0';
afterEach(() => SerialPortMock.binding.reset());

async function flashThrough(desk: BoardDesk, bridge: ReturnType<typeof mockPortTo>, hex: string) {
  const transport = await serialTransport(withoutModemSignals(bridge.port as unknown as PortLike));
  bridge.connect(desk);
  // Opening the port reset the board (DTR), as it does a Mega.
  await desk.reset();
  let out = '';
  let err = '';
  const io = { stdout: (t: string) => (out += t), stderr: (t: string) => (err += t), cwd: '.' };
  const result = await desk
    .settle(
      flashOnPort(io, hex, { transport, path: PATH, baud: 115200, clock: desk.clock }),
      60_000,
      'the flash',
    )
    .then(
      () => null,
      (e: unknown) => e,
    );
  return { out, err, result };
}

describe('arm3r flash --port on a port that cannot set DTR/RTS', { timeout: 600_000 }, () => {
  it('says so, carries on without resets (opening the port reset the board) and flashes', async () => {
    const bridge = mockPortTo(PATH);
    const desk = new BoardDesk(null, { bootloader: bootloaderHex(), stepMs: 0.25, afterStep: bridge.step });
    const hex = buildFixture('uart_echo');
    const r = await flashThrough(desk, bridge, hex);
    expect(r.result).toBeNull();
    expect(r.err).toMatch(
      /^note: The port cannot reset the board \(Inappropriate ioctl for device\); carrying on without resets, since opening the port resets a Mega\.$/m,
    );
    expect(r.out).toMatch(
      /^Flashed \d+ bytes \(\d+ pages\) to the board on \/dev\/ttyPTY0 through its bootloader AVRISP_2 2\.10 and verified them/,
    );
    expect(bridge.port.isOpen).toBe(false);
  });

  it('with no bootloader answering either, says to press the reset button', async () => {
    const bridge = mockPortTo(PATH);
    // A board without a bootloader: the echo program runs.
    const desk = new BoardDesk(buildFixture('uart_echo'), { stepMs: 0.25, afterStep: bridge.step });
    const r = await flashThrough(desk, bridge, buildFixture('blink'));
    expect(r.result).toBeInstanceOf(CliError);
    expect((r.result as CliError).message).toMatch(
      /^No bootloader answered on this port\. .* The port could not reset the board \(Inappropriate ioctl for device\): press the board's reset button and install again straight away/,
    );
  });
});
