/**
 * serialport's MockBinding (a port in memory, through the real SerialPortStream and our adapter)
 * with the Virtual Arduino on its other end, for the CLI's --port commands on simulated time; and
 * a port that cannot set its modem signals, as a pty or some USB adapters answer DTR/RTS
 * ("Inappropriate ioctl for device").
 */
import { SerialPortMock } from 'serialport';
import type { PortLike } from '../../cli/link/serial-transport';
import type { BoardDesk } from '../../src/virtual-arduino/desk';

/** `port`, except that setting DTR/RTS fails with ENOTTY, as on a port without modem lines. */
export function withoutModemSignals(port: PortLike): PortLike {
  return new Proxy(port, {
    get(target, key, receiver) {
      if (key === 'set')
        return (_s: unknown, cb: (err: Error | null) => void) =>
          queueMicrotask(() =>
            cb(Object.assign(new Error('Inappropriate ioctl for device'), { code: 'ENOTTY' })),
          );
      const v: unknown = Reflect.get(target, key, receiver);
      return typeof v === 'function' ? (v as (...a: unknown[]) => unknown).bind(target) : v;
    },
  });
}

/**
 * A mock port at `path` whose other end is `desk`'s USB cable: what the host writes reaches the
 * board after the desk's next step, what the board sends arrives as the port's data. Call
 * `bridge.step()` from the desk's afterStep.
 */
export function mockPortTo(path: string): {
  port: SerialPortMock;
  connect(desk: BoardDesk): void;
  step(): void;
} {
  SerialPortMock.binding.createPort(path, { record: true });
  const port = new SerialPortMock({ path, baudRate: 115200, autoOpen: false });
  let forwarded = 0;
  let cable: ReturnType<BoardDesk['openTransport']> | null = null;
  return {
    port,
    connect(desk) {
      cable = desk.openTransport();
      cable.onData((b) => port.port?.emitData(Buffer.from(b)));
    },
    step() {
      const rec = port.port?.recording;
      if (cable && rec && rec.length > forwarded) {
        void cable.write(Uint8Array.from(rec.subarray(forwarded)));
        forwarded = rec.length;
      }
    },
  };
}
