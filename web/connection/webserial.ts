/**
 * The Web Serial transport: a ByteTransport over a `SerialPort` (field notes, section 4), the
 * board's reset through the port's signals, and the connection menu's entry. Which port to open
 * is serial-ports.ts's business; the error messages are in webserial-errors.ts.
 *
 * - `open()` with a `bufferSize` well above the 255-byte default, so nothing is lost while the
 *   page is busy drawing;
 * - one reader: `port.readable` is piped (`pipeTo`, awaitable and cancellable) into the session's
 *   line splitter; after a non-fatal read error (buffer overrun, framing, parity, break) a new
 *   `readable` is taken, and the lost bytes are the protocol's CRC/resend's business;
 * - one long-lived writer;
 * - a port left open by an earlier connection whose teardown failed (InvalidStateError) is
 *   closed and opened again;
 * - the `disconnect` event ends the transport (unplugged);
 * - close in order: cancel the reader, await the pipe, release the writer, close the port;
 * - Reset board: a DTR/RTS pulse through `setSignals`, as the Arduino IDE resets a Mega.
 */
import { TransportEvents, type ByteTransport } from '../../src/link/transport';
import type { ArmModel } from '../../src/arm';
import { SerialLinkConnection } from '../../src/link/connection';
import { realClock, type Clock } from '../../src/clock';
import type { ConnectionEntry } from '../state/connections';
import { describeOpenError, errName, webSerialUnavailable } from './webserial-errors';
import { serialPorts, type SerialPorts } from './serial-ports';

export { describeOpenError, webSerialUnavailable } from './webserial-errors';
export { portName, serialPorts, PORT_FILTERS } from './serial-ports';

export const BAUD_RATE = 115200;
/** Host-side receive buffer (Chrome's default is 255 bytes). */
export const BUFFER_SIZE = 16384;

const NON_FATAL = new Set(['BufferOverrunError', 'BreakError', 'FramingError', 'ParityError']);

const OPEN_OPTIONS = (bufferSize: number): SerialOptions => ({
  baudRate: BAUD_RATE,
  bufferSize,
  dataBits: 8,
  stopBits: 1,
  parity: 'none',
  flowControl: 'none',
});

/** How to end each transport this page opened, per port, until it has closed (see openPort). */
const openHere = new WeakMap<SerialPort, () => Promise<void>>();

/**
 * Opens the port. A port still open (InvalidStateError: an earlier connection's teardown failed
 * half-way, say a reader that never let go) is closed and opened again, as esptool-js does: first
 * our own earlier transport's close, then whatever streams are left unlocked, then the port.
 * If it still fails, the message says to replug the board, not "disconnect first".
 */
async function openPort(port: SerialPort, options: SerialOptions): Promise<void> {
  try {
    await port.open(options);
    return;
  } catch (e) {
    if (errName(e) !== 'InvalidStateError') throw new Error(describeOpenError(e), { cause: e });
  }
  await openHere
    .get(port)?.()
    .catch(() => undefined);
  if (port.readable && !port.readable.locked) await port.readable.cancel().catch(() => undefined);
  if (port.writable && !port.writable.locked) await port.writable.abort().catch(() => undefined);
  await port.close().catch(() => undefined);
  try {
    await port.open(options);
  } catch (e) {
    throw new Error(describeOpenError(e), { cause: e });
  }
}

/**
 * The Mega's reset from the host, as the Arduino IDE (avrdude -c wiring) gives it: DTR and RTS
 * off, then on. DTR reaches the reset pin through a 100 nF capacitor, so asserting it resets the
 * board into its bootloader. The 50 ms off lets the capacitor recharge (its time constant with the
 * 10 k pull-up is 1 ms); the 50 ms after is avrdude's settling time.
 */
export async function pulseReset(
  port: SerialPort,
  sleep: (ms: number) => Promise<void> = (ms) => new Promise((r) => setTimeout(r, ms)),
): Promise<void> {
  try {
    await port.setSignals({ dataTerminalReady: false, requestToSend: false });
    await sleep(50);
    await port.setSignals({ dataTerminalReady: true, requestToSend: true });
    await sleep(50);
  } catch (e) {
    throw new Error(
      `The board could not be reset from the page (${e instanceof Error ? e.message : String(e)}): press the reset button on the board.`,
      { cause: e },
    );
  }
}

/**
 * Identify: tells two identical boards apart. Opens the port and resets the board (opening does on
 * a Mega, and the pulse does where it does not), so its L LED blinks as the bootloader starts,
 * then closes it. Only for a port not in use.
 */
export async function identifyPort(port: SerialPort): Promise<void> {
  await openPort(port, OPEN_OPTIONS(255));
  try {
    await pulseReset(port);
  } finally {
    await port.close().catch(() => undefined);
  }
}

/** Opens the port and returns the byte transport over it. */
export async function openSerialTransport(
  port: SerialPort,
  bufferSize = BUFFER_SIZE,
): Promise<ByteTransport> {
  await openPort(port, OPEN_OPTIONS(bufferSize));
  const events = new TransportEvents();
  const abort = new AbortController();
  let closing = false;
  let writer: WritableStreamDefaultWriter<Uint8Array> | null = port.writable
    ? port.writable.getWriter()
    : null;

  const reading = (async () => {
    while (!closing && port.readable) {
      const sink = new WritableStream<Uint8Array>({ write: (chunk) => events.emitData(chunk) });
      try {
        await port.readable.pipeTo(sink, { signal: abort.signal });
        return 'the board closed the connection';
      } catch (e) {
        if (closing) return null;
        if (NON_FATAL.has(errName(e))) continue; // bytes were lost; take the new readable
        return errName(e) === 'NetworkError'
          ? 'the USB cable was unplugged (the device was lost)'
          : `reading failed (${String(e)})`;
      }
    }
    return closing ? null : 'the port stopped delivering data';
  })();

  const release = async () => {
    abort.abort();
    await reading.catch(() => undefined);
    if (writer) {
      try {
        writer.releaseLock();
      } catch {
        // a pending write keeps the lock; closing the port ends it
      }
      writer = null;
    }
    const closed = await port.close().then(
      () => true,
      () => false,
    );
    // Not closed (a stream still locked): the next open finds it open and calls this again.
    if (closed && openHere.get(port) === release) openHere.delete(port);
  };
  openHere.set(port, release);

  const onDisconnect = (ev: Event) => {
    if (ev.target === port) void lost('the USB cable was unplugged');
  };
  navigator.serial.addEventListener('disconnect', onDisconnect);

  const lost = async (reason: string) => {
    if (closing) return;
    closing = true;
    navigator.serial.removeEventListener('disconnect', onDisconnect);
    events.emitClose(reason);
    await release();
  };
  void reading.then((reason) => {
    if (reason) void lost(reason);
  });

  return {
    async write(bytes) {
      if (!writer) throw new Error('the port is closed');
      await writer.write(bytes);
    },
    onData: (l) => events.onData(l),
    onClose: (l) => events.onClose(l),
    async close() {
      if (closing) return;
      closing = true;
      navigator.serial.removeEventListener('disconnect', onDisconnect);
      await release();
      events.emitClose(null);
    },
  };
}

/**
 * The clock a Web Serial link's session and streamer run on: the wall clock, as a real board keeps
 * real time. A seam for the e2e build, whose mocked port has the real firmware on a simulated
 * board behind it (web/test-hooks/serial-board.ts): there the link runs on that board's clock, as
 * the Virtual Arduino's does, so a machine too busy to simulate in real time slows the host down
 * with the board instead of timing out on it. Read when a connection is created.
 */
export const webSerialTiming: {
  clock: Clock;
  /**
   * The flasher's clock (web/flash/serial-flash.ts): the wall clock too; in the e2e build the
   * simulated board's time as last reported, never run on, whose answers come at its slices' ends
   * (src/virtual-arduino/board-clock.ts says why a flasher's clock must not run on).
   */
  flashClock: Clock;
} = { clock: realClock, flashClock: realClock };

/** A Connection to a real board over Web Serial. */
export function createWebSerialConnection(
  ports: SerialPorts = serialPorts,
  arm?: ArmModel,
): SerialLinkConnection {
  let open: SerialPort | null = null;
  const clock = webSerialTiming.clock;
  return new SerialLinkConnection({
    kind: 'webserial',
    label: WEBSERIAL_LABEL,
    ...(arm ? { arm } : {}),
    session: { clock },
    openTransport: async () => {
      const port = await ports.pick();
      const t = await openSerialTransport(port);
      open = port;
      ports.used(port);
      return t;
    },
    resetBoard: async () => {
      if (!open) throw new Error('Connect first: the page resets the board through its open port.');
      await pulseReset(open);
    },
  });
}

export const WEBSERIAL_ID = 'webserial';
export const WEBSERIAL_LABEL = 'USB cable (Web Serial)';

/** The connection menu's entry for a real board over USB. */
export const webSerialEntry: ConnectionEntry = {
  id: WEBSERIAL_ID,
  label: WEBSERIAL_LABEL,
  unavailable: webSerialUnavailable,
  create: ({ arm }) => createWebSerialConnection(serialPorts, arm),
  realArm: true,
};
