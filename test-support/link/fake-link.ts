/**
 * A ByteTransport wired to the fake firmware, for Node tests (with vitest's fake timers or real
 * ones): the firmware runs in 1 ms steps of the global timer clock, its replies are delivered in
 * chunks of `chunk` bytes (split replies), and hooks let a test damage the bytes on the wire,
 * unplug the cable or reset the board.
 */
import { createFakeFirmware, type FakeFirmware, type FakeFirmwareOptions } from './fake-firmware';
import { TransportEvents, type ByteTransport } from '../../src/link/transport';

export interface FakeLinkOptions extends FakeFirmwareOptions {
  /** Largest chunk the host receives at once (default 7: replies arrive split). */
  readonly chunk?: number;
  /** Rewrites host -> board bytes (damage on the wire); return the bytes to deliver. */
  readonly toBoard?: (bytes: Uint8Array, writeIndex: number) => Uint8Array;
  /** Rewrites board -> host lines (damage on the wire), per line with its index. */
  readonly toHost?: (line: Uint8Array, lineIndex: number) => Uint8Array;
}

export interface FakeLink {
  readonly transport: ByteTransport;
  readonly fw: FakeFirmware;
  /** Everything the host wrote, as text. */
  readonly written: () => string;
  /** The lines the host wrote (real-time bytes, the cancel 0x18 too, dropped), split at line ends. */
  readonly writtenLines: () => string[];
  unplug(reason?: string): void;
  reset(): void;
  stop(): void;
}

export function fakeLink(options: FakeLinkOptions = {}): FakeLink {
  const events = new TransportEvents();
  const chunk = options.chunk ?? 7;
  let out = '';
  let writes = 0;
  let lines = 0;
  const inbox: number[] = [];
  const fw = createFakeFirmware(
    Date.now(),
    (bytes) => {
      const b = options.toHost ? options.toHost(bytes, lines++) : bytes;
      for (const x of b) inbox.push(x);
    },
    options,
  );
  const timer = setInterval(() => {
    fw.advance(Date.now());
    if (inbox.length) {
      const part = inbox.splice(0, chunk);
      events.emitData(Uint8Array.from(part));
      while (inbox.length) events.emitData(Uint8Array.from(inbox.splice(0, chunk)));
    }
  }, 1);
  let open = true;
  const transport: ByteTransport = {
    async write(bytes) {
      if (!open) throw new Error('the port is closed');
      for (const b of bytes) out += String.fromCharCode(b);
      fw.receive(options.toBoard ? options.toBoard(bytes, writes++) : bytes);
    },
    onData: (l) => events.onData(l),
    onClose: (l) => events.onClose(l),
    async close() {
      open = false;
      clearInterval(timer);
      events.emitClose(null);
    },
  };
  return {
    transport,
    fw,
    written: () => out,
    writtenLines: () =>
      out
        // eslint-disable-next-line no-control-regex -- the cancel byte, 0x18
        .replace(/(^|\n)[?!~^\x18]+/g, '$1')
        .split('\n')
        // eslint-disable-next-line no-control-regex -- the cancel byte, 0x18
        .map((l) => l.replace(/^[?!~^\x18]+/, ''))
        .filter(Boolean),
    unplug(reason = 'the USB cable was unplugged') {
      open = false;
      clearInterval(timer);
      events.emitClose(reason);
    },
    reset() {
      fw.reset(Date.now());
    },
    stop() {
      clearInterval(timer);
    },
  };
}
