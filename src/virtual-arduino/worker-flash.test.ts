/**
 * Flashing through the Virtual Arduino's worker loop, as the page does (web/flash/virtual-flash.ts):
 * the real bootloader in serveBoard on the real clock, the flasher's timeouts on the board's
 * reported time (a BoardClock that does not run on) with the page's latency allowance, the DTR
 * pulse as the 'signals' message. On a busy machine the worker's slices reach 100 ms of board time
 * and an answer reaches the host only at a slice's end: a clock that ran on between reports made
 * every answer look late (each command resent, sync never reached). Only what happened is
 * asserted, never how long it took.
 */
import { expect, it } from 'vitest';
import { flashImage } from '../flash';
import { TransportEvents, type ByteTransport } from '../link/transport';
import { bootloaderHex } from '../../test-support/flash/flash-bench';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';
import { BoardClock } from './board-clock';
import { serveBoard, type BoardScope, type FromBoard, type ToBoard } from './worker';

it(
  'installs a program through the worker on the board’s reported time, and it runs',
  { timeout: 120_000 },
  async () => {
    let listener: ((ev: { data: ToBoard }) => void) | null = null;
    const clock = new BoardClock(undefined, 0);
    const events = new TransportEvents();
    let led: boolean[] = [];
    const scope: BoardScope = {
      postMessage: (m: FromBoard) => {
        if (m.type === 'booted') clock.restart();
        if (m.type === 'data') {
          events.emitData(m.bytes);
          clock.sync(m.simMs);
        }
        if (m.type === 'telemetry') {
          led.push(m.t.led);
          clock.sync(m.t.timeS * 1000);
        }
      },
      addEventListener: (_t, l) => (listener = l),
    };
    serveBoard(scope);
    const send = (m: ToBoard) => listener!({ data: m });
    send({ type: 'boot', hex: null, bootloader: bootloaderHex() });
    send({ type: 'open' });
    const transport: ByteTransport = {
      write: async (bytes) => send({ type: 'write', bytes: bytes.slice() }),
      onData: (l) => events.onData(l),
      onClose: (l) => events.onClose(l),
      close: async () => send({ type: 'close' }),
    };
    const result = await flashImage(transport, buildFixture('blink'), {
      clock,
      slackMs: 250,
      reset: async () => {
        send({ type: 'signals', dataTerminalReady: false });
        send({ type: 'signals', dataTerminalReady: true });
      },
    });
    expect(result).toMatchObject({ ok: true, report: { rounds: 1, recoveries: 0, left: true } });
    // The blink program runs: the L LED is seen both on and off in the telemetry after the flash.
    led = [];
    const end = Date.now() + 60_000;
    while (!(led.includes(true) && led.includes(false)) && Date.now() < end) {
      await new Promise((r) => setTimeout(r, 50));
    }
    expect(new Set(led)).toEqual(new Set([true, false]));
    send({ type: 'boot', hex: ':00000001FF\ngarbage' }); // a fatal error ends the worker's loop
  },
);
