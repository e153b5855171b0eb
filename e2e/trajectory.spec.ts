/**
 * Trajectory planning in the page: every profile in joint space and as a Cartesian line plans with
 * the right plot series, plays to the target on the simulated arm, and a Cartesian line's traced
 * path is straight; LSPB's cruise-speed range; pause, resume, scrub and speed; via points.
 * Moves play on the page's frozen clock (fixtures/app.ts, installClock), so what the simulated
 * arm traces does not depend on how busy the machine is.
 */
import { expect, test, type Page } from '@playwright/test';
import {
  canvasStats,
  deviationFromChord,
  freezeTime,
  installClock,
  openApp,
  playToEnd,
  runTime,
  runUntilIdle,
  setPose,
  state,
  waitIdle,
} from './fixtures/app';

async function choose(page: Page, profile: string, space: string, duration = '1') {
  await page.getByRole('radio', { name: profile, exact: true }).check();
  await page.getByRole('radio', { name: space, exact: true }).check();
  await page.getByRole('radio', { name: 'Duration', exact: true }).check();
  await page.locator('#traj-duration').fill(duration);
}

async function planAndCheckPlots(page: Page, profile: string) {
  await page.locator('#traj-plan').click();
  await expect(page.locator('#traj-msg')).toHaveText('');
  const s = await state(page);
  expect(s.plan).not.toBeNull();
  const plots = page.locator('#plots .plot');
  await expect(plots).toHaveCount(4);
  await expect(plots.nth(0)).toHaveAttribute('data-series', 'θ1,θ2,θ3,θ1 followed,θ2 followed,θ3 followed');
  await expect(plots.nth(1)).toHaveAttribute('data-series', 'θ1,θ2,θ3');
  await expect(plots.nth(2)).toHaveAttribute('data-series', 'θ1,θ2,θ3');
  await expect(plots.nth(3)).toHaveAttribute('data-series', 'θ1,θ2,θ3');
  for (let k = 0; k < 4; k++)
    await expect(plots.nth(k)).toHaveAttribute('data-samples', String(s.plan!.samples));
  await expect(page.locator('.plots-empty')).toBeHidden();
  const blends = Number(await plots.nth(0).getAttribute('data-blends'));
  if (profile === 'LSPB') expect(blends).toBeGreaterThan(0);
  else expect(blends).toBe(0);
  await expect(page.locator('.plot .u-title')).toHaveText([
    'Position (deg)',
    'Velocity (deg/s)',
    'Acceleration (deg/s²)',
    'Jerk (deg/s³)',
  ]);
  const st = await canvasStats(page, '#plots .plot >> nth=1 >> canvas');
  expect(st.drawnShare).toBeGreaterThan(0.01);
  return s;
}

for (const profile of ['Cubic', 'Quintic', 'LSPB', 'Jerk-limited']) {
  test(`${profile}: joint space and a Cartesian line plan, plot and play to the target`, async ({ page }) => {
    await installClock(page);
    const { problems } = await openApp(page);
    // Joint space, home -> (16, 10, 45 deg).
    await choose(page, profile, 'Joint');
    await setPose(page, 16, 10, 45);
    const planned = await planAndCheckPlots(page, profile);
    expect(planned.plan!.space).toBe('joint');
    expect(planned.plan!.profile).toBe(profile === 'Jerk-limited' ? 'jerk' : profile.toLowerCase());
    expect(planned.plan!.duration).toBe(1);
    await expect(page.locator('#traj-info')).toContainText(`${profile} · joint space · 1.00 s`);
    let done = await playToEnd(page, '#traj-play');
    done.qDeg.forEach((v, j) => expect(Math.abs(v - planned.plan!.toDeg![j]!)).toBeLessThan(0.05));
    await expect(page.locator('#pen-readout')).toHaveText('Pen: x = 16.00 cm, y = 10.00 cm, φ = 45.0°');
    expect(done.playback.t).toBe(1);

    // Cartesian line (16, 10) -> (10, 10), phi 45 deg.
    await choose(page, profile, 'Cartesian line');
    await setPose(page, 10, 10, 45);
    const line = await planAndCheckPlots(page, profile);
    expect(line.plan!.space).toBe('cartesian');
    expect(deviationFromChord(line.plan!.pen)).toBeLessThan(1e-6);
    done = await playToEnd(page, '#traj-play');
    await expect(page.locator('#pen-readout')).toHaveText('Pen: x = 10.00 cm, y = 10.00 cm, φ = 45.0°');
    // The followed trace: from the start to the goal, straight to within the servos' lag (the
    // chord is y = 10). On page time the simulated arm reports every 10 ms: a 1 s line leaves
    // about 100 points, however slowly the machine ran them.
    expect(done.trace.length).toBeGreaterThan(50);
    expect(Math.hypot(done.trace[0]!.x - 16, done.trace[0]!.y - 10)).toBeLessThan(0.05);
    const last = done.trace[done.trace.length - 1]!;
    expect(Math.abs(last.x - 10)).toBeLessThan(0.005);
    expect(Math.max(...done.trace.map((p) => Math.abs(p.y - 10)))).toBeLessThan(0.15);
    expect(problems()).toEqual([]);
  });
}

test('LSPB shows the valid cruise-speed range and refuses a speed outside it', async ({ page }) => {
  await openApp(page);
  await choose(page, 'LSPB', 'Joint', '2');
  await setPose(page, 12, 10, 90);
  await page.locator('#traj-plan').click();
  // theta3 moves the farthest, 97.3 deg in 2 s: V in [48.7, 97.3] deg/s.
  await expect(page.locator('#traj-v-range')).toHaveText(/allowed 48\.7 to 97\.3 deg\/s for this move/);
  await page.locator('#traj-v').fill('120');
  await expect(page.locator('#traj-msg')).toHaveText(
    /V = 120 °\/s is out of range for this move: allowed 48\.7 to 97\.3 °\/s \(θ3 moves 97\.3° in 2 s\)/,
  );
  expect((await state(page)).plan).toBeNull();
  await page.locator('#traj-v').fill('97.3');
  await expect(page.locator('#traj-msg')).toHaveText('');
  expect((await state(page)).plan).not.toBeNull();
  // As fast as the servos allow: shorter than 2 s, within the MG995's 353 deg/s.
  await page.getByRole('radio', { name: 'As fast as the servos allow' }).check();
  const s = await state(page);
  expect(s.plan!.duration).toBeLessThan(2);
  await expect(page.locator('#traj-v')).toBeDisabled();
});

test('a Cartesian line takes its LSPB cruise speed in cm/s along the line, with the range shown', async ({
  page,
}) => {
  await openApp(page);
  await choose(page, 'LSPB', 'Joint', '2');
  // Away from home first: a line from home starts at full stretch, where the servos need a slow
  // start (e2e/speed.spec.ts).
  await setPose(page, 16, 10, 45);
  await page.locator('#pose-go').click();
  await waitIdle(page);
  await page.locator('#traj-v').fill('60');
  // A speed typed in deg/s is not one in cm/s: switching the space clears it.
  await page.getByRole('radio', { name: 'Cartesian line', exact: true }).check();
  await expect(page.locator('#traj-v')).toHaveValue('');
  await expect(page.locator('#traj-v')).toBeEnabled();
  await setPose(page, 10, 10, 45);
  await page.locator('#traj-plan').click();
  // From (16, 10): L = 6 cm in 2 s, V in [3, 6] cm/s.
  await expect(page.locator('#traj-v-range')).toHaveText(
    /allowed 3\.0 to 6\.0 cm\/s for this move \(used: 4\.5\)/,
  );
  await page.locator('#traj-v').fill('20');
  await expect(page.locator('#traj-msg')).toHaveText(
    /V = 20 cm\/s is out of range for this line: allowed 3 to 6 cm\/s/,
  );
  expect((await state(page)).plan).toBeNull();
  await page.locator('#traj-v').fill('4');
  await expect(page.locator('#traj-msg')).toHaveText('');
  await expect(page.locator('#traj-v-range')).toHaveText(/\(used: 4\.0\)/);
  expect((await state(page)).plan).not.toBeNull();
});

test('pause, resume, scrub and playback speed', async ({ page }) => {
  await installClock(page);
  await openApp(page);
  await choose(page, 'Quintic', 'Joint', '2');
  await setPose(page, 12, 10, 90);
  await page.locator('#traj-plan').click();
  await page.locator('#traj-speed').selectOption('0.5'); // 4 s of page time
  await freezeTime(page);
  await page.locator('#traj-play').click();
  await runTime(page, 1000);
  await expect(page.locator('#traj-play')).toHaveText('Pause');
  await page.locator('#traj-play').click(); // Pause
  await runTime(page, 50); // the link's hold is applied at the next frame
  let s = await state(page);
  expect(s.playback.state).toBe('paused');
  expect(s.link).toBe('hold');
  // 1 s of page time at half speed is 0.5 s into the plan.
  expect(s.playback.t).toBeCloseTo(0.5, 6);
  await expect(page.locator('#traj-play')).toHaveText('Resume');
  await runTime(page, 400);
  const held = (await state(page)).qDeg;
  await runTime(page, 600);
  (await state(page)).qDeg.forEach((v, j) => expect(Math.abs(v - held[j]!)).toBeLessThan(0.01));
  expect((await state(page)).playback.t).toBeCloseTo(0.5, 6);
  await page.locator('#traj-play').click(); // Resume
  await expect(page.locator('#traj-play')).toHaveText('Pause');
  s = await runUntilIdle(page);
  await page.clock.resume();
  expect(s.playback.t).toBe(2);
  s.qDeg.forEach((v, j) => expect(Math.abs(v - s.plan!.toDeg![j]!)).toBeLessThan(0.05));
  // Scrub: shows the plan at that time (time read-out), moves nothing.
  await page.locator('#traj-scrub').fill('1');
  await expect(page.locator('#traj-time')).toHaveText('1.00 / 2.00 s');
  expect((await state(page)).qDeg).toEqual(s.qDeg);
});

test('via points: add, edit, reorder, remove, run', async ({ page }) => {
  await installClock(page);
  await openApp(page);
  await page.locator('#panel-vias > summary').click();
  await choose(page, 'Quintic', 'Joint', '2');
  for (const [x, y, phi] of [
    [16, 10, 45],
    [10, 10, 45],
    [12, 10, 90],
  ] as const) {
    await setPose(page, x, y, phi);
    await page.locator('#vias-add').click();
  }
  const rows = page.locator('#vias-list li');
  await expect(rows).toHaveCount(3);
  // Move the last up, edit it, remove the second.
  await page.getByRole('button', { name: 'Move via 3 up' }).click();
  await expect(page.getByRole('textbox', { name: 'via 2 x (cm)' })).toHaveValue('12.00');
  await page.getByRole('textbox', { name: 'via 2 y (cm)' }).fill('11');
  await page.getByRole('textbox', { name: 'via 2 y (cm)' }).press('Tab');
  expect((await state(page)).qDeg).toEqual([0, 0, 0]);
  await page.getByRole('button', { name: 'Remove via 1' }).click();
  await expect(rows).toHaveCount(2);
  const s = await playToEnd(page, '#vias-run');
  expect(s.plan!.space).toBe('via');
  await expect(page.locator('#pen-readout')).toHaveText('Pen: x = 10.00 cm, y = 10.00 cm, φ = 45.0°');
  // The path went near the first via point (12, 11).
  expect(Math.min(...s.trace.map((p) => Math.hypot(p.x - 12, p.y - 11)))).toBeLessThan(1.5);
  // An unreachable via point is refused by name.
  await page.getByRole('textbox', { name: 'via 1 x (cm)' }).fill('40');
  await page.getByRole('textbox', { name: 'via 1 x (cm)' }).press('Tab');
  await page.locator('#vias-plan').click();
  await expect(page.locator('#vias-msg')).toHaveText(/via point 1 \(40, 11 cm, 90 deg\): beyond reach/);
});

test('a 300 s Move-panel move is planned in the move worker and handed over in columns', async ({ page }) => {
  await openApp(page);
  await page.getByRole('radio', { name: 'Duration', exact: true }).check();
  await page.locator('#traj-duration').fill('300');
  // The plots show the whole plan (15,001 samples at 20 ms) ...
  await expect(page.locator('#plots .plot').first()).toHaveAttribute('data-samples', '15001');
  const s = await state(page);
  expect(s.plan).toMatchObject({ duration: 300, samples: 15_001, columns: true });
  // ... which came from the Move panel's worker, its own chunk (not the page's first load).
  const workers = await page.evaluate(() =>
    performance
      .getEntriesByType('resource')
      .map((e) => new URL(e.name).pathname)
      .filter((p) => /worker/.test(p)),
  );
  expect(workers.some((p) => /\/move\.worker-[\w-]+\.js$/.test(p))).toBe(true);
  // Go plays it: the first setpoints are streamed and the playback runs along the plan.
  await page.locator('#pose-go').click();
  await expect.poll(async () => (await state(page)).playback.state).toBe('playing');
  await page.locator('#link-estop').click();
});
