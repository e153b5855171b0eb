/**
 * The Virtual Arduino's worker loop (worker.ts) with a fake worker scope and the real clock: it
 * boots the firmware, runs it in real time, passes bytes both ways only while the port is open,
 * reports telemetry (LCD text, speed) and stops on a fatal error with a message.
 */
import { beforeAll, expect, it } from 'vitest';
import { buildFirmware } from '../../tools/firmware-image';
import { serveBoard, type BoardScope, type FromBoard, type ToBoard } from './worker';

let hex = '';
beforeAll(() => {
  hex = buildFirmware();
}, 180_000);

function fakeScope() {
  const got: FromBoard[] = [];
  let listener: ((ev: { data: ToBoard }) => void) | null = null;
  const scope: BoardScope = {
    postMessage: (m) => got.push(m),
    addEventListener: (_t, l) => (listener = l),
  };
  serveBoard(scope, { telemetryMs: 50 });
  const send = (m: ToBoard) => listener!({ data: m });
  const text = () =>
    got
      .filter((m): m is Extract<FromBoard, { type: 'data' }> => m.type === 'data')
      .map((m) => String.fromCharCode(...m.bytes))
      .join('');
  const until = async (p: () => boolean, ms: number) => {
    const end = Date.now() + ms;
    while (!p() && Date.now() < end) await new Promise((r) => setTimeout(r, 10));
    return p();
  };
  return { got, send, text, until };
}

it(
  'boots the firmware, answers over the open port in real time, reports the LCD, and goes quiet when closed',
  { timeout: 30_000 },
  async () => {
    const w = fakeScope();
    const t0 = performance.now();
    w.send({ type: 'boot', hex });
    w.send({ type: 'open' });
    expect(w.got[0]).toMatchObject({ type: 'booted' });
    expect(await w.until(() => /\[MSG:settings/.test(w.text()), 8000), 'banner and settings message').toBe(
      true,
    );
    expect(w.text()).toMatch(/^Arm3R 0\.1\.0 proto:1 caps:/);
    w.send({ type: 'write', bytes: Uint8Array.from('$L\n', (c) => c.charCodeAt(0)) });
    expect(await w.until(() => /\[LIM:3 0 15000 20000\]/.test(w.text()), 3000)).toBe(true);
    // Telemetry comes every 50 ms of wall time; how many arrived depends on how busy the machine
    // is, so wait for one that shows the LCD drawn rather than counting them.
    const tele = () =>
      w.got.filter((m): m is Extract<FromBoard, { type: 'telemetry' }> => m.type === 'telemetry');
    // The servos' pulses start a little after the LCD is first drawn: wait for both in one report.
    const ready = (m: ReturnType<typeof tele>[number]) =>
      /\S/.test(m.t.lcd.join('')) && m.t.pulseUs.slice(0, 3).every((us) => us !== null);
    expect(await w.until(() => tele().some(ready), 8000)).toBe(true);
    const last = tele().find(ready)!.t;
    expect(last.lcd.join('')).toMatch(/\S/);
    expect(last.pulseUs.slice(0, 3).every((us) => us !== null && Math.abs(us - 1500) < 5)).toBe(true);
    // Real time: simulated time tracks the wall clock (never ahead of it).
    expect(last.timeS).toBeGreaterThan(0.1);
    expect(last.timeS * 1000).toBeLessThanOrEqual(performance.now() - t0 + 15);
    w.send({ type: 'close' });
    const n = w.text().length;
    w.send({ type: 'write', bytes: Uint8Array.from('$L\n', (c) => c.charCodeAt(0)) });
    await new Promise((r) => setTimeout(r, 300));
    expect(w.text().length).toBe(n);
    w.send({ type: 'boot', hex: ':00000001FF\n' + 'garbage' });
    expect(w.got.at(-1)).toMatchObject({ type: 'fatal' });
  },
);

it(
  'numbers each open of the port and says on every byte which open it came out on',
  { timeout: 30_000 },
  async () => {
    const w = fakeScope();
    w.send({ type: 'boot', hex });
    w.send({ type: 'open', port: 7 });
    const data = () => w.got.filter((m): m is Extract<FromBoard, { type: 'data' }> => m.type === 'data');
    const banners = (port: number) =>
      data()
        .filter((m) => m.port === port)
        .map((m) => String.fromCharCode(...m.bytes))
        .join('')
        .match(/Arm3R 0\.1\.0 proto:1/g)?.length ?? 0;
    expect(await w.until(() => banners(7) === 1, 8000), 'the banner on open 7').toBe(true);
    // Opening again resets the board (DTR): its next banner is the new open's, and nothing from
    // before the reopen is numbered with it.
    const before = data().length;
    w.send({ type: 'open' });
    expect(await w.until(() => banners(8) === 1, 8000), 'the banner on open 8').toBe(true);
    expect(
      data()
        .slice(0, before)
        .every((m) => m.port === 7),
    ).toBe(true);
    expect(
      data()
        .slice(before)
        .every((m) => m.port === 8),
    ).toBe(true);
    w.send({ type: 'boot', hex: ':00000001FF\ngarbage' }); // ends the loop
  },
);
