/**
 * The Virtual Arduino's page side (virtual-arduino.ts) over a stand-in Worker: a port opened
 * again gets only what the board sent after that open. A slice's bytes posted by the worker
 * before it saw the open can still be queued for the page (after a flash, the new firmware's
 * banner); passed on, the link took them for this open's banner and answered while the board
 * was resetting into its bootloader, which held the board there past the link's silence limit.
 */
import { afterEach, expect, it, vi } from 'vitest';
import type { FromBoard, ToBoard } from '../../src/virtual-arduino/worker';
import { VirtualArduino } from './virtual-arduino';

/** A Worker that records what the page posts and lets the test answer as the board. */
class StandInWorker {
  static last: StandInWorker | null = null;
  readonly posted: ToBoard[] = [];
  private readonly listeners: ((ev: { data: FromBoard }) => void)[] = [];
  constructor() {
    StandInWorker.last = this;
  }
  addEventListener(type: string, l: (ev: { data: FromBoard }) => void): void {
    if (type === 'message') this.listeners.push(l);
  }
  postMessage(m: ToBoard): void {
    this.posted.push(m);
    if (m.type === 'boot') queueMicrotask(() => this.answer({ type: 'booted', ms: 1 }));
  }
  answer(m: FromBoard): void {
    for (const l of this.listeners) l({ data: m });
  }
  terminate(): void {}
}

afterEach(() => {
  vi.unstubAllGlobals();
});

it('passes on only the bytes sent after the port’s last open', async () => {
  vi.stubGlobal('Worker', StandInWorker);
  vi.stubGlobal('fetch', async () => new Response(':00000001FF\n'));
  const va = new VirtualArduino('arm3r.hex');
  const bytes = (s: string) => Uint8Array.from(s, (c) => c.charCodeAt(0));
  const first = await va.openTransport();
  const w = StandInWorker.last!;
  const opens = w.posted.filter((m) => m.type === 'open');
  expect(opens).toEqual([{ type: 'open', port: 1 }]);
  const seenFirst: string[] = [];
  first.onData((b) => seenFirst.push(String.fromCharCode(...b)));
  w.answer({ type: 'data', bytes: bytes('Arm3R banner\n'), simMs: 10, port: 1 });
  expect(seenFirst).toEqual(['Arm3R banner\n']);

  const second = await va.openTransport();
  const seen: string[] = [];
  second.onData((b) => seen.push(String.fromCharCode(...b)));
  expect(w.posted.filter((m) => m.type === 'open').at(-1)).toEqual({ type: 'open', port: 2 });
  // Queued before the worker saw open 2: dropped. After it: passed on.
  w.answer({ type: 'data', bytes: bytes('late banner\n'), simMs: 20, port: 1 });
  w.answer({ type: 'data', bytes: bytes('new banner\n'), simMs: 900, port: 2 });
  expect(seen).toEqual(['new banner\n']);
  // The board's time still moves on with every report, the dropped one included.
  expect(va.clock.now()).toBeGreaterThanOrEqual(900);
});
