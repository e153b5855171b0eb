/**
 * Writing: type a number, see it previewed with its writing time, write it with the simulated arm
 * as a job of the App (state().job: its kind, phase and progress), hold, resume and abort it, and
 * check the ink (commanded: the executed pen-down setpoints; measured: the arm's reported joints)
 * lies within 0.5 mm of the strokes; a text out of reach or with a missing character says why and
 * writes nothing; during an E-STOP, Write and Go say to clear it first.
 */
import { expect, test, type Page } from '@playwright/test';
import { freezeTime, installClock, keepScreenshot, openApp, runTime, runUntil, state } from './fixtures/app';
import { installMockSerial, mockLog, writtenLines } from './serial/mock-serial';
import { connectVirtual } from './virtual-arduino/va';

declare global {
  interface Window {
    __arm3rWriting?: {
      ink(): number[][][];
      measuredInk(): number[][][];
      strokes(): number[][][];
      plan(): { durationS: number; setpoints: number } | null;
      planning(): boolean;
    };
  }
}

/** The largest distance (cm) of the points from the nearest stroke. */
function worstDistance(points: number[][], strokes: number[][][]): number {
  let worst = 0;
  for (const [x, y] of points) {
    let d = Infinity;
    for (const s of strokes) d = Math.min(d, distToPolyline(x!, y!, s));
    worst = Math.max(worst, d);
  }
  return worst;
}

function distToPolyline(px: number, py: number, pts: number[][]): number {
  if (pts.length === 1) return Math.hypot(px - pts[0]![0]!, py - pts[0]![1]!);
  let best = Infinity;
  for (let i = 1; i < pts.length; i++) {
    const [ax, ay] = pts[i - 1] as [number, number];
    const [bx, by] = pts[i] as [number, number];
    const dx = bx - ax,
      dy = by - ay;
    const l2 = dx * dx + dy * dy;
    const u = l2 > 0 ? Math.max(0, Math.min(1, ((px - ax) * dx + (py - ay) * dy) / l2)) : 0;
    best = Math.min(best, Math.hypot(ax + u * dx - px, ay + u * dy - py));
  }
  return best;
}

test('writes a number with the simulated arm: the ink trail is within 0.5 mm of the strokes', async ({
  page,
}, testInfo) => {
  await installClock(page);
  const { problems } = await openApp(page);
  await page.locator('#writing-text').fill('42');
  // Replanned (after a short debounce): '4' and '2' are one stroke each.
  await expect.poll(() => page.evaluate(() => window.__arm3rWriting!.strokes().length)).toBe(2);
  await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time [\d.]+ s/);
  await expect(page.locator('#writing-msg')).toHaveText('');
  const plan = await page.evaluate(() => window.__arm3rWriting!.plan());
  expect(plan).not.toBeNull();
  // The writing runs on frozen page time (fixtures/app.ts): the simulated arm reports every 10 ms
  // of it, so the measured ink, the hold and the time it takes are the same on a busy machine as
  // on a quiet one.
  await freezeTime(page);
  await page.locator('#writing-write').click();
  await runTime(page, 500);
  await expect(page.locator('#writing-abort')).toBeEnabled();
  await expect(page.locator('#writing-left')).toHaveText(/s left/);
  const job = async () => (await state(page)).job;
  expect(await job()).toMatchObject({ kind: 'writing', label: 'Writing “42”', total: plan!.setpoints });
  // Pause holds the job and the arm (feed hold): the progress stops; Resume goes on.
  await page.locator('#writing-pause').click();
  await runTime(page, 50);
  await expect(page.locator('#link-state')).toHaveText('hold');
  await expect(page.locator('#writing-pause')).toHaveText('Resume');
  expect((await job())!.phase).toBe('held');
  await runTime(page, 300);
  const held = (await job())!.done;
  await runTime(page, 300);
  expect((await job())!.done).toBe(held);
  await page.locator('#writing-pause').click();
  await runTime(page, 50);
  await expect(page.locator('#link-state')).toHaveText('moving');
  expect((await job())!.phase).toBe('running');
  const written = /Written in [\d.]+ s \(planned [\d.]+ s\)\./;
  await runUntil(
    page,
    async () => written.test((await page.locator('#writing-left').textContent()) ?? ''),
    'the writing done',
    (plan!.durationS + 5) * 1000,
    500,
  );
  await page.clock.resume();
  expect(await job()).toMatchObject({ phase: 'done', done: plan!.setpoints, message: null });
  const { ink, measured, strokes } = await page.evaluate(() => ({
    ink: window.__arm3rWriting!.ink(),
    measured: window.__arm3rWriting!.measuredInk(),
    strokes: window.__arm3rWriting!.strokes(),
  }));
  expect(ink.flat().length).toBeGreaterThan(50);
  // Every stroke was inked: each has ink points near it.
  expect(ink.length).toBe(strokes.length);
  expect(worstDistance(ink.flat(), strokes)).toBeLessThanOrEqual(0.05);
  // The simulated arm reports its servo model every 10 ms: the measured ink follows closely too.
  expect(measured.flat().length).toBeGreaterThan(0);
  expect(worstDistance(measured.flat(), strokes)).toBeLessThanOrEqual(0.05);
  await keepScreenshot(page, 'body', 'writing-42.png', testInfo);
  expect(problems()).toEqual([]);
});

test('the Hershey font previews lower case: its own strokes, not the capitals', async ({
  page,
}, testInfo) => {
  const { problems } = await openApp(page);
  const strokes = () => page.evaluate(() => window.__arm3rWriting!.strokes());
  await page.locator('#writing-height').fill('1');
  await page.locator('#writing-text').fill('Hello, world! 42');
  await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time/);
  const capitals = await strokes(); // our font writes lower case as capitals
  await page.locator('#writing-font').selectOption('hershey');
  await expect.poll(async () => JSON.stringify(await strokes())).not.toBe(JSON.stringify(capitals));
  // H 3, e 1, l 1, l 1, o 1, ',' 1, w 4, o 1, r 2, l 1, d 2, ! 2, 4 2, 2 1.
  expect(await strokes()).toHaveLength(23);
  await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time [\d.]+ s/);
  await expect(page.locator('#writing-msg')).toHaveText('');
  await expect(page.locator('#writing-write')).toBeEnabled();
  await expect(page.locator('#writing-text')).toHaveCSS('text-transform', 'none');
  await keepScreenshot(page, '#writing-preview', 'writing-hershey-preview.png', testInfo);
  // Beyond ASCII it says what the font has.
  await page.locator('#writing-text').fill('Größe €');
  await expect(page.locator('#writing-msg')).toHaveText(
    /no glyph for 'ß' \(U\+00DF\), '€' \(U\+20AC\); the font has every printable ASCII character/,
  );
  expect(problems()).toEqual([]);
});

test('the font is saved with the settings: a reload keeps Hershey, and plans with it', async ({ page }) => {
  const { problems } = await openApp(page);
  const strokes = () => page.evaluate(() => window.__arm3rWriting!.strokes());
  /** Chooses the font, waits until it is saved (debounced, however late the timer runs), reloads. */
  const chooseAndReload = async (font: 'arm3r' | 'hershey') => {
    await page.locator('#writing-font').selectOption(font);
    const saved = () =>
      page.evaluate(() => JSON.parse(localStorage.getItem('arm3r.settings.v1') ?? '{}').writing);
    await expect.poll(saved).toEqual({ font });
    await page.reload();
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
    await expect(page.locator('#writing-font')).toHaveValue(font);
  };
  await chooseAndReload('hershey');
  await expect(page.locator('#writing-text')).toHaveCSS('text-transform', 'none');
  await page.locator('#writing-height').fill('1');
  await page.locator('#writing-text').fill('Hello, world! 42');
  // Hershey's lower case, as in the test above (the digits' plan may show first: wait for this one).
  await expect.poll(async () => (await strokes()).length).toBe(23);
  await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time/);
  // Back to ours: saved too.
  await chooseAndReload('arm3r');
  await expect(page.locator('#writing-text')).toHaveCSS('text-transform', 'uppercase');
  expect(problems()).toEqual([]);
});

test('text out of reach or not in the font is refused with the reason, and Write stays off', async ({
  page,
}) => {
  await openApp(page);
  await page.locator('#writing-text').fill('12€');
  await expect(page.locator('#writing-msg')).toHaveText(
    /no glyph for '€' \(U\+20AC\); the font has 0-9, A-Z/,
  );
  await expect(page.locator('#writing-write')).toBeDisabled();
  await page.locator('#writing-text').fill('0123456789');
  await page.locator('#writing-y').fill('19.5');
  await expect(page.locator('#writing-msg')).toHaveText(
    "Cannot write this: the arm cannot reach '0', '1', '8' and '9' (4 of the 10 characters) where they are; " +
      'move it with Area centre x and y, or make it smaller with Letter height.',
  );
  await expect(page.locator('#writing-write')).toBeDisabled();
  await page.locator('#writing-y').fill('17');
  await expect(page.locator('#writing-msg')).toHaveText('');
  await expect(page.locator('#writing-write')).toBeEnabled();
});

test('the pen angle: empty picks it, a fixed one is used; out of range or out of reach is refused', async ({
  page,
}) => {
  await openApp(page);
  await page.locator('#writing-text').fill('42');
  await expect.poll(() => page.evaluate(() => window.__arm3rWriting!.strokes().length)).toBe(2);
  await expect(page.locator('#writing-info')).toHaveText(/pen at φ = -?[\d.]+°/);
  const auto = /pen at φ = (-?[\d.]+)°/.exec((await page.locator('#writing-info').textContent())!)![1]!;
  const fixedPhi = Number(auto) === 60 ? '70' : '60';
  await page.locator('#writing-phi').fill(fixedPhi);
  await expect(page.locator('#writing-info')).toHaveText(new RegExp(`pen at φ = ${fixedPhi}\\.0°`));
  await expect(page.locator('#writing-write')).toBeEnabled();
  await page.locator('#writing-phi').fill('400');
  await expect(page.locator('#writing-msg')).toHaveText(
    /pen angle φ = 400 deg is out of range: allowed from -180 to 180 deg/,
  );
  await expect(page.locator('#writing-write')).toBeDisabled();
  // Pointing the pen back at the base: the joints cannot reach the area that way.
  await page.locator('#writing-phi').fill('-150');
  await expect(page.locator('#writing-msg')).toHaveText(
    /^Cannot write this: the arm cannot reach .* where (it is|they are); move it with Area centre x and y, or make it smaller with Letter height, or empty Pen angle φ to let the arm choose it\.$/,
  );
  await expect(page.locator('#writing-write')).toBeDisabled();
  await page.locator('#writing-phi').fill('');
  await expect(page.locator('#writing-info')).toHaveText(
    new RegExp(`pen at φ = ${auto.replace('.', '\\.')}°`),
  );
  await expect(page.locator('#writing-write')).toBeEnabled();
});

test('abort: the arm holds where it is, the pen is lifted, the ink stops, and Write is offered again', async ({
  page,
}) => {
  test.setTimeout(60_000);
  await openApp(page);
  // Nothing is planned until the panel is used (the planner loads then).
  await expect(page.locator('#writing-info')).toHaveText(/Click or type here to plan the writing/);
  expect(await page.evaluate(() => window.__arm3rWriting!.plan())).toBeNull();
  await page.locator('#writing-text').focus();
  await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time/); // '0123456789'
  await page.locator('#writing-write').click();
  // Wait until it has written something with the pen down.
  await expect
    .poll(() => page.evaluate(() => window.__arm3rWriting!.ink().flat().length), { timeout: 20_000 })
    .toBeGreaterThan(20);
  await expect.poll(async () => (await state(page)).pen).toBe('down');
  await page.locator('#writing-abort').click();
  await expect(page.locator('#writing-left')).toHaveText(
    /Aborted at \d+ %: the arm holds there with the pen lifted\./,
  );
  expect((await state(page)).job).toMatchObject({
    kind: 'writing',
    phase: 'aborted',
    message: 'The writing was aborted.',
  });
  expect((await state(page)).errors).toEqual([]); // an abort is not an error
  await expect.poll(async () => (await state(page)).pen).toBe('up');
  await expect(page.locator('#link-state')).toHaveText('idle');
  const q0 = (await state(page)).qDeg;
  const ink0 = await page.evaluate(() => window.__arm3rWriting!.ink().flat().length);
  await page.waitForTimeout(600);
  const q1 = (await state(page)).qDeg;
  q1.forEach((v, j) => expect(Math.abs(v - q0[j]!)).toBeLessThan(0.01));
  expect(await page.evaluate(() => window.__arm3rWriting!.ink().flat().length)).toBe(ink0);
  expect(Number(await page.locator('#writing-progress').getAttribute('value'))).toBeLessThan(0.9);
  await expect(page.locator('#writing-write')).toBeEnabled();
  await expect(page.locator('#writing-abort')).toBeDisabled();
});

test('through the mocked serial port: the pen goes down only at a stroke start and up before every travel', async ({
  page,
}) => {
  // The real firmware on a simulated board behind the mocked port (e2e/serial/mock-serial.ts):
  // on a busy machine it runs slower than real time, and so does the writing.
  test.setTimeout(240_000);
  await installMockSerial(page);
  await openApp(page);
  await page.locator('#serial-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 30_000 });
  await page.locator('#writing-text').fill('4');
  await expect.poll(() => page.evaluate(() => window.__arm3rWriting!.strokes().length)).toBe(1);
  await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time/);
  const strokes = await page.evaluate(() => window.__arm3rWriting!.strokes());
  await page.locator('#writing-write').click();
  await expect(page.locator('#writing-left')).toHaveText(/Written in/, { timeout: 200_000 });
  const S = /^N\d+ S (-?\d+) (-?\d+) (-?\d+) ([01])(?: \d+)?\*[0-9A-F]{4}$/;
  const setpoints = writtenLines(await mockLog(page))
    .map((l) => S.exec(l))
    .filter((m) => m !== null)
    .map((m) => ({ a: [m[1], m[2], m[3]].join(' '), pen: m[4] }));
  expect(setpoints.length).toBeGreaterThan(50);
  expect(setpoints[0]!.pen).toBe('0');
  expect(setpoints.at(-1)!.pen).toBe('0');
  let downs = 0,
    ups = 0;
  for (let i = 1; i < setpoints.length; i++) {
    const a = setpoints[i - 1]!,
      b = setpoints[i]!;
    if (a.pen !== b.pen) {
      // The pen changes only while the arm stands still (at the stroke's start or end).
      expect(b.a).toBe(a.a);
      if (b.pen === '1') downs++;
      else ups++;
    }
  }
  expect(downs).toBe(strokes.length);
  expect(ups).toBe(strokes.length);
  // The ink of a board: the commanded trace is every executed pen-down setpoint (the board reports
  // its position at 5 Hz only; ink drawn from those reports alone made a '0' a heptagon).
  const penDown = new Set(setpoints.filter((s) => s.pen === '1').map((s) => s.a)).size;
  const ink = await page.evaluate(() => window.__arm3rWriting!.ink());
  expect(ink).toHaveLength(strokes.length);
  expect(ink.flat().length).toBeGreaterThanOrEqual(penDown - 1);
  expect(worstDistance(ink.flat(), strokes)).toBeLessThanOrEqual(0.05);
});

test('during an E-STOP, Write and Go say to clear it first, and nothing moves', async ({ page }) => {
  await openApp(page);
  await page.locator('#writing-text').focus();
  await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time/);
  await page.locator('#link-estop').click();
  await expect(page.locator('#link-state')).toHaveText('stopped');
  const q0 = (await state(page)).qDeg;
  const clearFirst = 'E-STOP is on: press “Clear e-stop” at the top of the page first, then try again.';
  await page.locator('#writing-write').click();
  await expect.poll(async () => (await state(page)).errors.at(-1)).toBe(clearFirst);
  expect((await state(page)).job).toMatchObject({ kind: 'writing', phase: 'failed', message: clearFirst });
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).job?.kind).toBe('move');
  expect((await state(page)).job!.message).toBe(clearFirst);
  const s = await state(page);
  expect(s.errors.some((e) => /did not finish/.test(e))).toBe(false);
  s.qDeg.forEach((v, j) => expect(v).toBe(q0[j]));
  await page.locator('#link-clear').click();
  await expect(page.locator('#link-state')).toHaveText('idle');
  await expect(page.locator('#writing-write')).toBeEnabled();
});

test('the Virtual Arduino writes a smooth 0: the ink is the executed setpoints, the board’s reports the measured trace', async ({
  page,
}) => {
  test.setTimeout(300_000);
  await connectVirtual(page);
  await page.locator('#writing-text').fill('0');
  await expect.poll(() => page.evaluate(() => window.__arm3rWriting!.strokes().length)).toBe(1);
  await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time/);
  const plan = (await page.evaluate(() => window.__arm3rWriting!.plan()))!;
  await page.locator('#writing-write').click();
  await expect(page.locator('#writing-left')).toHaveText(/Written in/, { timeout: 240_000 });
  const { ink, measured, strokes } = await page.evaluate(() => ({
    ink: window.__arm3rWriting!.ink(),
    measured: window.__arm3rWriting!.measuredInk(),
    strokes: window.__arm3rWriting!.strokes(),
  }));
  // The board reports its position at 5 Hz: a trace of those alone made the '0' a heptagon. The
  // commanded trace has a point for every pen-down setpoint the board executed (50 Hz).
  expect(ink).toHaveLength(1);
  expect(ink[0]!.length).toBeGreaterThan(40);
  expect(worstDistance(ink[0]!, strokes)).toBeLessThanOrEqual(0.02);
  expect(measured.flat().length).toBeGreaterThan(0);
  expect((await state(page)).job).toMatchObject({ kind: 'writing', phase: 'done', done: plan.setpoints });
});

/** The strokes the panel shows now, as text (to see a replan land). */
const strokesNow = (page: Page) => page.evaluate(() => JSON.stringify(window.__arm3rWriting!.strokes()));

/** Fills the text box and waits for the plan of that text (the strokes change, planning ends). */
async function fillAndPlan(page: Page, text: string): Promise<void> {
  const before = await strokesNow(page);
  await page.locator('#writing-text').fill(text);
  await expect.poll(() => strokesNow(page)).not.toBe(before);
  await expect.poll(() => page.evaluate(() => window.__arm3rWriting!.planning())).toBe(false);
}

/** The first press of Write on a fresh page: a writing job of the default text starts and inks. */
async function firstPressWrites(page: Page, press: () => Promise<void>): Promise<void> {
  const { problems } = await openApp(page);
  await expect(page.locator('#writing-info')).toHaveText(/Click or type here to plan the writing/);
  await press();
  await expect
    .poll(async () => (await state(page)).job, { timeout: 20_000 })
    .toMatchObject({ kind: 'writing', label: 'Writing “0123456789”' });
  await expect
    .poll(() => page.evaluate(() => window.__arm3rWriting!.ink().flat().length), { timeout: 20_000 })
    .toBeGreaterThan(0);
  await page.locator('#writing-abort').click();
  await expect(page.locator('#writing-left')).toHaveText(/Aborted at/);
  expect(problems()).toEqual([]);
}

test('the first click on Write on a fresh page writes', async ({ page }) => {
  await firstPressWrites(page, () => page.locator('#writing-write').click());
});

test.describe('on a touch screen (390x844)', () => {
  test.use({ hasTouch: true, viewport: { width: 390, height: 844 } });
  test('the first tap on Write on a fresh page writes', async ({ page }) => {
    await firstPressWrites(page, () => page.locator('#writing-write').tap());
  });
});

test('the text box takes at most 200 characters: a longer paste or script value is refused, and says so', async ({
  page,
}) => {
  const { problems } = await openApp(page);
  const box = page.locator('#writing-text');
  const msg = page.locator('#writing-msg');
  await expect(box).toHaveAttribute('maxlength', '200');
  await fillAndPlan(page, '42');
  await expect(page.locator('#writing-write')).toBeEnabled();
  // 300,000 digits inserted over the selection (as a paste is): refused whole, the box unchanged,
  // and the plan of '42' still there to write.
  await box.selectText();
  await page.keyboard.insertText('7'.repeat(300_000));
  await expect(msg).toHaveText(
    'Not added: the text would be 300000 characters long; at most 200 can be written.',
  );
  await expect(box).toHaveValue('42');
  await expect(page.locator('#writing-write')).toBeEnabled();
  // 200 is accepted; one more typed is not.
  await fillAndPlan(page, '1'.repeat(200));
  await expect(msg).not.toHaveText(/Not added/);
  await box.press('End');
  await box.press('1');
  await expect(msg).toHaveText(
    'Not added: the text would be 201 characters long; at most 200 can be written.',
  );
  await expect(box).toHaveValue('1'.repeat(200));
  // A script can set the value past maxlength: refused before planning, with the reason.
  await box.evaluate((el: HTMLTextAreaElement) => {
    el.value = '8'.repeat(300_000);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await expect(msg).toHaveText(
    'Cannot write this: the text is 300000 characters long; at most 200 can be written: shorten it.',
  );
  await expect(page.locator('#writing-write')).toBeDisabled();
  expect(problems()).toEqual([]);
});

test('names with accents are written in both fonts', async ({ page }) => {
  const { problems } = await openApp(page);
  for (const font of ['arm3r', 'hershey']) {
    await page.locator('#writing-font').selectOption(font);
    for (const name of ['Müller', 'José', 'Peña', 'Zoë', 'Ångström', 'François']) {
      await fillAndPlan(page, name);
      await expect(page.locator('#writing-msg'), `${font} ${name}`).toHaveText('');
      await expect(page.locator('#writing-info')).toHaveText(/Estimated writing time/);
      await expect(page.locator('#writing-write')).toBeEnabled();
    }
  }
  expect(problems()).toEqual([]);
});

test('a name too long for the reach is refused in one sentence that names the fields to change', async ({
  page,
}) => {
  await openApp(page);
  await fillAndPlan(page, 'JOHANNES SEBASTIAN BACH');
  await expect(page.locator('#writing-msg')).toHaveText(
    /^Cannot write this: the arm cannot reach 'J', 'O', 'H', 'A', 'N' and \d+ more \(\d+ of the 21 characters\) where they are; move it with Area centre x and y, or make it smaller with Letter height\.$/,
  );
  await expect(page.locator('#writing-write')).toBeDisabled();
  // The fields it names are the page's: smaller letters write it.
  await page.getByLabel('Letter height (cm)').fill('1');
  await expect(page.locator('#writing-msg')).toHaveText('');
  await expect(page.locator('#writing-write')).toBeEnabled();
  await expect(page.getByLabel('Area centre x (cm)')).toBeVisible();
});
