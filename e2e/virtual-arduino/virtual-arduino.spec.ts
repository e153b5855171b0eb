/**
 * The serial e2e flows (e2e/serial/ runs them against the scripted mock) against the Virtual
 * Arduino: the real Arm3R firmware in avr8js in a Web Worker, paced to real time, on a simulated
 * arm. Connect, move, stream a trajectory, e-stop, unplug and reconnect, the LCD on the page, and
 * the figures: the simulator's speed while the page animates, and its start-up time.
 *
 * On a busy machine the board runs slower than real time, so waits for what the firmware does
 * are on the board's own clock (va.ts, waitBoardMs), waits for a move are generous, and the
 * speed figures are printed, with only what holds at any speed asserted.
 */
import { expect, test, type Page } from '@playwright/test';
import { state } from '../fixtures/app';
import { boardTimeS, connectVirtual, outLines, servoJointsDeg, va, waitBoardMs, wire } from './va';

const FRAMED = /^N(\d+) (.*)\*([0-9A-F]{4})$/;

/** Go to the paper's goal (12, 10) and wait until the stream is under way (9 setpoints out). */
async function startStream(page: Page): Promise<void> {
  await page.locator('#pose-x').fill('12');
  await page.locator('#pose-y').fill('10');
  await page.locator('#pose-go').click();
  await expect
    .poll(async () => outLines((await wire(page)).out).filter((l) => / S /.test(l)).length)
    .toBeGreaterThan(8);
}

test('connect: the menu offers it, the firmware boots in the worker, N0 $I, feedback from the pots, the LCD', async ({
  page,
}) => {
  const { problems, ms } = await connectVirtual(page);
  await expect(page.locator('#link-select option[value="virtual-arduino"]')).toHaveText(
    'Virtual Arduino (real firmware, no board)',
  );
  const w = await wire(page);
  expect(w.in).toMatch(/^Arm3R 0\.1\.0 proto:1 caps:/m);
  const lines = outLines(w.out);
  expect(lines[0]).toMatch(/^N0 \$I\*/);
  lines.forEach((l) => expect(l).toMatch(FRAMED));
  // Feedback: the firmware reads the simulated pots at the start pose (90, -90, 90).
  await expect(page.locator('#serial-f1')).toHaveText(/^(89|90)\.\d\d$/);
  await expect(page.locator('#serial-f2')).toHaveText(/^-(89|90)\.\d\d$/);
  expect((await state(page)).qDeg.map((v) => Math.round(v))).toEqual([90, -90, 90]);
  // The LCD, as the firmware drew it over I2C.
  await expect(page.locator('#lcd-row-1')).not.toHaveText(/^\s*$/);
  const t = await va(page, 'timings');
  console.log(
    `Virtual Arduino start-up: menu to idle ${ms} ms (firmware image fetch ${t.fetchMs?.toFixed(0)} ms, board build ${t.bootMs?.toFixed(0)} ms, worker running after ${t.startMs?.toFixed(0)} ms)`,
  );
  expect(problems()).toEqual([]);
});

test('move: a joint typed in the page goes out as M, the simulated servo moves there and the pots report it', async ({
  page,
}) => {
  await connectVirtual(page);
  await page.locator('#joint-1').fill('120');
  await page.locator('#joint-1').press('Enter');
  // Joints 2 and 3 go out where the pots say they are (about -90 and 90): the real feedback.
  const move = /^N\d+ M 12000 (-?\d+) (-?\d+) \d+\*/;
  await expect.poll(async () => outLines((await wire(page)).out).some((l) => move.test(l))).toBe(true);
  const m = move.exec(outLines((await wire(page)).out).find((l) => move.test(l))!)!;
  expect(Math.abs(Number(m[1]) + 9000)).toBeLessThan(50);
  expect(Math.abs(Number(m[2]) - 9000)).toBeLessThan(50);
  await expect(page.locator('#serial-f1')).toHaveText(/^1(19\.[5-9]|20\.[0-4])\d$/, { timeout: 30_000 });
  const q = await servoJointsDeg(page);
  expect(Math.abs(q[0]! - 120)).toBeLessThan(0.3);
  expect(Math.abs(q[1]! - Number(m[1]) / 100)).toBeLessThan(0.3);
});

test('stream a trajectory: every setpoint in order, nothing rejected, the servos end at the goal', async ({
  page,
}) => {
  await connectVirtual(page);
  await page.locator('#pose-x').fill('12');
  await page.locator('#pose-y').fill('10');
  await page.locator('#pose-phi').fill('90');
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
  await expect.poll(async () => (await state(page)).playback.state, { timeout: 60_000 }).toBe('idle');
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 20_000 });
  const lines = outLines((await wire(page)).out).map((l) => {
    const m = FRAMED.exec(l)!;
    return { n: Number(m[1]), body: m[2]! };
  });
  lines.forEach((l, i) => expect(l.n).toBe(i)); // in sequence, nothing resent
  // The period is asked, and not set: the board's is already the plan's 20 ms.
  expect(lines.filter((l) => l.body.startsWith('$P')).map((l) => l.body)).toEqual(['$P']);
  const s = lines.filter((l) => l.body.startsWith('S '));
  expect(s.length).toBeGreaterThan(20);
  const last = s.at(-1)!.body.split(' ').slice(1, 4).map(Number);
  const goal = (await state(page)).targetQDeg!;
  last.forEach((v, j) => expect(Math.abs(v - goal[j]! * 100)).toBeLessThanOrEqual(1));
  const q = await servoJointsDeg(page);
  q.forEach((v, j) => expect(Math.abs(v * 100 - last[j]!)).toBeLessThan(30));
  await expect(page.locator('#serial-stats')).toContainText('rejected 0, resent 0');
  // The trace is built from the measured angles of the 5 Hz status reports, so how many points a
  // move leaves, and where it starts, depend on the machine's speed: at load 29 on two cores the
  // board ran at 0.16x and the trace began near the goal (the page restarts it when a status
  // report says the board went from Idle to Run, as it does if the stream ran dry). Whatever
  // its length, it ends at the goal (within what the pots measure as the servos settle).
  const trace = (await state(page)).trace;
  expect(trace.length).toBeGreaterThan(0);
  expect(Math.hypot(trace.at(-1)!.x - 12, trace.at(-1)!.y - 10)).toBeLessThan(0.5);
});

test('e-stop (Escape) mid-stream: the firmware latches Stop, the servos hold, $X clears', async ({
  page,
}) => {
  await connectVirtual(page);
  await startStream(page);
  await page.keyboard.press('Escape');
  await expect(page.locator('#link-state')).toHaveText('stopped');
  expect((await wire(page)).out).toContain('\n^');
  const held = await servoJointsDeg(page);
  await waitBoardMs(page, 500);
  const later = await servoJointsDeg(page);
  later.forEach((v, j) => expect(Math.abs(v - held[j]!)).toBeLessThan(0.5));
  await expect.poll(async () => (await wire(page)).in).toContain('[MSG:stopped');
  await page.locator('#link-clear').click();
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 10_000 });
  expect(outLines((await wire(page)).out).some((l) => /^N\d+ \$X\*/.test(l))).toBe(true);
});

test('unplug mid-stream: shown at once, the move stops, the firmware holds; reconnect starts from a safe state', async ({
  page,
}) => {
  await connectVirtual(page);
  await startStream(page);
  const t0 = Date.now();
  await va(page, 'unplug');
  // Shown from the port's close, not found out later by a timeout: the message says unplugged
  // (a silent board is reported after 1.5 s of silence, with another message). The time it took
  // is a figure; how long depends on the machine.
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  const shownMs = Date.now() - t0;
  // Said once, in full, in the alert bar (e2e/go-explains.spec.ts checks it is said only there).
  await expect(page.locator('#errors')).toContainText('unplugged');
  await expect.poll(async () => (await state(page)).playback.state).toBe('idle');
  // The board runs on; its watchdog (1 s of its time without a byte) drops the queue and holds.
  await waitBoardMs(page, 1600);
  const a = await servoJointsDeg(page);
  await waitBoardMs(page, 400);
  const b = await servoJointsDeg(page);
  b.forEach((v, j) => expect(Math.abs(v - a[j]!)).toBeLessThan(0.2));
  await expect(page.locator('#lcd')).toHaveAttribute('aria-label', /./);
  const before = (await wire(page)).out.length;
  await page.locator('#va-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 10_000 });
  const after = outLines((await wire(page)).out.slice(before));
  expect(after[0]).toMatch(/^N0 \$I\*/);
  expect(after.some((l) => / S /.test(l))).toBe(false); // the stream is not resumed
  // Reconnecting reset the board (DTR): it starts where the arm is, not where the stream was going.
  // A reset in mid-pulse cuts every servo's pulse short, and each twitches toward it for one
  // frame (at most 300 deg/s x 25 ms = 7.5 deg: servo-model.ts) before the bootloader's quiet;
  // the firmware then soft-starts from the pots, where the arm is.
  const c = await servoJointsDeg(page);
  c.forEach((v, j) => expect(Math.abs(v - b[j]!)).toBeLessThan(8));
  await expect.poll(async () => (await state(page)).commandedDeg).not.toBeNull();
  const commanded = (await state(page)).commandedDeg!;
  commanded.forEach((v, j) => expect(Math.abs(v - c[j]!)).toBeLessThan(1));
  const t = await va(page, 'telemetry');
  expect(t!.board.resets.external).toBe(1);
  console.log(
    `unplug: shown after ${shownMs} ms; held at ${b.map((v) => v.toFixed(2)).join(', ')} deg; reconnected with a reset`,
  );
});

test('speed: the simulator is paced to real time while the page animates a move, and accounts for any time it falls behind', async ({
  page,
}) => {
  await connectVirtual(page);
  await page.locator('#pose-x').fill('12');
  await page.locator('#pose-y').fill('10');
  const wall0 = await page.evaluate(() => performance.now());
  const board0 = await boardTimeS(page);
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
  await page.waitForTimeout(2200);
  const t = (await va(page, 'telemetry'))!;
  const wallS = ((await page.evaluate(() => performance.now())) - wall0) / 1000;
  console.log(
    `Virtual Arduino in headless Chromium while the page animates: ${t.speed.mhz.toFixed(1)} MHz simulated when running, ${t.speed.realTime.toFixed(3)}x real time, worker busy ${(t.speed.load * 100).toFixed(0)}%, dropped ${t.speed.droppedMs.toFixed(0)} ms`,
  );
  // Paced, never racing ahead of the wall clock: over the whole wait the board's time grew by no
  // more than the wall's (plus the 100 ms a pacer may owe, and one 10 Hz telemetry period of
  // staleness in the first reading). Where the worker gets the CPU it keeps real time (a quiet
  // 2-core machine: about 37 MHz, 0.99x, the worker 43% busy); where it does not (other tests,
  // SwiftShader drawing, a busy machine), it falls behind and accounts for it (dropped ms), and
  // the link still works because its timers run on the board's clock. None of this depends on
  // how fast the machine is.
  expect(t.board.timeS - board0).toBeLessThanOrEqual(wallS + 0.2);
  if (t.speed.realTime < 0.95) expect(t.speed.droppedMs).toBeGreaterThan(0);
  expect(t.speed.mhz).toBeGreaterThan(t.speed.realTime * 16 * 0.9);
  await expect.poll(async () => (await state(page)).playback.state, { timeout: 60_000 }).toBe('idle');
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 20_000 });
});

test('the board resets mid-stream (its reset button): its bootloader takes the stream, the page hears nothing, stops the move and says so; connecting again works', async ({
  page,
}) => {
  await connectVirtual(page);
  await startStream(page);
  await page.locator('#va-reset').click();
  // The reset starts the Mega's real bootloader. A byte in its 0.83 s wait keeps it listening
  // for STK500v2 messages until 5 s pass without one, and the page's stream and status polls
  // (every 200 ms of board time) keep coming: the firmware does not start while the page sends,
  // as on a real Mega. The page's silence rule ends the move and says what to do.
  await expect(page.locator('#serial-msg')).toContainText('the board stopped answering', { timeout: 60_000 });
  await expect.poll(async () => (await state(page)).playback.state).toBe('idle');
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  // Connecting again resets the board (DTR): the bootloader waits, then the firmware's banner.
  const before = (await wire(page)).in.length;
  await page.locator('#va-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
  expect((await wire(page)).in.slice(before)).toMatch(/Arm3R 0\.1\.0 proto:1/);
  expect((await va(page, 'telemetry'))!.board.resets.external).toBeGreaterThanOrEqual(2);
});
