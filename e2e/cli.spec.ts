/**
 * The command line and the page give the same CSV for the same move, byte for byte: the page's
 * Export CSV downloaded, and `npx arm3r plan ... --csv -` run as a teacher runs it.
 */
import { execFile } from 'node:child_process';
import { readFile } from 'node:fs/promises';
import { promisify } from 'node:util';
import { expect, test, type Page } from '@playwright/test';
import { PAGE_DEFAULT_MOVE } from '../test-support/cli/page-moves';
import { openApp, state, waitIdle } from './fixtures/app';

const run = promisify(execFile);

async function pageCsv(page: Page, path: string): Promise<string> {
  const details = page.locator('#panel-export');
  if (!(await details.evaluate((d: HTMLDetailsElement) => d.open))) await details.locator('summary').click();
  await expect(page.locator('#export-csv')).toBeEnabled();
  const [download] = await Promise.all([page.waitForEvent('download'), page.locator('#export-csv').click()]);
  await download.saveAs(path);
  return readFile(path, 'utf8');
}

/** The CSV on stdout of `npx arm3r <argv> --csv -` (it exits 0, or execFile rejects with its stderr). */
async function cliCsv(argv: string[]): Promise<string> {
  const r = await run('npx', ['--no-install', 'arm3r', ...argv, '--csv', '-'], { encoding: 'utf8' });
  expect(r.stderr).toMatch(/^Planned a /);
  return r.stdout;
}

test('arm3r plan --csv and the page’s Download CSV are the same bytes (the page’s default move)', async ({
  page,
}, info) => {
  const { problems } = await openApp(page);
  // The page starts at home, its target the paper's goal, quintic in joint space over 2 s.
  const s = await state(page);
  expect(s.plan).not.toBeNull();
  const fromPage = await pageCsv(page, info.outputPath('page.csv'));
  const fromCli = await cliCsv(['plan', '--from', '21.3,0,0', ...PAGE_DEFAULT_MOVE]);
  expect(fromPage.split('\n')).toHaveLength(103); // the header, 101 samples, the final line end
  expect(fromCli).toBe(fromPage);
  expect(problems()).toEqual([]);
});

test('the same bytes for an LSPB straight line over 5 s, angles in radians', async ({ page }, info) => {
  const { problems } = await openApp(page);
  await page.getByRole('radio', { name: 'LSPB', exact: true }).check();
  await page.getByRole('radio', { name: 'Cartesian line', exact: true }).check();
  await page.getByRole('radio', { name: 'Duration', exact: true }).check();
  await page.locator('#traj-duration').fill('5');
  await page.locator('#traj-plan').click();
  await expect(page.locator('#traj-msg')).toHaveText('');
  const details = page.locator('#panel-export');
  await details.locator('summary').click();
  await page.getByRole('radio', { name: 'radians', exact: true }).check();
  const fromPage = await pageCsv(page, info.outputPath('page.csv'));
  const fromCli = await cliCsv([
    'plan',
    '--to',
    '12,10,90',
    '--profile',
    'lspb',
    '--space',
    'cartesian',
    '--duration',
    '5',
    '--units',
    'rad',
  ]);
  expect(fromPage.split('\n')[0]).toMatch(/^t_s,q1_rad,/);
  expect(fromCli).toBe(fromPage);
  expect(problems()).toEqual([]);
});

test('the same bytes from where the arm stands: the page after a joint move, arm3r plan --start-joints', async ({
  page,
}, info) => {
  const { problems } = await openApp(page);
  for (const [j, v] of ['120', '-30', '40'].entries()) {
    await page.locator(`#joint-${j + 1}`).fill(v);
    await page.locator(`#joint-${j + 1}`).press('Enter');
    await waitIdle(page);
  }
  const s = await waitIdle(page);
  expect(s.qDeg.map((v) => +v.toFixed(9))).toEqual([120, -30, 40]);
  await page.locator('#traj-plan').click();
  await expect(page.locator('#traj-msg')).toHaveText('');
  const fromPage = await pageCsv(page, info.outputPath('page.csv'));
  const fromCli = await cliCsv(['plan', '--start-joints', '120,-30,40', ...PAGE_DEFAULT_MOVE]);
  expect(fromPage.split('\n')[1]).toMatch(/^0,120,-30,40,/);
  expect(fromCli).toBe(fromPage);
  expect(problems()).toEqual([]);
});
