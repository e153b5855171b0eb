/**
 * window.arm3r and a real board (issue 16, section 2), against the mocked navigator.serial
 * (mock-serial.ts: the real firmware on a simulated Mega behind it):
 *
 * - a script without a person's gesture cannot open the USB cable, even with a port allowed
 *   before: it is refused with what to do, and the port is never opened; Playwright's
 *   page.evaluate runs with a user gesture (as a command typed in the console does), so a
 *   headless test's calls open it and move the arm;
 * - headless Chromium has no port chooser, and its requestPort() never settles: connect() gives
 *   up after the page's bound (on Playwright's clock, not the wall's) with the page's words, and
 *   the calls after it run; disconnect() ends such a connect at once.
 */
import { expect as baseExpect, test, type Page } from '@playwright/test';
import { freezeTime, installClock, openApp, runTime } from '../fixtures/app';
import { installMockSerial, mockLog, writtenLines } from './mock-serial';
import { CHOOSER_TIMEOUT_MS, CHOOSER_UNANSWERED } from '../../web/connection/serial-ports';
import { realArmRefusal } from '../../web/api/gesture';

// The board is simulated on this machine: waits are for content, generous for a starved board.
const expect = baseExpect.configure({ timeout: 30_000 });
test.describe.configure({ timeout: 180_000 });

const USB = 'USB cable (Web Serial)';

/** What a script's call left in window.__calls[name]: 'pending', 'ok' or the rejection's message. */
const callResult = (page: Page, name: string) =>
  page.evaluate((n) => (window as unknown as { __calls: Record<string, string> }).__calls[n], name);

/**
 * Makes window.arm3r.connect(kind) calls in the page, one after the other in the same task (as a
 * script that does not await them), without awaiting them; see callResult.
 */
function startConnects(page: Page, ...calls: [name: string, kind: string][]): Promise<void> {
  return page.evaluate((list) => {
    const w = window as unknown as { __calls?: Record<string, string> };
    const results = (w.__calls ??= {});
    for (const [n, k] of list) {
      results[n] = 'pending';
      window.arm3r.connect(k as 'webserial').then(
        () => (results[n] = 'ok'),
        (e: Error) => (results[n] = e.message),
      );
    }
  }, calls);
}

test('a script with no gesture cannot open a port allowed before; page.evaluate (a gesture) opens it and moves', async ({
  page,
}) => {
  await installMockSerial(page, { granted: true });
  await page.goto('/');
  // Evaluated without a user gesture (Playwright's own evaluate gives one): a script in the page
  // that no person started, as a timer or an extension's code is. The navigation itself leaves
  // the page's activation on for a few seconds (Chromium's transient activation, about 5 s): the
  // script waits, in the page, until it has run out, as a script left running would.
  const cdp = await page.context().newCDPSession(page);
  const r = await cdp.send('Runtime.evaluate', {
    expression: `(async () => {
      const sleep = () => new Promise((r) => setTimeout(r, 50));
      while (document.body.dataset.ready !== 'true' || navigator.userActivation.isActive) await sleep();
      const active = navigator.userActivation.isActive;
      const said = await window.arm3r.connect('webserial').then(() => 'opened', (e) => e.message);
      return { active, said, state: window.arm3r.state.connection.kind };
    })()`,
    awaitPromise: true,
    returnByValue: true,
    userGesture: false,
  });
  expect(r.result.value).toEqual({ active: false, said: realArmRefusal('connect', USB), state: 'simulated' });
  expect((await mockLog(page)).opens).toHaveLength(0);
  await expect(page.locator('#errors')).toContainText('drives a real arm, so a script may open it only');

  // From Playwright, as a teacher's headless test calls it: page.evaluate runs with a gesture.
  const s = await page.evaluate(() => window.arm3r.connect('webserial'));
  expect(s.connection).toMatchObject({ kind: 'webserial', state: 'idle' });
  const moved = await page.evaluate(() => window.arm3r.moveJoints([30, -30, 30], { duration: 0.5 }));
  [30, -30, 30].forEach((v, j) => expect(moved.commanded![j]).toBeCloseTo(v, 1));
  expect(writtenLines(await mockLog(page)).some((l) => / S /.test(l))).toBe(true);
});

test('headless, where requestPort() never settles: connect() gives up after the page’s bound with its words, and nothing waits behind it', async ({
  page,
}) => {
  await installMockSerial(page, { granted: false });
  // Headless Chromium shows no chooser: its requestPort() never settles.
  await page.addInitScript(() => {
    navigator.serial.requestPort = () => new Promise<SerialPort>(() => {});
  });
  await installClock(page);
  await openApp(page);
  await freezeTime(page);

  // A connect to the USB cable, and one to the simulated arm made after it, waiting behind it.
  await startConnects(page, ['usb', 'webserial'], ['sim', 'simulated']);
  await runTime(page, CHOOSER_TIMEOUT_MS - 1000);
  expect(await callResult(page, 'usb')).toBe('pending');
  expect(await callResult(page, 'sim')).toBe('pending');
  await runTime(page, 2000);
  expect(await callResult(page, 'usb')).toBe(CHOOSER_UNANSWERED);
  await expect(page.locator('#errors')).toContainText('No serial port was chosen within 60 s');
  // The call after it ran.
  await expect.poll(() => callResult(page, 'sim')).toBe('ok');

  // disconnect() ends a connect still waiting for the chooser at once, with no time passing.
  await startConnects(page, ['usb2', 'webserial']);
  await expect.poll(() => page.evaluate(() => window.arm3r.state.connection.state)).toBe('connecting');
  const off = await page.evaluate(() => window.arm3r.disconnect());
  expect(off.connection.state).toBe('disconnected');
  expect(await callResult(page, 'usb2')).toBe('connect: ended by disconnect() before the link opened');
  const back = await page.evaluate(() => window.arm3r.connect('simulated'));
  expect(back.connection).toMatchObject({ kind: 'simulated', state: 'idle' });
});
