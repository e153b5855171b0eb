/**
 * A real board over a serial port in Node: the `serialport` package's port as the ByteTransport
 * the link and the flasher speak through (the page uses Web Serial for the same thing).
 *
 * - `write` resolves when the bytes are drained to the operating system;
 * - data arrives in the chunks the driver hands over;
 * - `onClose` reports an unplugged cable once, in plain words (`close` with err.disconnected);
 * - `setSignals` drives DTR and RTS: a DTR pulse resets a Mega (the USB chip's DTR reaches the
 *   reset pin through a 100 nF capacitor), which is how avrdude and the IDE start its bootloader.
 *
 * The serialport package is loaded only when a port is opened, so `--virtual` works on a machine
 * where its native binding cannot load.
 */
import { TransportEvents, type ByteTransport } from '../../src/link/transport';
import { linkFailure } from '../exit-codes';

/** What the adapter needs of serialport's SerialPortStream (SerialPort and SerialPortMock are both). */
export interface PortLike {
  readonly path: string;
  open(cb: (err: Error | null) => void): void;
  write(data: Uint8Array, cb?: (err: Error | null | undefined) => void): boolean;
  drain(cb: (err: Error | null) => void): void;
  set(signals: { dtr?: boolean; rts?: boolean }, cb: (err: Error | null) => void): void;
  close(cb?: (err: Error | null) => void): void;
  on(event: 'data', fn: (chunk: Buffer) => void): unknown;
  on(event: 'close', fn: (err?: Error & { disconnected?: boolean }) => void): unknown;
  on(event: 'error', fn: (err: Error) => void): unknown;
  readonly isOpen: boolean;
}

export interface SerialTransport extends ByteTransport {
  setSignals(signals: { dataTerminalReady?: boolean; requestToSend?: boolean }): Promise<void>;
}

const call = (fn: (cb: (err: Error | null | undefined) => void) => void) =>
  new Promise<void>((resolve, reject) => fn((err) => (err ? reject(err) : resolve())));

/** Opens `port` and wraps it. @throws CliError (exit 3) when it cannot be opened. */
export async function serialTransport(port: PortLike): Promise<SerialTransport> {
  const events = new TransportEvents();
  port.on('data', (chunk) =>
    events.emitData(new Uint8Array(chunk.buffer, chunk.byteOffset, chunk.byteLength)),
  );
  port.on('close', (err) =>
    events.emitClose(
      err
        ? `the port ${port.path} closed: ${err.disconnected ? 'the board was unplugged' : err.message}`
        : null,
    ),
  );
  port.on('error', (err) => events.emitClose(`the port ${port.path} failed: ${err.message}`));
  try {
    await call((cb) => port.open(cb));
  } catch (e) {
    throw linkFailure(`cannot open ${port.path}: ${e instanceof Error ? e.message : String(e)}${hint(e)}`);
  }
  return {
    async write(bytes) {
      if (events.isClosed) throw new Error(`the port ${port.path} is closed`);
      await call((cb) => port.write(bytes, cb));
      await call((cb) => port.drain(cb));
    },
    onData: (l) => events.onData(l),
    onClose: (l) => events.onClose(l),
    async close() {
      if (port.isOpen) await call((cb) => port.close(cb)).catch(() => undefined);
      events.emitClose(null);
    },
    async setSignals(s) {
      await call((cb) =>
        port.set(
          {
            ...(s.dataTerminalReady !== undefined ? { dtr: s.dataTerminalReady } : {}),
            ...(s.requestToSend !== undefined ? { rts: s.requestToSend } : {}),
          },
          cb,
        ),
      );
    },
  };
}

function hint(e: unknown): string {
  const m = e instanceof Error ? e.message : '';
  if (/EACCES|Permission denied/i.test(m))
    return ' (on Linux, add yourself to the dialout group and log in again)';
  if (/ENOENT|No such file/i.test(m))
    return ' (is the board plugged in? `ls /dev/ttyACM* /dev/ttyUSB*` lists the ports)';
  if (/EBUSY|lock/i.test(m)) return ' (another program, such as the page or the Arduino IDE, has it open)';
  return '';
}

/** Opens a real serial port with serialport's native binding. @throws CliError (exit 3) */
export async function openSerialPort(path: string, baudRate: number): Promise<SerialTransport> {
  let SerialPort: typeof import('serialport').SerialPort;
  try {
    ({ SerialPort } = await import('serialport'));
  } catch (e) {
    throw linkFailure(
      `the serialport package cannot load here (${e instanceof Error ? e.message : String(e)}); --virtual works without it`,
    );
  }
  return serialTransport(new SerialPort({ path, baudRate, autoOpen: false }) as unknown as PortLike);
}

/**
 * The Mega's reset into its bootloader, as the page's Reset board does it: DTR and RTS low for
 * 50 ms (the reset capacitor recharges), then high, then avrdude's 50 ms of settling.
 */
export async function pulseReset(t: SerialTransport, sleep: (ms: number) => Promise<void>): Promise<void> {
  await t.setSignals({ dataTerminalReady: false, requestToSend: false });
  await sleep(50);
  await t.setSignals({ dataTerminalReady: true, requestToSend: true });
  await sleep(50);
}
