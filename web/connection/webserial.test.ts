/**
 * The Web Serial transport against a scripted SerialPort in Node (streams are Node's own):
 * bytes both ways, a non-fatal read error (buffer overrun) survived on a new `readable`, unplug
 * reported once, close in order (the port refuses to close while a stream is locked), and the
 * messages for the errors a user can meet.
 */
import { afterEach, beforeEach, describe, expect, it } from 'vitest';
import { describeOpenError, openSerialTransport, BUFFER_SIZE } from './webserial';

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
      /already open in this page/,
    );
    expect(describeOpenError(new Error('weird'))).toMatch(/could not be opened \(weird\)/);
  });
});
