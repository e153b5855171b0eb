/**
 * The serial link in the page against a mocked navigator.serial (mock-serial.ts) with the real
 * Arm3R firmware behind it (the shipped image on a simulated Mega, web/test-hooks/serial-board.ts):
 * connect, move, stream a trajectory, e-stop, unplug and reconnect, and the messages for a busy
 * port and a browser without Web Serial. Each test asserts what was written on the wire and what
 * the firmware answered. The board keeps its own time (slower than real time on a busy machine),
 * and the page's link runs on it; waits for the board are generous.
 */
import { expect as baseExpect, test, type Page } from '@playwright/test';
import { openApp, state } from '../fixtures/app';
import {
  installMockSerial,
  mockDo,
  mockLog,
  writtenLines,
  type MockLog,
  type MockSerialOptions,
} from './mock-serial';
import { crc16, hex4 } from '../../src/protocol';

// The board is the real firmware simulated in a worker on this machine: on a busy one it runs
// slower than real time, and the page with it. Waits are for content (what was shown, written or
// answered), never for how soon; they are given time enough for a starved board.
const expect = baseExpect.configure({ timeout: 30_000 });
test.describe.configure({ timeout: 180_000 });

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

/** The S lines (setpoints) the page wrote, framed. */
const setpointLines = (log: MockLog) =>
  checkFraming(writtenLines(log)).filter((l) => l.body.startsWith('S '));

/** Whether the firmware answered line N<n> with ok. */
const acked = (log: MockLog, n: number) => log.received.some((r) => r.startsWith(`ok N${n} `));

/** Go to the paper's goal (12, 10) and wait until the board has accepted a few setpoints. */
async function startStream(page: Page): Promise<void> {
  await page.locator('#pose-x').fill('12');
  await page.locator('#pose-y').fill('10');
  await page.locator('#pose-go').click();
  await expect
    .poll(async () => {
      const log = await mockLog(page);
      return setpointLines(log).filter((l) => acked(log, l.n)).length;
    })
    .toBeGreaterThan(5);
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
  // Feedback angles from the status report: the firmware reads the simulated pots at its start
  // pose (90, -90, 90).
  await expect(page.locator('#serial-f1')).toHaveText(/^(89|90)\.\d\d$/);
  await expect(page.locator('#serial-f2')).toHaveText(/^-(89|90)\.\d\d$/);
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
  // Joints 2 and 3 go out where the pots say they are (about -90 and 90): the real feedback.
  const move = /^N(\d+) M 12000 (-?\d+) (-?\d+) \d+\*/;
  await expect.poll(async () => writtenLines(await mockLog(page)).some((l) => move.test(l))).toBe(true);
  const m = move.exec(writtenLines(await mockLog(page)).find((l) => move.test(l))!)!;
  expect(Math.abs(Number(m[2]) + 9000)).toBeLessThan(50);
  expect(Math.abs(Number(m[3]) - 9000)).toBeLessThan(50);
  await expect.poll(async () => acked(await mockLog(page), Number(m[1]))).toBe(true);
  // The simulated servo turns there and its pot reports it.
  await expect(page.locator('#serial-f1')).toHaveText(/^1(19\.[5-9]|20\.[0-4])\d$/);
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
  await expect.poll(async () => (await state(page)).playback.state, { timeout: 60_000 }).toBe('idle');
  const log = await mockLog(page);
  const lines = checkFraming(writtenLines(log));
  // The period is asked, and not set: the board's is already the plan's 20 ms.
  expect(lines.filter((l) => l.body.startsWith('$P')).map((l) => l.body)).toEqual(['$P']);
  const s = lines.filter((l) => l.body.startsWith('S '));
  expect(s.length).toBeGreaterThan(20);
  // Sequence numbers strictly increasing: nothing needed resending on this clean wire.
  lines.forEach((l, i) => expect(l.n).toBe(i));
  // The firmware took every setpoint (ok for each, no error at all: nothing lost to its 128-byte
  // receive ring, nothing out of its limits).
  s.forEach((l) => expect(acked(log, l.n), `ok for N${l.n}`).toBe(true));
  expect(log.received.filter((r) => r.startsWith('error:'))).toEqual([]);
  expect(log.maxUnanswered).toBeLessThanOrEqual(128);
  expect(log.maxUnanswered).toBeGreaterThan(64);
  // The last setpoint is the IK of the goal; the feedback arrives there and the page says idle.
  const last = s.at(-1)!.body.split(' ').slice(1, 4).map(Number);
  const goal = (await state(page)).targetQDeg!;
  last.forEach((v, j) => expect(Math.abs(v - goal[j]! * 100)).toBeLessThanOrEqual(1));
  await expect(page.locator('#link-state')).toHaveText('idle');
  // The pots report the servos there (within what they resolve).
  await expect
    .poll(async () => (await state(page)).qDeg.every((v, j) => Math.abs(v * 100 - last[j]!) < 30), {})
    .toBe(true);
  // The feedback traced in the views: from the start pose (the pen at (9.8, 11.5)) to the goal,
  // however many 5 Hz status reports the machine's speed let in between.
  const trace = (await state(page)).trace;
  expect(Math.hypot(trace[0]!.x - 12, trace[0]!.y - 10)).toBeGreaterThan(2);
  expect(Math.hypot(trace.at(-1)!.x - 12, trace.at(-1)!.y - 10)).toBeLessThan(0.5);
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
  // The firmware latched it: its own status report says Stop.
  await expect.poll(async () => (await mockLog(page)).state).toBe('Stop');
  await expect.poll(async () => (await state(page)).playback.state).toBe('idle');
  // Nothing more was sent after the stop: no setpoint line after the '^'.
  const afterStop = async () => {
    const w = (await mockLog(page)).written;
    return w
      .slice(w.indexOf('\n^'))
      .split('\n')
      .filter((l) => / S /.test(l) || /^S /.test(l));
  };
  expect(await afterStop()).toEqual([]);
  await page.waitForTimeout(300);
  expect(await afterStop()).toEqual([]);
  await expect(page.locator('#link-state')).toHaveText('stopped');
  await page.locator('#link-clear').click();
  await expect(page.locator('#link-state')).toHaveText('idle');
  expect(writtenLines(await mockLog(page)).some((l) => /^N\d+ \$X\*/.test(l))).toBe(true);
  await expect.poll(async () => (await mockLog(page)).state).toBe('Idle');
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
  await expect(page.locator('#link-state')).toHaveText('idle');
  const log = await mockLog(page);
  expect(log.opens).toHaveLength(2);
  expect(log.requestPortCalls).toBe(1); // the replugged board is matched by getInfo(), no chooser
  const after = writtenLines({ ...log, written: log.written.slice(before) });
  const lines = checkFraming(after);
  expect(lines[0]).toEqual({ n: 0, body: '$I' });
  expect(lines.some((l) => l.body.startsWith('S '))).toBe(false); // the stream is not resumed
});

test('the board resets mid-stream (its reset button): its bootloader takes the stream, the page stops the move and says so; connecting again starts at N0', async ({
  page,
}) => {
  await connect(page);
  await startStream(page);
  await mockDo(page, 'reset');
  // The reset starts the Mega's real bootloader. A byte in its 0.83 s wait keeps it listening
  // for a programmer until 5 s pass without one, and the stream and the status polls keep
  // coming: the firmware does not start while the page sends, as on a real Mega. The page's
  // silence rule ends the move and says what to do.
  await expect(page.locator('#serial-msg')).toContainText('the board stopped answering', { timeout: 60_000 });
  await expect.poll(async () => (await state(page)).playback.state).toBe('idle');
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  expect((await mockLog(page)).bannerAt).toHaveLength(1);
  // Connecting again resets it (DTR): the bootloader waits, the firmware's banner, N0 $I, and
  // nothing of the old stream is sent again.
  const before = (await mockLog(page)).written.length;
  await page.locator('#serial-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
  const log = await mockLog(page);
  expect(log.bannerAt).toHaveLength(2);
  const after = checkFraming(writtenLines({ ...log, written: log.written.slice(before) }));
  expect(after[0]).toEqual({ n: 0, body: '$I' });
  expect(after.some((l) => l.body.startsWith('S '))).toBe(false);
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
  // Jog: 5 deg on from where joint 1 is commanded (its start pose, 90 deg); the pot reads the
  // servo there, to within what it resolves.
  await page.getByRole('button', { name: 'Jog joint 1 by 5 deg' }).click();
  await expect(page.locator('#cal-now-1')).toHaveText(/^9(4\.[6-9]|5\.[0-3])\d°$/);
  // The arm is really at 93.5 deg: the offset moves down by the 1.1-1.8 deg the pot reads above it.
  await page.locator('#cal-ref-1').fill('93.5');
  await page.locator('#cal-set-1').click();
  await expect(page.locator('#cal-msg')).toContainText(/offset 88\d\d\b/);
  const set = /offset (\d+)/.exec((await page.locator('#cal-msg').textContent())!)![1]!;
  expect(Number(set)).toBeGreaterThanOrEqual(9000 - 180);
  expect(Number(set)).toBeLessThanOrEqual(9000 - 110);
  await page.locator('#cal-save').click();
  await expect(page.locator('#cal-msg')).toContainText('Saved');
  const lines = checkFraming(writtenLines(await mockLog(page))).map((l) => l.body);
  // The jog: joint 1 5 deg on from where the firmware started it (the pots' reading of its start
  // pose, about 90 deg), the others where they are, at 60 deg/s.
  const jog = lines.find((l) => /^M \d+ -?\d+ \d+ 6000$/.test(l))!;
  expect(Math.abs(Number(jog.split(' ')[1]) - 9500)).toBeLessThan(50);
  expect(lines).toContain(`$C 1 ${set} 1 1000 1500`);
  expect(lines).toContain('$S');
  expect(lines.indexOf('$S')).toBeGreaterThan(lines.indexOf(`$C 1 ${set} 1 1000 1500`));
  // The firmware took them: ok for each, and $S stored them (no error).
  expect((await mockLog(page)).received.filter((r) => r.startsWith('error:'))).toHaveLength(1); // the M 30000
});
