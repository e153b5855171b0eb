/**
 * Which port Connect opens (serial-ports.ts), against a scripted navigator.serial in Node: the
 * chooser's filters, several allowed ports (the user picks; never the first silently), identical
 * boards numbered, and a replugged board reconnected only when it cannot be another one.
 */
import { afterEach, beforeEach, describe, expect, it } from 'vitest';
import { PORT_FILTERS, portName, SerialPorts } from './serial-ports';

class Port extends EventTarget {
  constructor(readonly info: SerialPortInfo) {
    super();
  }
  getInfo() {
    return this.info;
  }
}
const MEGA = { usbVendorId: 0x2341, usbProductId: 0x0042 };
const CH340 = { usbVendorId: 0x1a86, usbProductId: 0x7523 };

let granted: Port[] = [];
let requests: (SerialPortRequestOptions | undefined)[] = [];
let chosen: Port | null = null;
const serial = Object.assign(new EventTarget(), {
  getPorts: async () => granted,
  requestPort: async (o?: SerialPortRequestOptions) => {
    requests.push(o);
    if (!chosen) throw new DOMException('No port selected by the user.', 'NotFoundError');
    return chosen;
  },
});
const fire = (type: 'connect' | 'disconnect', port: Port) => {
  const ev = new Event(type);
  Object.defineProperty(ev, 'target', { value: port });
  serial.dispatchEvent(ev);
};

beforeEach(() => {
  granted = [];
  requests = [];
  chosen = null;
  (globalThis as unknown as { navigator: unknown }).navigator = { serial };
});
afterEach(() => {
  delete (globalThis as unknown as { navigator?: unknown }).navigator;
});

describe('the ports the page may use', () => {
  it('names what a port is: a Mega, a clone’s USB-serial chip, something else', () => {
    expect(portName(MEGA)).toBe('Arduino Mega 2560 (2341:0042)');
    expect(portName(CH340)).toBe('CH340 USB-serial (1a86:7523)');
    expect(portName({ usbVendorId: 0x1234, usbProductId: 1 })).toBe('USB serial device (1234:0001)');
    expect(portName({})).toBe('serial port (not USB)');
  });

  it('the chooser offers Arduinos, CH340, FTDI and CP210x, or every port with Show all', async () => {
    const ports = new SerialPorts();
    await ports.start();
    chosen = new Port(MEGA);
    expect(await ports.pick()).toBe(chosen);
    expect(requests[0]).toEqual({ filters: [...PORT_FILTERS] });
    expect(PORT_FILTERS.map((f) => f.usbVendorId)).toEqual([0x2341, 0x2a03, 0x1a86, 0x0403, 0x10c4]);
    ports.showAll = true;
    ports.chooseNext = true;
    await ports.pick();
    expect(requests[1]).toEqual({});
  });

  it('one allowed port: Connect opens it without asking', async () => {
    granted = [new Port(MEGA)];
    const ports = new SerialPorts();
    await ports.start();
    expect(await ports.pick()).toBe(granted[0]);
    expect(requests).toEqual([]);
  });

  it('several allowed: nothing opens until the user picks one; identical boards are numbered', async () => {
    const a = new Port(MEGA);
    const b = new Port(CH340);
    const c = new Port(MEGA);
    granted = [a, b, c];
    const ports = new SerialPorts();
    await ports.start();
    expect(ports.selected).toBeNull();
    await expect(ports.pick()).rejects.toThrow(/may use 3 serial ports: choose the board in the Board list/);
    expect(requests).toEqual([]);
    expect(ports.choices().map((x) => [x.label, x.alike])).toEqual([
      ['Arduino Mega 2560, 1 of 2 alike (2341:0042)', 1],
      ['CH340 USB-serial (1a86:7523)', 0],
      ['Arduino Mega 2560, 2 of 2 alike (2341:0042)', 1],
    ]);
    ports.select(c as unknown as SerialPort);
    expect(await ports.pick()).toBe(c);
  });

  it('a replugged board is reconnected when no other allowed port looks like it', async () => {
    const a = new Port(MEGA);
    granted = [a, new Port(CH340)];
    const ports = new SerialPorts();
    await ports.start();
    ports.select(a as unknown as SerialPort);
    ports.used(a as unknown as SerialPort);
    const replugs: Port[] = [];
    ports.onReplug((p) => replugs.push(p as unknown as Port));
    fire('disconnect', a);
    expect(ports.lastUnplugged).toBe(true);
    const back = new Port(MEGA);
    fire('connect', back);
    expect(replugs).toEqual([back]);
    expect(ports.selected).toBe(back);
  });

  it('…but not when two alike are allowed: it asks instead', async () => {
    const a = new Port(MEGA);
    const twin = new Port(MEGA);
    granted = [a, twin];
    const ports = new SerialPorts();
    await ports.start();
    ports.select(a as unknown as SerialPort);
    ports.used(a as unknown as SerialPort);
    const replugs: Port[] = [];
    ports.onReplug((p) => replugs.push(p as unknown as Port));
    fire('disconnect', a);
    fire('connect', new Port(MEGA));
    expect(replugs).toEqual([]);
    expect(ports.selected).toBeNull();
    expect(ports.notice).toMatch(/2 boards look alike: choose it in the Board list/);
  });
});
