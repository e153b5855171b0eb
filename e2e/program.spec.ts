/**
 * The Program panel on the simulated arm: teach three poses and run them, loop then stop, a
 * program with an impossible step refused before anything moves, the program through a JSON file
 * and through the share link, and the paper's writing demo opened and checked. Runs are driven on
 * the page's frozen clock (installClock) and asserted on what the page shows, never on how fast
 * the machine is.
 */
import { readFile, writeFile } from 'node:fs/promises';
import AxeBuilder from '@axe-core/playwright';
import { expect, test, type Page } from '@playwright/test';
import {
  freezeTime,
  installClock,
  openApp,
  runUntil,
  runUntilIdle,
  setPose,
  state,
  waitIdle,
} from './fixtures/app';
import { installMockSerial, mockLog, mockMoveByHand, writtenLines } from './serial/mock-serial';
import { connectVirtual } from './virtual-arduino/va';
import type { Program } from '../web/public/arm3r-api';
import { MAX_PROGRAM_CHARS } from '../src/program/validate';

const POSES: readonly [number, number, number][] = [
  [12, 10, 90],
  [0, 17, 90],
  [-8, 12, 120],
];

async function openProgram(page: Page): Promise<void> {
  const details = page.locator('#panel-program');
  if (!(await details.evaluate((d: HTMLDetailsElement) => d.open))) await details.locator('summary').click();
}

const steps = (page: Page) => page.locator('#program-steps > li');
const labels = (page: Page) => page.locator('#program-steps .step-label').allInnerTexts();

/** On real time: drive the arm to each pose with the Pose panel's Go and Teach it there. */
async function teachPoses(page: Page): Promise<void> {
  await openProgram(page);
  for (const [x, y, phi] of POSES) {
    await setPose(page, x, y, phi);
    await page.locator('#pose-go').click();
    await waitIdle(page);
    await page.locator('#program-teach').click();
  }
  await expect(steps(page)).toHaveCount(3);
  expect(await labels(page)).toEqual([
    'Move to (12, 10, 90°)',
    'Move to (0, 17, 90°)',
    'Move to (-8, 12, 120°)',
  ]);
}

/** The pen pose the arm is at, rounded to 0.01 cm and degree, from the page's joints. */
async function joints(page: Page): Promise<number[]> {
  return (await state(page)).qDeg.map((v) => +v.toFixed(2));
}

test('teach three poses, run them in order with the running step shown, loop, then stop', async ({
  page,
}) => {
  await installClock(page);
  const { problems } = await openApp(page);
  await teachPoses(page);
  const atLast = await joints(page);
  // Home first, so the run has somewhere to go.
  await page.locator('#joints-home').click();
  await waitIdle(page);

  await freezeTime(page);
  await page.locator('#program-run').click();
  // While step 2 runs it is highlighted (and only it), and the progress names it.
  await runUntil(
    page,
    async () =>
      (await page.locator('#program-steps > li.running').count()) > 0 &&
      (await steps(page).nth(1).getAttribute('class'))!.includes('running'),
    'step 2 running',
  );
  await expect(page.locator('#program-steps > li.running')).toHaveCount(1);
  await expect(steps(page).nth(1)).toHaveAttribute('aria-current', 'step');
  await expect(page.locator('#program-status')).toContainText('Step 2 of 3: Move to (0, 17, 90°)');
  await expect(page.locator('#program-stop')).toBeEnabled();
  await expect(page.locator('#program-run')).toBeDisabled();
  await runUntil(
    page,
    async () => (await page.locator('#program-msg').innerText()) === 'Run: done.',
    'the run done',
  );
  await runUntilIdle(page);
  expect(await joints(page)).toEqual(atLast);
  await expect(page.locator('#program-steps > li.running')).toHaveCount(0);

  // Loop: a second pass starts from where the first ended; Stop ends it where the arm is.
  await page.locator('#program-loop').click();
  await runUntil(
    page,
    async () => (await page.locator('#program-status').innerText()).includes('pass 2'),
    'pass 2',
  );
  await page.locator('#program-stop').click();
  await runUntil(
    page,
    async () => (await page.locator('#program-msg').innerText()) === 'Stopped.',
    'stopped',
  );
  const after = await runUntilIdle(page);
  expect(after.job?.phase).not.toBe('running');
  await expect(page.locator('#program-run')).toBeEnabled();
  await expect(page.locator('#program-stop')).toBeDisabled();
  expect(problems()).toEqual([]);
});

test('Step runs one step at a time, the next one named', async ({ page }) => {
  await installClock(page);
  const { problems } = await openApp(page);
  await openProgram(page);
  for (const seconds of ['1', '2']) {
    await page.locator('#program-add-kind').selectOption('wait');
    await page.locator('#program-add').click();
    await page.locator('#program-edit-seconds').fill(seconds);
    await page.locator('.step-form button[type=submit]').click();
  }
  await freezeTime(page);
  const msg = async () => page.locator('#program-msg').innerText();
  await page.locator('#program-step').click();
  await runUntil(page, async () => (await msg()) === 'Step: done.', 'step 1 done');
  await expect(page.locator('#program-status')).toHaveText(/^Step 1 of 2: Wait 1 s · 1\.0 of 1\.0 s · done$/);
  await page.locator('#program-step').click();
  await runUntil(
    page,
    async () => (await page.locator('#program-status').innerText()).startsWith('Step 2 of 2: Wait 2 s'),
    'step 2 started',
  );
  await runUntil(page, async () => (await msg()) === 'Step: done.', 'step 2 done');
  await expect(page.locator('#program-status')).toHaveText(/^Step 2 of 2: Wait 2 s · 2\.0 of 2\.0 s · done$/);
  expect(problems()).toEqual([]);
});

test('a program with an impossible step is refused before anything moves, the step marked and why', async ({
  page,
}) => {
  const { problems } = await openApp(page);
  await openProgram(page);
  await page.locator('#program-teach').click();
  await page.locator('#program-add-kind').selectOption('move');
  await page.locator('#program-add').click();
  // The step editor refuses what no step may be, naming the field and the range.
  await page.locator('#program-edit-x').fill('5000');
  await page.locator('.step-form button[type=submit]').click();
  await expect(page.locator('#program-msg')).toHaveText(/Step 2 was not changed: x must be .*1000.*5000/);
  await expect(page.locator('#program-edit-x')).toHaveAttribute('aria-invalid', 'true');
  // 40 cm is a number a step may hold, but beyond the arm's reach.
  await page.locator('#program-edit-x').fill('40');
  await page.locator('.step-form button[type=submit]').click();
  await expect(page.locator('#program-msg')).toHaveText('Step 2 saved.');

  const before = await state(page);
  await page.locator('#program-run').click();
  await expect(page.locator('#program-msg')).toHaveText(
    /^Run refused, nothing moved: step 2 \(Move to \(40, .*\)\): beyond reach/,
  );
  await expect(steps(page).nth(1)).toHaveClass(/failed/);
  await expect(steps(page).nth(1).locator('.step-why')).toHaveText(/^beyond reach/);
  await expect(steps(page).nth(0)).not.toHaveClass(/failed/);
  const after = await state(page);
  expect(after.qDeg).toEqual(before.qDeg);
  expect(after.job).toEqual(before.job);
  expect(after.playback.state).toBe('idle');
  expect(problems()).toEqual([]);
});

test('steps are edited, moved, copied and deleted from the list', async ({ page }) => {
  const { problems } = await openApp(page);
  await openProgram(page);
  for (const seconds of ['1', '2', '3']) {
    await page.locator('#program-add-kind').selectOption('wait');
    await page.locator('#program-add').click();
    await page.locator('#program-edit-seconds').fill(seconds);
    await page.locator('.step-form button[type=submit]').click();
  }
  expect(await labels(page)).toEqual(['Wait 1 s', 'Wait 2 s', 'Wait 3 s']);
  await page.getByRole('button', { name: 'Move step 3 up' }).click();
  expect(await labels(page)).toEqual(['Wait 1 s', 'Wait 3 s', 'Wait 2 s']);
  await page.getByRole('button', { name: 'Duplicate step 1' }).click();
  expect(await labels(page)).toEqual(['Wait 1 s', 'Wait 1 s', 'Wait 3 s', 'Wait 2 s']);
  await page.getByRole('button', { name: 'Delete step 3' }).click();
  expect(await labels(page)).toEqual(['Wait 1 s', 'Wait 1 s', 'Wait 2 s']);
  // The first step cannot move up, the last not down.
  await expect(page.getByRole('button', { name: 'Move step 1 up' })).toBeDisabled();
  await expect(page.getByRole('button', { name: 'Move step 3 down' })).toBeDisabled();
  // Editing: a step's label opens its form; Cancel leaves it as it was.
  await page.locator('#program-steps .step-label').nth(2).click();
  await page.locator('#program-edit-seconds').fill('9');
  await page.locator('.step-form .step-cancel').click();
  expect(await labels(page)).toEqual(['Wait 1 s', 'Wait 1 s', 'Wait 2 s']);

  // Teach after a slider moves the arm records the joints; Add starts a move at the target.
  await page.locator('#joint-1').fill('120');
  await page.locator('#joint-1').press('Enter');
  await waitIdle(page);
  await page.locator('#program-teach-as').selectOption('joints');
  await page.locator('#program-teach').click();
  await setPose(page, 10, 12, 60);
  await expect.poll(async () => (await state(page)).target.y).toBe(12);
  await page.locator('#program-add-kind').selectOption('move');
  await page.locator('#program-add').click();
  await page.locator('.step-form button[type=submit]').click();
  expect((await labels(page)).slice(3)).toEqual(['Joints to (120°, 0°, 0°)', 'Move to (10, 12, 60°)']);
  expect(problems()).toEqual([]);
});

test('a program round-trips through an exported JSON file; a bad file is refused with the step and field', async ({
  page,
}, info) => {
  const { problems } = await openApp(page);
  await teachPoses(page);
  await page.locator('#program-name').fill('Three poses');
  await page.locator('#program-name').blur();
  const [download] = await Promise.all([
    page.waitForEvent('download'),
    page.locator('#program-export').click(),
  ]);
  expect(download.suggestedFilename()).toBe('arm3r-program.json');
  const path = info.outputPath('arm3r-program.json');
  await download.saveAs(path);
  const doc = JSON.parse(await readFile(path, 'utf8'));
  expect(doc).toMatchObject({ arm3r: 'program', version: 1, name: 'Three poses' });
  expect(doc.steps.map((s: { pose: unknown }) => s.pose)).toEqual(
    POSES.map(([x, y, phi]) => ({ x, y, phi })),
  );

  await page.locator('#program-clear').click();
  await expect(steps(page)).toHaveCount(0);
  await page.locator('#program-import').setInputFiles(path);
  await expect(page.locator('#program-msg')).toHaveText('Loaded “Three poses”: 3 steps.');
  expect(await labels(page)).toEqual([
    'Move to (12, 10, 90°)',
    'Move to (0, 17, 90°)',
    'Move to (-8, 12, 120°)',
  ]);

  doc.steps[1].pose.phi = 'ninety';
  const bad = info.outputPath('bad-program.json');
  await writeFile(bad, JSON.stringify(doc));
  await page.locator('#program-import').setInputFiles(bad);
  await expect(page.locator('#program-msg')).toHaveText(
    /^The file was not loaded; nothing was changed: step 2 \(move\): φ must be .*"ninety"/,
  );
  await expect(steps(page)).toHaveCount(3);
  // A file over the size a program may have is refused before it is read.
  await page.locator('#program-import').setInputFiles({
    name: 'huge.json',
    mimeType: 'application/json',
    buffer: Buffer.alloc(MAX_PROGRAM_CHARS + 1, ' '),
  });
  await expect(page.locator('#program-msg')).toHaveText(
    `The file was not loaded: it is ${MAX_PROGRAM_CHARS + 1} bytes; a program is at most ${MAX_PROGRAM_CHARS}.`,
  );
  await expect(steps(page)).toHaveCount(3);
  expect(problems()).toEqual([]);
});

test('the program travels in the share link, and is saved with the settings', async ({ page, browser }) => {
  test.setTimeout(120_000); // two pages
  const { problems } = await openApp(page);
  await teachPoses(page);
  await page.locator('#panel-settings summary').click();
  await page.locator('#settings-share').click();
  await expect(page.locator('#settings-status')).toHaveText(/^(Share link copied|Copy the share link)/);
  const url = await page.locator('#settings-share-url').inputValue();
  expect(url).toMatch(/&prog=[A-Za-z0-9_-]+$/);

  const fresh = await browser.newContext();
  const other = await fresh.newPage();
  await other.goto(url);
  await expect(other.locator('body')).toHaveAttribute('data-ready', 'true');
  await expect(other.locator('#settings-status')).toHaveText(
    'Loaded the arm and the move and the program from the share link.',
  );
  await openProgram(other);
  expect(await labels(other)).toEqual(await labels(page));
  await fresh.close();

  // Saved with the settings: a reload brings the program back.
  await expect
    .poll(() => page.evaluate(() => localStorage.getItem('arm3r.settings.v1') ?? ''))
    .toContain('"arm3r": "program"');
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  await openProgram(page);
  await expect(steps(page)).toHaveCount(3);
  expect(problems()).toEqual([]);
});

test('the paper’s writing demo opens as a program and passes the check', async ({ page }) => {
  const { problems } = await openApp(page);
  await openProgram(page);
  await page.locator('#program-example').click();
  await expect(page.locator('#program-msg')).toHaveText('Opened “The paper’s writing demo: write 42”.');
  expect(await labels(page)).toEqual(['Home', 'Move to (12, 10, 90°)', 'Write “42”', 'Wait 1 s', 'Home']);
  await page.locator('#program-check').click();
  await expect(page.locator('#program-msg')).toHaveText(
    /^Checked: 5 steps, \d+\.\d s; every step can be done from where the arm is\.$/,
  );
  await expect(page.locator('#program-steps > li.failed')).toHaveCount(0);
  // The panel as a student uses it: a refused step marked, a step's form open; axe finds nothing.
  await page.locator('#program-add-kind').selectOption('move');
  await page.locator('#program-add').click();
  await page.locator('#program-edit-x').fill('40');
  await page.locator('.step-form button[type=submit]').click();
  await page.locator('#program-check').click();
  await expect(page.locator('#program-steps > li.failed')).toHaveCount(1);
  await page.locator('#program-steps .step-label').nth(2).click();
  const axe = await new AxeBuilder({ page }).include('#panel-program').analyze();
  expect(axe.violations.map((v) => `${v.id}: ${v.nodes.map((n) => n.target).join(' ')}`)).toEqual([]);
  expect(problems()).toEqual([]);
});

test('on a board with feedback, Relax servos lets a hand move the arm and Teach records where the pots say it is', async ({
  page,
}) => {
  await installMockSerial(page);
  const { problems } = await openApp(page);
  await openProgram(page);
  // The simulated arm has no hands to move it: the panel says what a board allows.
  await expect(page.locator('#program-relax')).toBeHidden();
  // The mock's board is the real firmware on a simulated Mega (slower than real time when busy).
  await page.locator('#serial-connect').click();
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)', { timeout: 30_000 });
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 30_000 });
  await expect(page.locator('#program-relax')).toBeVisible();
  // While the servos hold the arm, a hand cannot move it.
  expect(await mockMoveByHand(page, [4500, -6000, 3000])).toBe(false);

  await page.locator('#program-relax').click();
  await expect(page.locator('#program-relax')).toHaveText('Servos on (hold here)');
  expect(writtenLines(await mockLog(page)).filter((l) => l.includes('$E '))).toEqual([
    expect.stringMatching(/\$E 0\b/),
  ]);
  expect(await mockMoveByHand(page, [4500, -6000, 3000])).toBe(true);
  // The pots read the arm to within what they resolve (a 10-bit ADC: about 0.22° a count).
  const HAND = [45, -60, 30];
  const nearHand = (q: readonly number[]) => q.every((v, j) => Math.abs(v - HAND[j]!) < 0.3);
  await expect.poll(async () => nearHand((await state(page)).qDeg), { timeout: 30_000 }).toBe(true);
  await page.locator('#program-teach-as').selectOption('joints');
  await page.locator('#program-teach').click();
  const taught = await labels(page);
  expect(taught).toHaveLength(1);
  expect(taught[0]).toMatch(/^Joints to \(-?[\d.]+°, -?[\d.]+°, -?[\d.]+°\)$/);
  expect(nearHand(taught[0]!.match(/-?[\d.]+/g)!.map(Number))).toBe(true);

  await page.locator('#program-relax').click();
  await expect(page.locator('#program-relax')).toHaveText('Relax servos', { timeout: 30_000 });
  expect(writtenLines(await mockLog(page)).filter((l) => l.includes('$E '))).toEqual([
    expect.stringMatching(/\$E 0\b/),
    expect.stringMatching(/\$E 1\b/),
  ]);
  // The servos hold where the hand left the arm (the firmware's soft start: commanded from the pots).
  await expect(page.locator('#serial-f1')).toHaveText(/^4[45]\.\d\d$/);
  await expect(page.locator('#serial-c1')).toHaveText(/^4[45]\.\d\d$/, { timeout: 30_000 });
  expect(nearHand((await state(page)).qDeg)).toBe(true);
  expect(problems().filter((p) => !p.includes('Applying inline style violates'))).toEqual([]);
});

test('the square program of examples/ runs from the Program panel on the Virtual Arduino and ends where the script and the command line end', async ({
  page,
}) => {
  // The board runs in real time (slower on a busy machine): generous waits, nothing timed.
  test.setTimeout(300_000);
  const file = 'examples/square.program.json';
  const program = JSON.parse(await readFile(file, 'utf8')) as Program;
  const { problems } = await connectVirtual(page);
  // Where it ends, as the scripting API plans it (plain data, nothing moves).
  const plan = await page.evaluate((p) => window.arm3r.plan(p), program);
  if (!plan.ok) throw new Error(plan.message);
  await openProgram(page);
  await page.locator('#program-import').setInputFiles(file);
  await expect(page.locator('#program-msg')).toHaveText(`Loaded “${program.name}”: 10 steps.`);
  await page.locator('#program-run').click();
  await expect(page.locator('#program-msg')).toHaveText('Run: done.', { timeout: 240_000 });
  const s = await waitIdle(page, 30_000);
  const ended = s.commandedDeg!.map((v) => Math.round(v * 100) / 100);
  const measured = s.qDeg.map((v) => Math.round(v * 100) / 100);
  console.log(
    `${file} from the Program panel ended at commanded ${JSON.stringify(ended)}, measured ${JSON.stringify(measured)} deg`,
  );
  s.commandedDeg!.forEach((v, j) => expect(v).toBeCloseTo(plan.endJoints[j]!, 2));
  expect(s.pen).toBe('up');
  expect(problems().filter((p) => !p.includes('Applying inline style violates'))).toEqual([]);
});

/** A program file of `steps`, as setInputFiles takes it. */
const programFile = (name: string, steps: unknown[]) => ({
  name: `${name}.json`,
  mimeType: 'application/json',
  buffer: Buffer.from(JSON.stringify({ arm3r: 'program', version: 1, name, steps })),
});

test('the largest program the import takes (500 write steps of 60 characters) is checked in the planner’s worker: the page keeps the Virtual Arduino and says how far the check is', async ({
  page,
}) => {
  // The board runs in real time and the check plans about an hour of writing: generous waits.
  test.setTimeout(300_000);
  const workers: string[] = [];
  page.on('worker', (w) => workers.push(w.url()));
  const { problems } = await connectVirtual(page);
  await openProgram(page);
  const text = '0123456789'.repeat(6);
  const writes = Array.from({ length: 500 }, () => ({ kind: 'write', text, height: 0.2 }));
  await page.locator('#program-import').setInputFiles(programFile('500 writes', writes));
  await expect(page.locator('#program-msg')).toHaveText('Loaded “500 writes”: 500 steps.');
  await page.locator('#program-check').click();
  // The page answers while the worker plans: the panel counts the steps as they are checked.
  await expect(page.locator('#program-msg')).toHaveText(/^Check: checking step \d+ of 500…$/);
  // Each of these writings lasts over a minute: the whole passes the hour before step 60.
  await expect(page.locator('#program-msg')).toHaveText(
    /^Check: step [1-5]\d \(Write “0123456789.*”\): the program lasts 36\d\d s by the end of this step; a whole program lasts at most 3600 s \(one hour: a lesson is under an hour\)/,
    { timeout: 240_000 },
  );
  expect(workers.some((u) => /program\.worker/.test(u))).toBe(true);
  // The link was served all along: still connected, idle, the firmware named.
  await expect(page.locator('#link-state')).toHaveText('idle');
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)');
  expect(problems().filter((p) => !p.includes('Applying inline style violates'))).toEqual([]);
});

test('a program longer than an hour is refused as it is imported, saying what and the limit', async ({
  page,
}) => {
  const { problems } = await openApp(page);
  await openProgram(page);
  const waits = Array.from({ length: 500 }, () => ({ kind: 'wait', seconds: 300 }));
  await page.locator('#program-import').setInputFiles(programFile('500 waits', waits));
  await expect(page.locator('#program-msg')).toHaveText(
    "The file was not loaded; nothing was changed: step 13 (wait): the program's waits and durations add up to 3900 s by this step; " +
      'a whole program lasts at most 3600 s (one hour: a lesson is under an hour); split it into shorter programs or shorten its waits and moves.',
  );
  await expect(steps(page)).toHaveCount(0);
  expect(problems()).toEqual([]);
});
