/**
 * A Mega 2560 with the real stk500v2 bootloader (Debian's arduino-core-avr build, the one real
 * Megas ship) in avr8js, on the board desk (src/virtual-arduino/desk.ts) with a host: for the
 * flasher's tests and figures, on simulated time only.
 *
 * - `transport`: the host's end of the USB cable, a ByteTransport (what Web Serial gives the page).
 *   The host's writes reach the board's wire, and the board's bytes reach the host, `latencyMs`
 *   later (a USB-serial adapter's latency; 0 = at the next host step).
 * - `reset()`: the DTR pulse a host gives through setSignals, the seam flashImage's `reset` uses.
 * - `run(ms)` / `settle(promise)`: steps the board `stepMs` at a time, delivering bytes and firing
 *   the host's timers (the flasher's, on `clock`) in between.
 * - `unplug()`: the cable comes out; the host's transport closes; `replug()` opens a new one
 *   (the host opening the port: DTR resets the board).
 */
import { readFileSync } from 'node:fs';
import type { Clock } from '../../src/clock';
import type { ByteTransport } from '../../src/link/transport';
import type { VirtualBoard } from '../../src/virtual-arduino/board';
import { BoardDesk } from '../../src/virtual-arduino/desk';
import { parseIntelHex, type FlashImage } from '../../src/virtual-arduino/hex';

/** Where Debian's arduino-core-avr installs the Mega 2560's bootloader (GPL-2.0; scripts/setup.sh installs it). */
export const BOOTLOADER_HEX =
  '/usr/share/arduino/hardware/arduino/avr/bootloaders/stk500v2/stk500boot_v2_mega2560.hex';

export function bootloaderHex(): string {
  try {
    return readFileSync(BOOTLOADER_HEX, 'utf8');
  } catch (e) {
    throw new Error(`${BOOTLOADER_HEX} is missing: install arduino-core-avr (bash scripts/setup.sh)`, {
      cause: e,
    });
  }
}

export interface BenchOptions {
  /** The application flashed at the start (default none: a board with only its bootloader). */
  readonly app?: string | FlashImage | null;
  /** Host step (default 0.1 ms). */
  readonly stepMs?: number;
  /** One-way latency of the host's USB-serial link (default 0). */
  readonly latencyMs?: number;
  readonly eeprom?: Uint8Array;
  /** Without its bootloader (a board programmed with an ISP programmer); default false. */
  readonly noBootloader?: boolean;
}

export interface FlashBench {
  readonly board: VirtualBoard;
  readonly clock: Clock;
  /** The host's current transport (a new one after replug()). */
  transport(): ByteTransport;
  /** Simulated ms since power-on. */
  now(): number;
  run(ms: number, until?: () => boolean): Promise<void>;
  /** Runs until `p` settles (at most `maxMs` simulated), then returns its value. */
  settle<T>(p: Promise<T>, maxMs: number): Promise<T>;
  /** A DTR pulse: the board resets into its bootloader. */
  reset(): Promise<void>;
  unplug(reason?: string): void;
  replug(): ByteTransport;
  /** Every byte the board sent to the host since the last call, as text (for banners). */
  takeText(): string;
}

export function flashBench(options: BenchOptions = {}): FlashBench {
  const desk = new BoardDesk(options.app ?? null, {
    ...(options.noBootloader ? {} : { bootloader: bootloaderHex() }),
    ...(options.eeprom ? { rig: { eeprom: options.eeprom } } : {}),
    stepMs: options.stepMs ?? 0.1,
    latencyMs: options.latencyMs ?? 0,
  });
  desk.openTransport();
  return {
    board: desk.board,
    clock: desk.clock,
    transport: () => desk.transport!,
    now: () => desk.now(),
    run: (ms, until) => desk.run(ms, until ? { until } : {}),
    settle: (p, maxMs) => desk.settle(p, maxMs),
    reset: () => desk.reset(),
    unplug: (reason) => desk.unplug(reason),
    replug: () => desk.openTransport(),
    takeText: () => desk.takeText(),
  };
}

/**
 * A small image for the fault tests: the uart_echo test program (it prints "ready" when it runs)
 * followed by a table of seeded random bytes, `pages` pages in all.
 */
export function testImage(program: string, pages: number): Uint8Array {
  const bytes = new Uint8Array(pages * 256);
  let x = 0x2545f491;
  for (let i = 0; i < bytes.length; i++) {
    x ^= x << 13;
    x ^= x >>> 17;
    x ^= x << 5;
    bytes[i] = x & 0xff;
  }
  const img = parseIntelHex(program);
  if (img.end > bytes.length) throw new RangeError(`the program is ${img.end} bytes, over ${pages} pages`);
  bytes.set(img.bytes.subarray(0, img.end));
  return bytes;
}
