/**
 * The board desk (desk.ts), the one simulated-time desk of the command line and the Node tests,
 * on a small program (uart_echo: prints "ready", then echoes each byte upper-cased): the host's
 * timers run on the board's time, bytes cross the cable both ways (after its latency), a settle
 * that runs out of board time fails with what it waited for, and the cable's faults (mute,
 * unplug, a rewrite of the host's bytes) do what they say.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';
import { BoardDesk } from './desk';

let echo = '';
beforeAll(() => {
  echo = buildFixture('uart_echo');
}, 180_000);

/** What the host received on `t`, as text. */
function received(t: ReturnType<BoardDesk['openTransport']>): () => string {
  let text = '';
  t.onData((b) => (text += String.fromCharCode(...b)));
  return () => text;
}

describe('the board desk', () => {
  it("runs the host's timers at the board's time, between steps", async () => {
    const desk = new BoardDesk(echo);
    const fired: number[] = [];
    desk.clock.setTimeout(() => fired.push(desk.now()), 25);
    desk.clock.setTimeout(() => fired.push(desk.now()), 5);
    await desk.run(40);
    // Each fires at the end of the 1 ms step in which its time came: 5 and 25 ms of board time.
    expect(fired).toEqual([5, 25].map((t) => expect.closeTo(t, 2)));
    expect(desk.now()).toBeCloseTo(40, 2);
  });

  it('carries bytes both ways: the banner on the first open, an echo, after the latency', async () => {
    const desk = new BoardDesk(echo, { latencyMs: 3, stepMs: 0.5 });
    const t = desk.openTransport();
    const text = received(t);
    await desk.run(20, { until: () => text().includes('ready\n') });
    expect(text()).toBe('ready\n');
    const sent = desk.now();
    await t.write(Uint8Array.from([0x61, 0x72, 0x6d]));
    const got = await desk.settle(
      new Promise<number>((resolve) => t.onData(() => text().endsWith('ARM') && resolve(desk.now()))),
      100,
    );
    // 3 bytes each way at 115200 baud (87 us each) and 3 ms of cable each way: over 6 ms.
    expect(got - sent).toBeGreaterThan(6);
    expect(got - sent).toBeLessThan(9);
    expect(desk.written()).toBe('arm');
  });

  it("fails a settle that runs out of board time with what it waited for, in the board's time", async () => {
    const desk = new BoardDesk(echo, { failure: (m) => new RangeError(m) });
    const never = new Promise<void>(() => undefined);
    await expect(desk.settle(never, 1500, 'the banner')).rejects.toThrow(
      new RangeError("the banner: no end within 2 s of the board's time"),
    );
    expect(desk.now()).toBeCloseTo(1500, 2);
    await expect(desk.settle(never, 50)).rejects.toThrow("the wait: no end within 50 ms of the board's time");
  });

  it('mutes, rewrites and unplugs the cable', async () => {
    const desk = new BoardDesk(echo, { toBoard: (b) => b.map((x) => (x === 0x78 ? 0x79 : x)) });
    const t = desk.openTransport();
    const text = received(t);
    await desk.run(20);
    await t.write(Uint8Array.from([0x78]));
    await desk.run(5);
    // The rewrite happened on the way: the board heard y, not x.
    expect(text()).toBe('ready\nY');
    desk.mute();
    await t.write(Uint8Array.from([0x61]));
    await desk.run(5);
    expect(text()).toBe('ready\nY');
    desk.mute(false);
    let closed: string | null = null;
    t.onClose((r) => (closed = r));
    desk.unplug('pulled');
    await desk.run(1);
    expect(closed).toBe('pulled');
    await expect(t.write(Uint8Array.from([0x61]))).rejects.toThrow('the port is closed');
  });
});
