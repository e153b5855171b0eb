/**
 * The serialport adapter against serialport's own MockBinding (a port in memory): bytes both ways,
 * the modem signals, closing, and a port that cannot be opened.
 */
import { afterEach, describe, expect, it } from 'vitest';
import { SerialPortMock } from 'serialport';
import { asciiBytes } from '../../src/link/transport';
import { CliError, EXIT } from '../exit-codes';
import { serialTransport, type PortLike } from './serial-transport';

const PATH = '/dev/ttyMOCK0';
const mockPort = () => new SerialPortMock({ path: PATH, baudRate: 115200, autoOpen: false });

afterEach(() => SerialPortMock.binding.reset());

describe('serialTransport (serialport MockBinding)', () => {
  it('writes bytes to the port, hands the board’s bytes over, sets DTR and RTS, and closes once', async () => {
    SerialPortMock.binding.createPort(PATH, { record: true });
    const port = mockPort();
    const t = await serialTransport(port as unknown as PortLike);
    await t.write(asciiBytes('N0 $I*1234\n'));
    expect(port.port!.recording.toString('latin1')).toBe('N0 $I*1234\n');

    const got: string[] = [];
    t.onData((b) => got.push(String.fromCharCode(...b)));
    port.port!.emitData('Arm3R 0.1.0 proto:1\n');
    await new Promise((r) => setTimeout(r, 20));
    expect(got.join('')).toBe('Arm3R 0.1.0 proto:1\n');

    await t.setSignals({ dataTerminalReady: false, requestToSend: false });
    await t.setSignals({ dataTerminalReady: true, requestToSend: true });

    const closed: (string | null)[] = [];
    t.onClose((r) => closed.push(r));
    await t.close();
    await t.close();
    expect(port.isOpen).toBe(false);
    expect(closed).toEqual([null]);
    await expect(t.write(asciiBytes('?'))).rejects.toThrow(/the port \/dev\/ttyMOCK0 is closed/);
  });

  it('a port that cannot be opened is a link failure (exit 3) naming the port', async () => {
    const e = await serialTransport(mockPort() as unknown as PortLike).catch((x: unknown) => x);
    expect(e).toBeInstanceOf(CliError);
    expect((e as CliError).code).toBe(EXIT.link);
    expect((e as CliError).message).toMatch(/^cannot open \/dev\/ttyMOCK0: /);
  });
});
