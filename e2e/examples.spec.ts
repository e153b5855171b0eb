/**
 * The paper examples: each loads with one click and shows what the paper's figure shows: the
 * profile curves of Figs 6-9 with their read-off numbers, the poses of Figs 10, 11 and 13, the
 * home-to-goal moves of Figs 14-15 (the arm ends at the goal, the page's plots show the move).
 * Also the "How it was computed" panel for the paper's goal, and the CSV export of a move.
 */
import { readFile } from 'node:fs/promises';
import { expect, test, type Page } from '@playwright/test';
import { keepScreenshot, openApp, state, waitIdle } from './fixtures/app';

async function openPanel(page: Page, id: string): Promise<void> {
  const details = page.locator(`#panel-${id}`);
  if (!(await details.evaluate((d: HTMLDetailsElement) => d.open))) await details.locator('summary').click();
}

async function loadExample(page: Page, id: string): Promise<void> {
  await openPanel(page, 'examples');
  await page.locator(`#example-${id}`).click();
  await expect(page.locator('#example-view')).toHaveAttribute('data-example', id);
  await expect(page.locator('#example-view')).toHaveAttribute('data-state', 'done', { timeout: 30_000 });
}

/** The facts table of a profile example: row label -> cells. */
async function facts(page: Page): Promise<Record<string, string[]>> {
  return page
    .locator('#example-facts tbody tr')
    .evaluateAll((rows) =>
      Object.fromEntries(
        rows.map((r) => [
          r.querySelector('th')!.textContent,
          [...r.querySelectorAll('td')].map((c) => c.textContent),
        ]),
      ),
    );
}

/** The curve labels in each of the three plots' legends. */
async function legends(page: Page): Promise<string[][]> {
  return page
    .locator('#example-profile .example-plot')
    .evaluateAll((figs) =>
      figs.map((f) => [...f.querySelectorAll('.u-legend .u-series th')].map((t) => t.textContent!.trim())),
    );
}

test('Figs 6-9: the profiles with the captions’ parameters and what the curves show', async ({
  page,
}, info) => {
  const { problems } = await openApp(page);
  const before = await state(page);

  await loadExample(page, 'fig6');
  await expect(page.locator('#example-view h3')).toHaveText('Figure 6: Quintic, rest to rest');
  expect(await legends(page)).toEqual([['v0 = 0'], ['v0 = 0'], ['v0 = 0']]);
  let f = await facts(page);
  expect(f['start velocity']).toEqual(['0']);
  expect(f['peak velocity']).toEqual(['0.0375 at t = 25 s']); // 1.875 (qf - q0) / tf at mid-time
  expect(f['end position']).toEqual(['1']);
  expect(f['highest position']).toEqual(['1']);
  await expect(page.locator('#example-profile canvas')).toHaveCount(3);

  await loadExample(page, 'fig7');
  f = await facts(page);
  expect(f['start velocity']).toEqual(['0.5']);
  expect(Number(f['highest position']![0])).toBeGreaterThan(3); // the overshoot of v0 = 0.5
  expect(f['end position']).toEqual(['1']);

  await loadExample(page, 'fig8');
  f = await facts(page);
  expect(f['cruise velocity V']).toEqual(['0.03']);
  expect(f['blend time tb']).toEqual(['16.67 s']);

  await loadExample(page, 'fig9');
  expect(await legends(page)).toEqual(Array(3).fill(['V = 0.025', 'V = 0.035']));
  f = await facts(page);
  expect(f['cruise velocity V']).toEqual(['0.025', '0.035']);
  expect(f['blend time tb']).toEqual(['10 s', '21.43 s']);
  expect(f['end position']).toEqual(['1', '1']);
  await keepScreenshot(page, '#example-view', 'example-fig9.png', info);

  // The profile figures do not touch the arm.
  const after = await state(page);
  expect(after.arm).toBe(before.arm);
  expect(after.qDeg).toEqual(before.qDeg);
  expect(problems()).toEqual([]);
});

test('Figs 10, 11, 13: the arm at the figure’s joint angles, the pen where the figure has it', async ({
  page,
}) => {
  test.setTimeout(120_000);
  const { problems } = await openApp(page);
  const cases = [
    { id: 'fig10', arm: 'Paper (Table 1)', q: [0, 0, 0], pen: 'x = 21.30 cm, y = 0.00 cm, φ = 0.0°' },
    {
      id: 'fig11',
      arm: 'Paper, Table 1 as printed',
      q: [60, 60, 60],
      pen: 'x = -0.65 cm, y = 17.58 cm, φ = 180.0°',
    },
    { id: 'fig13', arm: 'Paper, 10 cm pen holder', q: [0, 0, 0], pen: 'x = 30.30 cm, y = 0.00 cm, φ = 0.0°' },
  ];
  for (const c of cases) {
    await loadExample(page, c.id);
    const s = await waitIdle(page);
    expect(s.arm).toBe(c.arm);
    s.qDeg.forEach((v, j) => expect(Math.abs(v - c.q[j]!)).toBeLessThan(0.05));
    await expect(page.locator('#example-expected')).toContainText(`pen ${c.pen}`);
    await expect(page.locator('#example-readout')).toContainText(`pen ${c.pen}`);
    await expect(page.locator('#pen-readout')).toHaveText(`Pen: ${c.pen}`);
  }
  expect(problems()).toEqual([]);
});

const MOVES = [
  { id: 'fig14', goal: [12, 10, 90], q: [51.1, -107.6, 146.5] },
  { id: 'fig15a', goal: [16, 10, 45], q: [76.9, -125.0, 93.1] },
  { id: 'fig15b', goal: [10, 10, 45], q: [113.9, -156.8, 87.9] },
];

test('Figs 14-15: from home (30.3, 0, 0) to each goal pose', async ({ page }, info) => {
  test.setTimeout(150_000);
  const { problems } = await openApp(page);
  for (const m of MOVES) {
    await loadExample(page, m.id);
    const s = await waitIdle(page);
    expect(s.arm).toBe('Paper, 10 cm pen holder');
    // The move was home to the goal: a 3 s quintic in joint space, its pen path from (30.3, 0).
    expect(s.plan).toMatchObject({ profile: 'quintic', space: 'joint', duration: 3 });
    expect(s.plan!.pen[0]!.x).toBeCloseTo(30.3, 6);
    expect(s.plan!.pen[0]!.y).toBeCloseTo(0, 6);
    const end = s.plan!.pen.at(-1)!;
    expect(end.x).toBeCloseTo(m.goal[0]!, 6);
    expect(end.y).toBeCloseTo(m.goal[1]!, 6);
    s.qDeg.forEach((v, j) => expect(Math.abs(v - m.q[j]!)).toBeLessThan(0.1));
    expect([s.target.x, s.target.y, Math.round(s.target.phiDeg)]).toEqual(m.goal);
    const [x, y, phi] = m.goal;
    await expect(page.locator('#example-readout')).toContainText(
      `pen x = ${x!.toFixed(2)} cm, y = ${y!.toFixed(2)} cm, φ = ${phi!.toFixed(1)}°`,
    );
    if (m.id === 'fig14') await keepScreenshot(page, 'body', 'example-fig14-page.png', info);
  }
  expect(problems()).toEqual([]);
});

test('How it was computed: the paper goal worked through eqs 13-23, both branches, the chosen one', async ({
  page,
}, info) => {
  const { problems } = await openApp(page);
  await openPanel(page, 'explain');
  const ik = page.locator('#explain-ik');
  await expect(ik.locator('h3')).toHaveText('Inverse kinematics of the target (12 cm, 10 cm, 90°)');
  await expect(ik).toContainText('= 12 − 1·cos(90°) = 12 cm');
  await expect(ik).toContainText('= √(12² + 9²) = 15 cm');
  await expect(ik.locator('.branch')).toHaveCount(2);
  await expect(ik.locator('.branch-chosen h4')).toHaveText('Elbow up: chosen');
  await expect(ik.locator('.branch-chosen .readout')).toHaveText('θ = (77.46°, −84.78°, 97.32°)');
  await expect(ik.locator('.branch[data-elbow=down] h4')).toHaveText('Elbow down: outside the limits');
  await expect(page.locator('#explain-why')).toContainText('Only elbow up is within the joint limits');
  // The DH chain of the current joints (home): 0Ttool's translation is the pen at (21.3, 0).
  await expect(page.locator('#explain-fk > .matrix-box')).toHaveCount(6);
  await expect(page.locator('#explain-fk-pose')).toHaveText(
    'From ⁰T_tool (eqs 10-12): x = 21.3 cm, y = 0 cm, φ = 0°',
  );
  // It follows the target.
  await page.locator('#pose-x').fill('16');
  await page.locator('#pose-phi').fill('45');
  await expect(ik.locator('h3')).toHaveText('Inverse kinematics of the target (16 cm, 10 cm, 45°)');
  await keepScreenshot(page, '#panel-explain', 'explain-panel.png', info);
  expect(problems()).toEqual([]);
});

test('Export CSV: the planned move with units in the header', async ({ page }, info) => {
  const { problems } = await openApp(page);
  await openPanel(page, 'export');
  await expect(page.locator('#export-csv')).toBeEnabled();
  const s = await state(page);
  const [download] = await Promise.all([page.waitForEvent('download'), page.locator('#export-csv').click()]);
  expect(download.suggestedFilename()).toBe('arm3r-quintic-joint-2s.csv');
  const path = info.outputPath('move.csv');
  await download.saveAs(path);
  const lines = (await readFile(path, 'utf8')).trimEnd().split('\n');
  expect(lines[0]).toBe(
    't_s,q1_deg,q2_deg,q3_deg,qd1_deg_per_s,qd2_deg_per_s,qd3_deg_per_s,qdd1_deg_per_s2,qdd2_deg_per_s2,qdd3_deg_per_s2,x_cm,y_cm,phi_deg',
  );
  expect(lines).toHaveLength(s.plan!.samples + 1);
  const last = lines.at(-1)!.split(',').map(Number);
  expect(last[0]).toBe(2);
  expect(last.slice(10)).toEqual([12, 10, 90]);
  await expect(page.locator('#export-msg')).toHaveText(
    `Saved arm3r-quintic-joint-2s.csv: ${s.plan!.samples} rows, angles in degrees.`,
  );
  expect(problems()).toEqual([]);
});
