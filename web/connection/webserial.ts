/**
 * The Web Serial transport: a ByteTransport over a `SerialPort`, and the port bookkeeping the
 * page needs (field notes, section 4):
 *
 * - `requestPort()` only from a click (the Connect button); `getPorts()` at load, so a port the
 *   user already allowed is opened again without the chooser;
 * - `open()` with a `bufferSize` well above the 255-byte default, so nothing is lost while the
 *   page is busy drawing;
 * - one reader: `port.readable` is piped (`pipeTo`, awaitable and cancellable) into the session's
 *   line splitter; after a non-fatal read error (buffer overrun, framing, parity, break) a new
 *   `readable` is taken, and the lost bytes are the protocol's CRC/resend's business;
 * - one long-lived writer;
 * - `connect`/`disconnect` events on `navigator.serial`, matched by `getInfo()` (a replugged
 *   board is a new SerialPort object);
 * - close in order: cancel the reader, await the pipe, release the writer, close the port;
 * - errors that say what to do: port busy in another tab or program, Linux `dialout`, no port
 *   chosen, a browser without Web Serial.
 */
import { TransportEvents, type ByteTransport } from '../../src/link/transport';
import type { ArmModel } from '../../src/arm';
import { SerialLinkConnection } from '../../src/link/connection';
import type { ConnectionEntry } from '../state/connections';

export const BAUD_RATE = 115200;
/** Host-side receive buffer (Chrome's default is 255 bytes). */
export const BUFFER_SIZE = 16384;

/** Why this browser cannot use Web Serial, or null when it can. */
export function webSerialUnavailable(): string | null {
  if (typeof navigator !== 'undefined' && 'serial' in navigator && navigator.serial) {
    if (typeof window !== 'undefined' && window.isSecureContext === false)
      return 'Web Serial needs a secure page: open Arm3R over https:// or from localhost.';
    return null;
  }
  return 'This browser has no Web Serial API (Firefox and Safari do not ship it), so it cannot talk to the Arduino over USB. Use Chrome or Edge on a desktop computer for the real arm; the simulated arm works here.';
}

const NON_FATAL = new Set(['BufferOverrunError', 'BreakError', 'FramingError', 'ParityError']);

const errName = (e: unknown): string => (e instanceof Error || e instanceof DOMException ? e.name : '');

/** A plain-words message for a failure to choose or open a port. */
export function describeOpenError(e: unknown): string {
  const name = errName(e);
  const raw = e instanceof Error || e instanceof DOMException ? e.message : String(e);
  switch (name) {
    case 'NotFoundError':
      return 'No port was chosen. Click Connect and pick the Arduino in the list (it may be called “Arduino Mega 2560”, “USB Serial” or “USB2.0-Serial”); if it is not listed, check the cable (some USB cables only charge).';
    case 'SecurityError':
      return 'The browser refused to show the port list: it only does so right after a click on Connect, and not inside an embedded frame. Click Connect again.';
    case 'InvalidStateError':
      return 'This port is already open in this page: disconnect first, then connect again.';
    case 'NetworkError':
      return (
        'The port could not be opened. Another program or tab is probably using it: close the Arduino IDE’s Serial Monitor, other serial terminals and any other Arm3R tab, then connect again. ' +
        'On Linux, your user must also be allowed to use serial ports: run “sudo usermod -aG dialout $USER”, then log out and back in.'
      );
    default:
      return `The port could not be opened (${raw || name || 'unknown error'}).`;
  }
}

const sameInfo = (a: SerialPortInfo | null, b: SerialPortInfo): boolean =>
  !!a && a.usbVendorId === b.usbVendorId && a.usbProductId === b.usbProductId;

/** A short name for a port: its USB vendor:product ids, or "serial port". */
export function portName(info: SerialPortInfo | null): string {
  if (!info || info.usbVendorId === undefined) return 'serial port';
  const hex = (v: number | undefined) => (v ?? 0).toString(16).padStart(4, '0');
  const known: Record<number, string> = {
    0x2341: 'Arduino',
    0x2a03: 'Arduino',
    0x1a86: 'CH340',
    0x0403: 'FTDI',
    0x10c4: 'CP210x',
  };
  const who = known[info.usbVendorId] ?? 'USB';
  return `${who} ${hex(info.usbVendorId)}:${hex(info.usbProductId)}`;
}

/** Opens the port and returns the byte transport over it. */
export async function openSerialTransport(
  port: SerialPort,
  bufferSize = BUFFER_SIZE,
): Promise<ByteTransport> {
  try {
    await port.open({
      baudRate: BAUD_RATE,
      bufferSize,
      dataBits: 8,
      stopBits: 1,
      parity: 'none',
      flowControl: 'none',
    });
  } catch (e) {
    throw new Error(describeOpenError(e), { cause: e });
  }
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
    await port.close().catch(() => undefined);
  };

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

type PortsListener = () => void;

/**
 * The ports this page may use: the one to open next (granted earlier, or the last one used), and
 * the connect/disconnect events matched by getInfo(). One instance per page.
 */
export class SerialPorts {
  /** The port Connect opens without asking (a granted one), or null: Connect shows the chooser. */
  preferred: SerialPort | null = null;
  /** The last port opened, by its USB ids (a replug is a new SerialPort with the same ids). */
  lastInfo: SerialPortInfo | null = null;
  /** Present: false after its disconnect event, true again after connect. */
  present = false;
  /** Next Connect shows the chooser even when a port is preferred. */
  chooseNext = false;
  private readonly listeners = new Set<PortsListener>();
  private readonly replugListeners = new Set<(port: SerialPort) => void>();
  private started = false;

  /** getPorts() at load, and the connect/disconnect listeners. */
  async start(): Promise<void> {
    if (this.started || webSerialUnavailable()) return;
    this.started = true;
    navigator.serial.addEventListener('connect', (ev) => {
      const port = ev.target as SerialPort;
      const info = port.getInfo();
      if (!this.preferred || sameInfo(this.lastInfo, info)) {
        this.preferred = port;
        this.present = true;
        this.changed();
        if (sameInfo(this.lastInfo, info)) for (const l of [...this.replugListeners]) l(port);
      }
    });
    navigator.serial.addEventListener('disconnect', (ev) => {
      if (ev.target === this.preferred) {
        this.present = false;
        this.changed();
      }
    });
    const granted = await navigator.serial.getPorts().catch(() => [] as SerialPort[]);
    if (granted.length && !this.preferred) {
      this.preferred = granted[0]!;
      this.lastInfo = this.preferred.getInfo();
      this.present = true;
      this.changed();
    }
  }

  /** The port to open: the preferred one, or the user's choice (needs a click: requestPort). */
  async pick(): Promise<SerialPort> {
    const why = webSerialUnavailable();
    if (why) throw new Error(why);
    if (this.preferred && this.present && !this.chooseNext) return this.preferred;
    this.chooseNext = false;
    let port: SerialPort;
    try {
      port = await navigator.serial.requestPort();
    } catch (e) {
      throw new Error(describeOpenError(e), { cause: e });
    }
    this.preferred = port;
    this.present = true;
    this.changed();
    return port;
  }

  /** Called with the transport's port when a link opens. */
  used(port: SerialPort): void {
    this.lastInfo = port.getInfo();
    this.changed();
  }

  onChange(l: PortsListener): () => void {
    this.listeners.add(l);
    return () => this.listeners.delete(l);
  }

  /** The board that was used last came back (a new SerialPort with the same USB ids). */
  onReplug(l: (port: SerialPort) => void): () => void {
    this.replugListeners.add(l);
    return () => this.replugListeners.delete(l);
  }

  private changed(): void {
    for (const l of [...this.listeners]) l();
  }
}

export const serialPorts = new SerialPorts();

/** The serial link the page drives (Web Serial or the Virtual Arduino), or null. */
export function serialLink(app: { readonly connection: unknown }): SerialLinkConnection | null {
  return app.connection instanceof SerialLinkConnection ? app.connection : null;
}

/** A Connection to a real board over Web Serial. */
export function createWebSerialConnection(
  ports: SerialPorts = serialPorts,
  arm?: ArmModel,
): SerialLinkConnection {
  return new SerialLinkConnection({
    kind: 'webserial',
    label: WEBSERIAL_LABEL,
    ...(arm ? { arm } : {}),
    openTransport: async () => {
      const port = await ports.pick();
      const t = await openSerialTransport(port);
      ports.used(port);
      return t;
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
};
