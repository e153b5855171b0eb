/**
 * Settings: the arm and the planned move round-trip through an exported JSON file and through the
 * share link; saved settings survive a reload; a hostile share link or file is refused with a
 * message and never reaches the page as HTML.
 */
import { readFile } from 'node:fs/promises';
import { expect, test, type Page } from '@playwright/test';
import { MAX_SETTINGS_CHARS } from '../src/settings/file';
import { freezeTime, installClock, keepScreenshot, setPose, state, waitIdle } from './fixtures/app';

/** Open the page at a URL (maybe with a share link) and wait until the simulated arm is ready. */
async function open(page: Page, url = '/'): Promise<{ problems: string[] }> {
  const problems: string[] = [];
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('dialog', (d) => {
    problems.push(`dialog: ${d.message()}`);
    void d.dismiss();
  });
  await page.goto(url);
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  return { problems };
}

async function openSettings(page: Page): Promise<void> {
  const details = page.locator('#panel-settings');
  if (!(await details.evaluate((d: HTMLDetailsElement) => d.open))) await details.locator('summary').click();
}

/** A custom arm typed into the settings panel, a target and an LSPB move in the trajectory panel. */
async function makeCustomSetup(page: Page): Promise<void> {
  await openSettings(page);
  await page.locator('#settings-arm').selectOption('custom');
  await page.locator('#custom-name').fill('Bench arm (v2)');
  await page.locator('#custom-a1').fill('12');
  await page.locator('#custom-a2').fill('9');
  await page.locator('#custom-a3').fill('2');
  await page.locator('#custom-min2').fill('-150');
  await page.locator('#custom-apply').click();
  await expect(page.locator('#settings-status')).toHaveText('Arm: Bench arm (v2).');
  await setPose(page, 14, 6, 30);
  await page.locator('#pose-elbow').selectOption('up');
  await page.getByRole('radio', { name: 'LSPB' }).check();
  await page.locator('#traj-duration').fill('2.5');
  await page.locator('#traj-duration').press('Enter');
  await expect.poll(async () => (await state(page)).plan?.profile).toBe('lspb');
}

function expectCustomSetup(s: Awaited<ReturnType<typeof state>>): void {
  expect(s.arm).toBe('Bench arm (v2)');
  expect(s.target.x).toBeCloseTo(14, 9);
  expect(s.target.y).toBeCloseTo(6, 9);
  expect(s.target.phiDeg).toBeCloseTo(30, 9);
  expect(s.plan?.profile).toBe('lspb');
  expect(s.plan?.duration).toBeCloseTo(2.5, 9);
}

test('a custom arm takes its servos’ speed and acceleration: slower servos plan a longer fastest move; a bad one is refused', async ({
  page,
}) => {
  await open(page);
  await setPose(page, 12, 10, 90);
  await page.getByRole('radio', { name: 'As fast as the servos allow' }).check();
  await expect.poll(async () => (await state(page)).plan?.duration ?? 0).toBeGreaterThan(0);
  const fast = (await state(page)).plan!.duration;
  await openSettings(page);
  await page.locator('#settings-arm').selectOption('custom');
  // The fields start from the current arm: the MG995's 60 deg in 0.17 s.
  await expect(page.locator('#custom-speed1')).toHaveValue('352.94');
  await page.locator('#custom-name').fill('Slow servos');
  for (const j of [1, 2, 3]) await page.locator(`#custom-speed${j}`).fill('30');
  await page.locator('#custom-accel3').fill('0');
  await page.locator('#custom-apply').click();
  await expect(page.locator('#settings-errors')).toContainText('The arm was not changed');
  // Said under the field, in the page's names, the field marked invalid.
  await expect(page.locator('#custom-accel3')).toHaveAttribute('aria-invalid', 'true');
  await expect(page.locator('#custom-accel3-msg')).toHaveText(
    'θ3 servo acceleration = 0°/s² is out of range: allowed more than 0 and at most 36000°/s².',
  );
  expect((await state(page)).arm).not.toBe('Slow servos');
  await page.locator('#custom-accel3').fill('200');
  await page.locator('#custom-apply').click();
  await expect(page.locator('#settings-status')).toHaveText('Arm: Slow servos.');
  await page.locator('#traj-plan').click();
  // theta3 travels 97.3 deg at 30 deg/s: at least 3.2 s.
  await expect.poll(async () => (await state(page)).plan?.duration ?? 0).toBeGreaterThan(97.3 / 30);
  expect((await state(page)).plan!.duration).toBeGreaterThan(fast * 2);
});

test('settings round-trip through an exported JSON file', async ({ page, browser }, info) => {
  test.setTimeout(120_000); // two pages
  const { problems } = await open(page);
  await makeCustomSetup(page);
  const [download] = await Promise.all([
    page.waitForEvent('download'),
    page.locator('#settings-export').click(),
  ]);
  expect(download.suggestedFilename()).toBe('arm3r-settings.json');
  const path = info.outputPath('arm3r-settings.json');
  await download.saveAs(path);
  const doc = JSON.parse(await readFile(path, 'utf8'));
  expect(doc).toMatchObject({
    format: 'arm3r-settings',
    version: 1,
    arm: { name: 'Bench arm (v2)', linksCm: [12, 9, 2] },
    move: { target: { xCm: 14, yCm: 6, phiDeg: 30 }, elbow: 'up', profile: 'lspb', durationS: 2.5 },
  });
  expect(doc.arm.limitsDeg[1][0]).toBeCloseTo(-150, 9);
  await keepScreenshot(page, '#panel-settings', 'settings-panel.png', info);

  // A fresh browser (nothing saved) imports the file and has the same arm and move.
  const fresh = await browser.newContext();
  const other = await fresh.newPage();
  await open(other);
  expect((await state(other)).arm).toBe('Paper (Table 1)');
  await openSettings(other);
  await other.locator('#settings-import').setInputFiles(path);
  await expect(other.locator('#settings-status')).toHaveText('Settings loaded from the file.');
  await expect(other.locator('#settings-arm')).toHaveValue('custom');
  await expect(other.locator('#custom-a1')).toHaveValue('12');
  expectCustomSetup(await state(other));
  await fresh.close();
  expect(problems).toEqual([]);
});

test('settings round-trip through the share link, start pose included', async ({ page, browser }) => {
  test.setTimeout(120_000); // two pages and two moves
  const { problems } = await open(page);
  await makeCustomSetup(page);
  // Start the move from somewhere other than home, so the link must carry the start pose.
  await page.locator('#pose-go').click();
  await waitIdle(page);
  await setPose(page, 10, 12, 60);
  await expect.poll(async () => (await state(page)).target.y).toBe(12);
  const here = await state(page);
  await openSettings(page);
  await page.locator('#settings-share').click();
  await expect(page.locator('#settings-status')).toHaveText(/Share link copied|Copy the share link/);
  const url = await page.locator('#settings-share-url').inputValue();
  expect(url).toMatch(/#v=1&arm=custom&name=Bench%20arm%20\(v2\)&links=12,9,2&limits=/);
  expect(url).toMatch(/&to=10,12,60/);
  expect(new URL(page.url()).hash).toBe(new URL(url).hash);

  const fresh = await browser.newContext();
  const other = await fresh.newPage();
  await open(other, url);
  await expect(other.locator('#settings-status')).toHaveText(
    'Loaded the arm and the move from the share link.',
  );
  // The arm drives to the link's start pose, then shows the same planned move.
  await expect
    .poll(async () => (await state(other)).qDeg.map((v) => +v.toFixed(2)), { timeout: 15_000 })
    .toEqual(here.qDeg.map((v) => +v.toFixed(2)));
  await expect.poll(async () => (await state(other)).plan?.profile).toBe('lspb');
  const s = await state(other);
  expect(s.arm).toBe('Bench arm (v2)');
  expect([s.target.x, s.target.y]).toEqual([10, 12]);
  expect(s.target.phiDeg).toBeCloseTo(60, 9);
  expect(s.plan!.duration).toBeCloseTo(2.5, 9);
  s.plan!.toDeg!.forEach((v, j) => expect(v).toBeCloseTo(here.plan!.toDeg![j]!, 6));
  await fresh.close();
  expect(problems).toEqual([]);
});

test('a change made just before the page is left is saved (the debounced save is flushed on pagehide)', async ({
  page,
}) => {
  // The page's time frozen: the 300 ms debounce never runs, so only the flush can save it.
  await installClock(page);
  await open(page);
  await freezeTime(page);
  await openSettings(page);
  await page.locator('#settings-arm').selectOption('paper-pen-holder');
  await expect.poll(async () => (await state(page)).arm).toBe('Paper, 10 cm pen holder');
  expect(await page.evaluate(() => localStorage.getItem('arm3r.settings.v1') ?? '')).not.toContain(
    'paper-pen-holder',
  );
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  expect((await state(page)).arm).toBe('Paper, 10 cm pen holder');
});

test('saved settings come back after a reload; tampered ones are ignored with a message', async ({
  page,
}) => {
  await open(page);
  await openSettings(page);
  await page.locator('#settings-arm').selectOption('paper-pen-holder');
  await expect.poll(async () => (await state(page)).arm).toBe('Paper, 10 cm pen holder');
  // Saving is debounced: wait until it is written, however late the machine runs the timer.
  await expect
    .poll(() => page.evaluate(() => localStorage.getItem('arm3r.settings.v1') ?? ''))
    .toContain('paper-pen-holder');
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  expect((await state(page)).arm).toBe('Paper, 10 cm pen holder');

  await page.evaluate(() =>
    localStorage.setItem(
      'arm3r.settings.v1',
      '{"format":"arm3r-settings","version":1,"arm":{"preset":"<img src=x onerror=alert(1)>"}}',
    ),
  );
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  expect((await state(page)).arm).toBe('Paper (Table 1)');
  await expect(page.locator('#panel-settings')).toHaveJSProperty('open', true);
  await expect(page.locator('#settings-errors')).toContainText(
    'saved settings were ignored: settings.arm.preset must be one of paper, paper-pen-holder',
  );
  await expect(page.locator('#settings-errors img')).toHaveCount(0);
});

const HOSTILE: [string, string, RegExp][] = [
  [
    'markup as the arm',
    '#v=1&arm=%3Cimg%20src%3Dx%20onerror%3Dalert(1)%3E&to=12,10,90',
    /arm must be one of paper, paper-pen-holder, custom; got a string containing U\+003C \(less-than sign\)/,
  ],
  [
    'a script as the arm name',
    '#v=1&arm=custom&name=%3Cscript%3Ealert(1)%3C%2Fscript%3E&links=10,10,1&limits=0,180,-120,0,0,150&speed=300,300,300&accel=1700,1700,1700&home=0,0,0',
    /name contains U\+003C \(less-than sign\), which is not allowed/,
  ],
  ['a prototype-polluting key', '#v=1&__proto__[polluted]=1&to=12,10,90', /unknown parameter/],
  [
    'NaN and huge numbers',
    '#v=1&to=NaN,1e308,90',
    /"to x" must be a plain decimal number .*\n.*"to y" must be a position at least -1000 and at most 1000 cm; got 1e\+308/,
  ],
  // 4000 characters for the arm and the move, 8000 for a program (prog).
  ['an overlong link', '#v=1&name=' + 'x'.repeat(13_000), /at most 12000 are accepted/],
];

async function expectRefused(page: Page, message: RegExp): Promise<void> {
  const errors = page.locator('#settings-errors');
  await expect(page.locator('#panel-settings')).toHaveJSProperty('open', true);
  await expect(errors).toContainText('The share link was refused; nothing was loaded from it:');
  await expect.poll(() => errors.innerText()).toMatch(message);
  await expect(page.locator('#errors')).toContainText('The share link was refused');
  // Nothing of it reached the page as markup, nothing ran, nothing was loaded.
  await expect(page.locator('#settings-errors *:not(li)')).toHaveCount(0);
  await expect(page.locator('img[src="x"], #controls script')).toHaveCount(0);
  expect(await page.evaluate(() => (Object.prototype as Record<string, unknown>).polluted)).toBeUndefined();
  const s = await state(page);
  expect(s.arm).toBe('Paper (Table 1)');
  expect([s.target.x, s.target.y, s.target.phiDeg]).toEqual([12, 10, 90]); // the page's default target
}

test('a hostile share link is refused with a message, on opening and when pasted later', async ({
  page,
}, info) => {
  const [first, ...rest] = HOSTILE;
  // Opening the page with it.
  const { problems } = await open(page, '/' + first![1]);
  await expectRefused(page, first![2]);
  await keepScreenshot(page, '#panel-settings', 'hostile-link.png', info);
  // Pasting others into the address bar of the open page (a hash change, no reload).
  for (const [, fragment, message] of rest) {
    await page.evaluate((f) => {
      location.hash = f;
    }, fragment);
    await expectRefused(page, message);
  }
  expect(problems).toEqual([]);
});

test('a hostile settings file is refused and changes nothing', async ({ page }, info) => {
  await open(page);
  await openSettings(page);
  const path = info.outputPath('hostile.json');
  const { writeFile } = await import('node:fs/promises');
  await writeFile(
    path,
    JSON.stringify({
      format: 'arm3r-settings',
      version: 1,
      arm: {
        name: '<b>x</b>',
        linksCm: [1e308, 'x', -1],
        limitsDeg: [
          [0, 180],
          [0, 120],
          [0, 150],
        ],
        maxSpeedDegPerS: [1, 1, 1],
        maxAccelDegPerS2: [1, 1, 1],
        homeDeg: [0, 0, 0],
      },
    }).replace('"format"', '"__proto__":{"polluted":true},"format"'),
  );
  await page.locator('#settings-import').setInputFiles(path);
  const errors = page.locator('#settings-errors');
  await expect(errors).toContainText('The file was not loaded; nothing was changed:');
  const text = await errors.innerText();
  expect(text).toMatch(/settings has a key "__proto__", which is never allowed/);
  expect(text).toMatch(/settings\.arm\.name contains U\+003C/);
  expect(text).toMatch(/linksCm\[0\] must be a link length more than 0 and at most 200 cm; got 1e\+308/);
  expect(text).toMatch(/linksCm\[1\] must be a link length .* got "x"/);
  await expect(page.locator('#settings-errors b')).toHaveCount(0);
  expect((await state(page)).arm).toBe('Paper (Table 1)');
  expect(await page.evaluate(() => (Object.prototype as Record<string, unknown>).polluted)).toBeUndefined();
  // A file over the size a settings file may have is refused before it is read.
  await page.locator('#settings-import').setInputFiles({
    name: 'huge.json',
    mimeType: 'application/json',
    buffer: Buffer.alloc(MAX_SETTINGS_CHARS + 1, ' '),
  });
  await expect(page.locator('#settings-errors li')).toHaveText([
    'The file was not loaded:',
    `it is ${MAX_SETTINGS_CHARS + 1} bytes; a settings file is at most ${MAX_SETTINGS_CHARS} bytes`,
  ]);
  expect((await state(page)).arm).toBe('Paper (Table 1)');
});

test('a custom arm takes its servos’ jerk limit: the jerk-limited profile plans slower with a softer one; a bad one is refused', async ({
  page,
}) => {
  await open(page);
  await setPose(page, 12, 10, 90);
  await page.getByRole('radio', { name: 'Jerk-limited', exact: true }).check();
  await page.getByRole('radio', { name: 'As fast as the servos allow' }).check();
  await expect.poll(async () => (await state(page)).plan?.duration ?? 0).toBeGreaterThan(0);
  const fast = (await state(page)).plan!.duration;
  await openSettings(page);
  await page.locator('#settings-arm').selectOption('custom');
  // The MG995 default: 300 rad/s^3.
  await expect(page.locator('#custom-jerk1')).toHaveValue('17189');
  await page.locator('#custom-name').fill('Soft servos');
  await page.locator('#custom-jerk2').fill('-5');
  await page.locator('#custom-apply').click();
  await expect(page.locator('#custom-jerk2')).toHaveAttribute('aria-invalid', 'true');
  await expect(page.locator('#custom-jerk2-msg')).toContainText('θ2 servo jerk = -5°/s³ is out of range');
  for (const j of [1, 2, 3]) await page.locator(`#custom-jerk${j}`).fill('500');
  await page.locator('#custom-apply').click();
  await expect(page.locator('#settings-status')).toHaveText('Arm: Soft servos.');
  await page.locator('#traj-plan').click();
  await expect.poll(async () => (await state(page)).plan?.duration ?? 0).toBeGreaterThan(fast * 2);
});
