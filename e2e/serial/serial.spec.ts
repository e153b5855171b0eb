/**
 * The serial link in the page against a mocked navigator.serial (mock-serial.ts) with the fake
 * Arm3R firmware behind it: connect, move, stream a trajectory, e-stop, unplug and reconnect,
 * and the messages for a busy port and a browser without Web Serial. Each test asserts what was
 * written on the wire.
 */
import { expect, test, type Page } from '@playwright/test';
import { openApp, state } from '../fixtures/app';
import { installMockSerial, mockDo, mockLog, writtenLines, type MockSerialOptions } from './mock-serial';
import { crc16, hex4 } from '../../src/protocol';

const FRAMED = /^N(\d+) (.*)\*([0-9A-F]{4})$/;

/** Every written line is numbered in sequence (resends aside) with a correct CRC. */
function checkFraming(lines: string[]): { n: number; body: string }[] {
  return lines.map((l) => {
    const m = FRAMED.exec(l);
    expect(m, `line “${l}” is framed N<n> ...*CRC`).not.toBeNull();
    expect(hex4(crc16(l.slice(0, l.lastIndexOf('*'))))).toBe(m![3]);
    return { n: Number(m![1]), body: m![2]! };
  });
}

/** Go to the paper's goal (12, 10) and wait until the board has queued a few setpoints. */
async function startStream(page: Page): Promise<void> {
  await page.locator('#pose-x').fill('12');
  await page.locator('#pose-y').fill('10');
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await mockLog(page)).setpoints.length).toBeGreaterThan(5);
}

async function connect(page: Page, options: MockSerialOptions = {}) {
  await installMockSerial(page, options);
  const app = await openApp(page);
  await page.locator('#serial-connect').click();
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)');
  await expect(page.locator('#link-state')).toHaveText('idle');
  return app;
}

test('connect: opened at 115200 with a large buffer, nothing written before the banner, then N0 $I', async ({
  page,
}) => {
  const { problems } = await connect(page);
  const log = await mockLog(page);
  expect(log.requestPortCalls).toBe(1);
  expect(log.opens).toHaveLength(1);
  expect(log.opens[0]!.baudRate).toBe(115200);
  expect(log.opens[0]!.bufferSize).toBeGreaterThan(255);
  expect(log.firstWriteAt[0]!).toBeGreaterThanOrEqual(log.bannerAt[0]!);
  const lines = checkFraming(writtenLines(log));
  expect(lines.slice(0, 2)).toEqual([
    { n: 0, body: '$I' },
    { n: 1, body: '$L' },
  ]);
  // The connection menu shows the serial link, and status polling runs: '?' after '?', never
  // more than the 5 Hz poll's (a busy machine only makes them fewer, so no lower rate is asserted).
  await expect(page.locator('#link-select')).toHaveValue('webserial');
  const polls = async () => (await mockLog(page)).written.split('?').length - 1;
  const t0 = Date.now();
  const p0 = await polls();
  await expect.poll(polls).toBeGreaterThanOrEqual(p0 + 3);
  expect((await polls()) - p0).toBeLessThanOrEqual(((Date.now() - t0) / 1000) * 5 + 2);
  // Feedback angles from the status report: the firmware's start pose (90, -90, 90).
  await expect(page.locator('#serial-f1')).toHaveText('90.00');
  await expect(page.locator('#serial-f2')).toHaveText('-90.00');
  await expect(page.locator('#serial-queue')).toHaveText('0 queued, 32 free of 32');
  expect((await state(page)).qDeg.map((v) => Math.round(v))).toEqual([90, -90, 90]);
  // Inline-style CSP reports come from elsewhere in the page (not the serial panels); the page's
  // own tests own them. Everything else (page errors, third-party requests) must be absent.
  expect(problems().filter((p) => !p.includes('Applying inline style violates'))).toEqual([]);
});

test('a granted port is reopened at load without the chooser; disconnect and connect again', async ({
  page,
}) => {
  await installMockSerial(page, { granted: true });
  await openApp(page);
  await expect(page.locator('#serial-port')).toContainText('Arduino Mega 2560 (2341:0042)');
  await page.locator('#serial-connect').click();
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)');
  expect((await mockLog(page)).requestPortCalls).toBe(0);
  // Disconnect closes in order (the mock's close() rejects while a stream is still locked), so
  // the same port opens again at once.
  await page.locator('#serial-connect').click();
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  await page.locator('#serial-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle');
  const log = await mockLog(page);
  expect(log.opens).toHaveLength(2);
  expect(log.requestPortCalls).toBe(0);
});

test('move: a joint typed in the page goes out as M in 0.01 degree, and the feedback follows', async ({
  page,
}) => {
  await connect(page);
  await page.locator('#joint-1').fill('120');
  await page.locator('#joint-1').press('Enter');
  await expect
    .poll(async () => writtenLines(await mockLog(page)).some((l) => /^N\d+ M 12000 -9000 9000 \d+\*/.test(l)))
    .toBe(true);
  await expect(page.locator('#serial-f1')).toHaveText('120.00', { timeout: 5000 });
  expect((await mockLog(page)).setpoints.at(-1)).toEqual([12000, -9000, 9000, 0]);
});

test('stream a trajectory: every setpoint on the wire in order, within 128 unanswered bytes, none dropped', async ({
  page,
}) => {
  await connect(page);
  await page.locator('#pose-x').fill('12');
  await page.locator('#pose-y').fill('10');
  await page.locator('#pose-phi').fill('90');
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
  await expect.poll(async () => (await state(page)).playback.state, { timeout: 15_000 }).toBe('idle');
  const log = await mockLog(page);
  const lines = checkFraming(writtenLines(log));
  const period = lines.find((l) => l.body.startsWith('$P'));
  expect(period?.body).toBe('$P 20');
  const s = lines.filter((l) => l.body.startsWith('S '));
  expect(s.length).toBeGreaterThan(20);
  // Sequence numbers strictly increasing: nothing needed resending on this clean wire.
  lines.forEach((l, i) => expect(l.n).toBe(i));
  // What the firmware queued is exactly what was sent, in order.
  expect(log.setpoints.slice(-s.length)).toEqual(s.map((l) => l.body.split(' ').slice(1).map(Number)));
  expect(log.dropped).toBe(0);
  expect(log.maxUnanswered).toBeLessThanOrEqual(128);
  expect(log.maxUnanswered).toBeGreaterThan(64);
  // The last setpoint is the IK of the goal; the feedback arrives there and the page says idle.
  const last = s.at(-1)!.body.split(' ').slice(1, 4).map(Number);
  const goal = (await state(page)).targetQDeg!;
  last.forEach((v, j) => expect(Math.abs(v - goal[j]! * 100)).toBeLessThanOrEqual(1));
  await expect(page.locator('#link-state')).toHaveText('idle');
  await expect
    .poll(async () => (await state(page)).qDeg.every((v, j) => Math.abs(v * 100 - last[j]!) < 2), {
      timeout: 3000,
    })
    .toBe(true);
  // The feedback traced in the views: from the start pose (the pen at (9.8, 11.5)) to the goal,
  // however many 5 Hz status reports the machine's speed let in between.
  const trace = (await state(page)).trace;
  expect(Math.hypot(trace[0]!.x - 12, trace[0]!.y - 10)).toBeGreaterThan(2);
  expect(Math.hypot(trace.at(-1)!.x - 12, trace.at(-1)!.y - 10)).toBeLessThan(0.1);
  await expect(page.locator('#serial-stats')).toContainText('rejected 0, resent 0');
});

test('e-stop (Escape) mid-stream: \\n^ on the wire at once, the page and the board latch, $X clears', async ({
  page,
}) => {
  await connect(page);
  await startStream(page);
  await page.keyboard.press('Escape');
  await expect(page.locator('#link-state')).toHaveText('stopped');
  const log = await mockLog(page);
  expect(log.written).toContain('\n^');
  expect(log.state).toBe('Stop');
  await expect.poll(async () => (await state(page)).playback.state).toBe('idle');
  // Nothing more was queued after the stop.
  const queued = (await mockLog(page)).setpoints.length;
  await page.waitForTimeout(300);
  expect((await mockLog(page)).setpoints.length).toBe(queued);
  await expect(page.locator('#link-state')).toHaveText('stopped');
  await page.locator('#link-clear').click();
  await expect(page.locator('#link-state')).toHaveText('idle');
  expect(writtenLines(await mockLog(page)).some((l) => /^N\d+ \$X\*/.test(l))).toBe(true);
  expect((await mockLog(page)).state).toBe('Idle');
});

test('unplug mid-stream: shown at once, the move stops; replug reconnects from a safe state', async ({
  page,
}) => {
  await connect(page);
  await startStream(page);
  await mockDo(page, 'unplug');
  // From the stream's error and the disconnect event, not a timeout: the message says unplugged
  // (a board that goes silent is reported after 1.5 s with another message).
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  await expect(page.locator('#link-msg')).toContainText('unplugged');
  await expect(page.locator('#serial-port')).toContainText('was unplugged: plug it back in');
  await expect.poll(async () => (await state(page)).playback.state).toBe('idle');
  const before = (await mockLog(page)).written.length;
  await mockDo(page, 'replug');
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 5000 });
  const log = await mockLog(page);
  expect(log.opens).toHaveLength(2);
  expect(log.requestPortCalls).toBe(1); // the replugged board is matched by getInfo(), no chooser
  const after = writtenLines({ ...log, written: log.written.slice(before) });
  const lines = checkFraming(after);
  expect(lines[0]).toEqual({ n: 0, body: '$I' });
  expect(lines.some((l) => l.body.startsWith('S '))).toBe(false); // the stream is not resumed
  expect(log.setpoints).toEqual([]); // the new board session queued nothing
});

test('the board resets mid-stream: the stream is aborted and the user is told', async ({ page }) => {
  await connect(page);
  await startStream(page);
  await mockDo(page, 'reset');
  await expect(page.locator('#serial-msg')).toContainText('The board reset by itself', { timeout: 5000 });
  await expect(page.locator('#errors')).toContainText('board reset');
  // Numbering restarted at N0 after the banner; nothing of the old stream was sent again.
  const log = await mockLog(page);
  const tail = log.written.slice(log.written.lastIndexOf('N0 '));
  expect(checkFraming(writtenLines({ ...log, written: tail })).some((l) => l.body.startsWith('S '))).toBe(
    false,
  );
  await expect.poll(async () => (await state(page)).playback.state).toBe('idle');
  await expect(page.locator('#link-state')).toHaveText('idle');
});

test('a port busy in another tab or program: a message that says what to do, including dialout', async ({
  page,
}) => {
  await installMockSerial(page, { busy: true });
  await openApp(page);
  await page.locator('#serial-connect').click();
  await expect(page.locator('#serial-msg')).toContainText('Another program or tab is probably using it');
  await expect(page.locator('#serial-msg')).toContainText('dialout');
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  expect((await mockLog(page)).written).toBe('');
});

test('a browser without Web Serial: the menu says why and the simulated arm still works', async ({
  page,
}) => {
  await page.addInitScript(() => {
    delete (Navigator.prototype as unknown as { serial?: unknown }).serial;
  });
  await openApp(page);
  await expect(page.locator('#link-select option[value="webserial"]')).toBeDisabled();
  await expect(page.locator('#serial-msg')).toContainText('no Web Serial API');
  await expect(page.locator('#serial-connect')).toBeDisabled();
  await expect(page.locator('#link-state')).toHaveText('idle');
});

test('console and calibration: raw lines and their replies; jog and store an offset with $C and $S', async ({
  page,
}) => {
  await connect(page);
  await page.locator('#panel-console > summary').click();
  await page.locator('#console-input').fill('$L');
  await page.locator('#console-input').press('Enter');
  await expect(page.locator('#console-log')).toContainText('< [LIM:2 -12000 0 20000]');
  await expect(page.locator('#console-log')).toContainText('< ok Q32 R128');
  await page.locator('#console-input').fill('M 30000 0 0');
  await page.locator('#console-send').click();
  await expect(page.locator('#console-log')).toContainText('error:24 joint 1 angle 30000 outside 0..18000');

  await page.locator('#panel-calibration > summary').click();
  await page.locator('#cal-read').click();
  await expect(page.locator('#cal-off-1')).toContainText('offset 9000, direction 1');
  await page.getByRole('button', { name: 'Jog joint 1 by 5 deg' }).click();
  await expect(page.locator('#cal-now-1')).toHaveText('95.00°', { timeout: 5000 });
  await page.locator('#cal-ref-1').fill('93.5');
  await page.locator('#cal-set-1').click();
  await expect(page.locator('#cal-msg')).toContainText('offset 8850');
  await page.locator('#cal-save').click();
  await expect(page.locator('#cal-msg')).toContainText('Saved');
  const lines = checkFraming(writtenLines(await mockLog(page))).map((l) => l.body);
  expect(lines).toContain('M 9500 -9000 9000 6000');
  expect(lines).toContain('$C 1 8850 1 1000 1500');
  expect(lines).toContain('$S');
  expect(lines.indexOf('$S')).toBeGreaterThan(lines.indexOf('$C 1 8850 1 1000 1500'));
});
