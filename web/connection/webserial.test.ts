/**
 * The Web Serial transport against a scripted SerialPort in Node (streams are Node's own):
 * bytes both ways, a non-fatal read error (buffer overrun) survived on a new `readable`, unplug
 * reported once, close in order (the port refuses to close while a stream is locked), and the
 * messages for the errors a user can meet.
 */
import { afterEach, beforeEach, describe, expect, it } from 'vitest';
import { describeOpenError, identifyPort, openSerialTransport, pulseReset, BUFFER_SIZE } from './webserial';
import { SHOW_ALL_PORTS_LABEL } from './webserial-errors';

class FakePort {
  readable: ReadableStream<Uint8Array> | null = null;
  writable: WritableStream<Uint8Array> | null = null;
  ctrl: ReadableStreamDefaultController<Uint8Array> | null = null;
  written: number[] = [];
  opened: { baudRate: number; bufferSize?: number } | null = null;
  closed = false;
  readables = 0;
  open(o: { baudRate: number; bufferSize?: number }) {
    this.opened = o;
    this.newReadable();
    this.writable = new WritableStream({ write: (c) => void this.written.push(...c) });
    return Promise.resolve();
  }
  newReadable() {
    this.readables++;
    this.readable = new ReadableStream({ start: (c) => void (this.ctrl = c) });
  }
  close() {
    if (this.readable?.locked || this.writable?.locked)
      return Promise.reject(new TypeError('Cannot cancel a locked stream'));
    this.closed = true;
    return Promise.resolve();
  }
  getInfo() {
    return { usbVendorId: 0x2341, usbProductId: 0x0042 };
  }
  signals: string[] = [];
  setSignals(s: SerialOutputSignals) {
    this.signals.push(`DTR=${s.dataTerminalReady} RTS=${s.requestToSend}`);
    return Promise.resolve();
  }
}

/** A port that is open already (Chrome: open() is InvalidStateError) until it is closed. */
class LeftOpenPort extends FakePort {
  isOpen = true;
  opens = 0;
  override open(o: { baudRate: number; bufferSize?: number }) {
    this.opens++;
    if (this.isOpen)
      return Promise.reject(new DOMException('The port is already open.', 'InvalidStateError'));
    this.isOpen = true;
    return super.open(o);
  }
  override close() {
    const r = super.close();
    return r.then(() => void (this.isOpen = false));
  }
}

const serial = new EventTarget();
beforeEach(() => {
  (globalThis as unknown as { navigator: unknown }).navigator = { serial };
});
afterEach(() => {
  delete (globalThis as unknown as { navigator?: unknown }).navigator;
});
const tick = () => new Promise((r) => setTimeout(r, 5));

describe('openSerialTransport', () => {
  it('opens at 115200 with a large buffer, moves bytes both ways and closes in order', async () => {
    const port = new FakePort();
    const t = await openSerialTransport(port as unknown as SerialPort);
    expect(port.opened).toMatchObject({ baudRate: 115200, bufferSize: BUFFER_SIZE });
    expect(BUFFER_SIZE).toBeGreaterThan(255);
    const got: number[] = [];
    t.onData((b) => got.push(...b));
    port.ctrl!.enqueue(Uint8Array.from([0x6f, 0x6b]));
    await t.write(Uint8Array.from([0x3f]));
    await tick();
    expect(got).toEqual([0x6f, 0x6b]);
    expect(port.written).toEqual([0x3f]);
    const closes: (string | null)[] = [];
    t.onClose((r) => closes.push(r));
    await t.close();
    expect(port.closed).toBe(true); // reader cancelled and writer released before close()
    expect(closes).toEqual([null]);
  });

  it('survives a buffer overrun (a non-fatal error) on a new readable', async () => {
    const port = new FakePort();
    const t = await openSerialTransport(port as unknown as SerialPort);
    const got: number[] = [];
    t.onData((b) => got.push(...b));
    const old = port.ctrl!;
    port.newReadable(); // Chrome offers a new stream after a non-fatal error
    old.error(new DOMException('Buffer overrun', 'BufferOverrunError'));
    await tick();
    port.ctrl!.enqueue(Uint8Array.from([0x41]));
    await tick();
    expect(got).toEqual([0x41]);
    expect(port.readables).toBe(2);
    await t.close();
    expect(port.closed).toBe(true);
  });

  it('an unplug (the device lost) closes the transport once, with the reason', async () => {
    const port = new FakePort();
    const t = await openSerialTransport(port as unknown as SerialPort);
    const closes: (string | null)[] = [];
    t.onClose((r) => closes.push(r));
    port.ctrl!.error(new DOMException('The device has been lost.', 'NetworkError'));
    const ev = new Event('disconnect');
    Object.defineProperty(ev, 'target', { value: port });
    serial.dispatchEvent(ev);
    await tick();
    expect(closes).toHaveLength(1);
    expect(closes[0]).toMatch(/unplugged/);
    await expect(t.write(Uint8Array.from([1]))).rejects.toThrow(/closed/);
  });

  it('says what to do for each way opening can fail', async () => {
    const failing = {
      open: () => Promise.reject(new DOMException('Failed to open serial port.', 'NetworkError')),
    };
    await expect(openSerialTransport(failing as unknown as SerialPort)).rejects.toThrow(
      /Serial Monitor.*dialout/s,
    );
    expect(describeOpenError(new DOMException('No port selected by the user.', 'NotFoundError'))).toMatch(
      /No port was chosen/,
    );
    expect(describeOpenError(new DOMException('Must be handling a user gesture', 'SecurityError'))).toMatch(
      /right after a click/,
    );
    expect(describeOpenError(new DOMException('The port is already open.', 'InvalidStateError'))).toMatch(
      /still open from an earlier connection .* Unplug the board’s USB cable, plug it back in/,
    );
    expect(describeOpenError(new DOMException('none', 'NotFoundError'), false)).toMatch(
      new RegExp(`tick “${SHOW_ALL_PORTS_LABEL.replace(/[()]/g, '\\$&')}” under Connect`),
    );
    expect(describeOpenError(new Error('weird'))).toMatch(/could not be opened \(weird\)/);
  });

  it('a port left open by an earlier connection whose teardown failed is closed and opened again', async () => {
    // The earlier transport's teardown failed half-way: its reader still holds the stream.
    const port = new LeftOpenPort();
    port.isOpen = false;
    const first = await openSerialTransport(port as unknown as SerialPort);
    const closeRejects = port.close.bind(port);
    port.close = () => Promise.reject(new TypeError('Cannot cancel a locked stream'));
    await first.close(); // closing failed: the port is still open
    port.close = closeRejects;
    expect(port.isOpen).toBe(true);
    // The next Connect: InvalidStateError, then our own earlier teardown and close, then open again.
    const t = await openSerialTransport(port as unknown as SerialPort);
    expect(port.opens).toBe(3);
    const got: number[] = [];
    t.onData((b) => got.push(...b));
    port.ctrl!.enqueue(Uint8Array.from([0x6f]));
    await tick();
    expect(got).toEqual([0x6f]);
    await t.close();
  });

  it('a port left open by someone else with its streams free is closed and opened again too', async () => {
    const port = new LeftOpenPort();
    port.readable = new ReadableStream();
    port.writable = new WritableStream();
    const t = await openSerialTransport(port as unknown as SerialPort);
    expect(port.opens).toBe(2);
    await t.close();
  });

  it('a port that stays open after closing: the message says to replug, not to disconnect first', async () => {
    const port = new LeftOpenPort();
    port.close = () => Promise.reject(new TypeError('Cannot cancel a locked stream'));
    await expect(openSerialTransport(port as unknown as SerialPort)).rejects.toThrow(/plug it back in/);
  });
});

describe('resetting the board through the port', () => {
  it('Reset board is DTR and RTS off, then on (the edge that resets a Mega), as the IDE does', async () => {
    const port = new FakePort();
    const waits: number[] = [];
    await pulseReset(port as unknown as SerialPort, async (ms) => void waits.push(ms));
    expect(port.signals).toEqual(['DTR=false RTS=false', 'DTR=true RTS=true']);
    expect(waits).toEqual([50, 50]);
  });

  it('a port without signals: the message says to press the reset button', async () => {
    const port = new FakePort();
    port.setSignals = () =>
      Promise.reject(new DOMException('Failed to set control signals.', 'NetworkError'));
    await expect(pulseReset(port as unknown as SerialPort, async () => undefined)).rejects.toThrow(
      /press the reset button on the board/,
    );
  });

  it('Identify opens the port, pulses and closes it', async () => {
    const port = new FakePort();
    await identifyPort(port as unknown as SerialPort);
    expect(port.opened).not.toBeNull();
    expect(port.signals).toHaveLength(2);
    expect(port.closed).toBe(true);
  });
});
