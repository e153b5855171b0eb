/**
 * An example lesson test: it drives Arm3R only through its scripting API, `window.arm3r`
 * (docs/api.md), on the Virtual Arduino (our real firmware, simulated in the browser). Copy this
 * file and change the moves to test your own lesson; see examples/README.md.
 *
 * Units are the page's: cm and degrees. Every call resolves when the arm has done it, so the test
 * never waits for a time: it checks where the arm ended, and what the page says when it refuses.
 */
import { readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import type { Joints, Program } from '../web/public/arm3r-api';

/** The paper's goal, (12 cm, 10 cm, 90°), and the joints it needs on this arm's elbow. */
const GOAL = { x: 12, y: 10, phi: 90 };
const GOAL_JOINTS: Joints = [77.46, -84.78, 97.32];

/**
 * The program of this lesson: a 4 cm square, ending at the paper's goal. The Program panel (Import)
 * and the command line (`npx arm3r run examples/square.program.json --virtual`) run the same file.
 */
const SQUARE: Program = JSON.parse(readFileSync(new URL('./square.program.json', import.meta.url), 'utf8'));

/** What the board is told, to its 0.01° steps. */
const COMMANDED_TOL = 0.02;
/** Where it is, as its potentiometers read it. */
const MEASURED_TOL = 3;

/** Joint angles agree to `tol` degrees. */
function expectJoints(actual: Joints | null, expected: Joints, tol: number): void {
  expect(actual, 'the arm reports its joints').not.toBeNull();
  actual!.forEach((v, j) => expect(Math.abs(v - expected[j]!), `θ${j + 1} = ${v}°`).toBeLessThanOrEqual(tol));
}

test('a lesson on the Virtual Arduino: move, line, pen, write 42, a program, a refused move, E-STOP', async ({
  page,
}, testInfo) => {
  // A backstop, not a speed check: the firmware is simulated in real time, and on a busy machine
  // it runs several times slower, and so does the lesson.
  test.setTimeout(600_000);
  await page.goto('/');

  await test.step('connect the Virtual Arduino', async () => {
    expect(await page.evaluate(() => window.arm3r.version)).toMatch(/^1\./);
    const s = await page.evaluate(() => window.arm3r.connect('virtual-arduino'));
    expect(s.connection).toMatchObject({ kind: 'virtual-arduino', state: 'idle' });
    expect(s.estop).toBe(false);
  });

  await test.step('home, then the paper’s goal', async () => {
    const home = await page.evaluate(() => window.arm3r.home());
    expectJoints(home.commanded, [0, 0, 0], COMMANDED_TOL);
    const s = await page.evaluate(
      (goal) => window.arm3r.moveTo(goal, { profile: 'quintic', duration: 2 }),
      GOAL,
    );
    expectJoints(s.commanded, GOAL_JOINTS, COMMANDED_TOL);
    expectJoints(s.joints, GOAL_JOINTS, MEASURED_TOL);
    expect(s.pose.x).toBeCloseTo(12, 0);
    expect(s.job).toMatchObject({ label: 'Move to (12, 10, 90°)', phase: 'done', fraction: 1 });
  });

  await test.step('a straight line with the pen down, then the pen up', async () => {
    expect((await page.evaluate(() => window.arm3r.pen('down'))).pen).toBe('down');
    const to = { x: 12, y: 13, phi: 90 };
    // plan() says where the line will end, and moves nothing.
    const planned = await page.evaluate((p) => window.arm3r.plan({ kind: 'line', pose: p }), to);
    expect(planned.ok).toBe(true);
    const s = await page.evaluate((p) => window.arm3r.line(p, { profile: 'lspb', duration: 2 }), to);
    expect(s.pen).toBe('down');
    if (planned.ok) expectJoints(s.commanded, planned.endJoints, COMMANDED_TOL);
    expect((await page.evaluate(() => window.arm3r.pen('up'))).pen).toBe('up');
  });

  await test.step('write “42”', async () => {
    const s = await page.evaluate(() => window.arm3r.write('42', { x: 0, y: 17, height: 2 }));
    expect(s.job).toMatchObject({ label: 'Write “42”', phase: 'done' });
    expect(s.pen).toBe('up');
  });

  await test.step('the square program: checked as a whole, then run; it ends at the goal', async () => {
    const plan = await page.evaluate((p) => window.arm3r.plan(p), SQUARE);
    expect(plan.ok).toBe(true);
    if (!plan.ok) return;
    expectJoints(plan.endJoints, GOAL_JOINTS, 0.01);
    const s = await page.evaluate((p) => window.arm3r.runProgram(p), SQUARE);
    expectJoints(s.commanded, plan.endJoints, COMMANDED_TOL);
    expectJoints(s.joints, plan.endJoints, MEASURED_TOL);
    expect(s.pen).toBe('up');
    // The state, read again, says the same.
    const again = await page.evaluate(() => window.arm3r.state);
    expect(again.commanded).toEqual(s.commanded);
    expect(again.connection.state).toBe('idle');
    // Where the program ended, for comparing with the Program panel and `arm3r run`.
    const cdeg = (q: Joints) => q.map((v) => Math.round(v * 100) / 100);
    const ended = {
      program: 'examples/square.program.json',
      commanded: cdeg(s.commanded!),
      measured: cdeg(s.joints),
    };
    console.log(`square.program.json ended at ${JSON.stringify(ended)}`);
    await testInfo.attach('square-program-end.json', {
      body: JSON.stringify(ended, null, 2),
      contentType: 'application/json',
    });
  });

  await test.step('a move out of reach is refused with the page’s words, and nothing moves', async () => {
    const before = (await page.evaluate(() => window.arm3r.state)).commanded!;
    const far = { x: 30, y: 0, phi: 0 };
    const planned = await page.evaluate((p) => window.arm3r.plan({ kind: 'move', pose: p }), far);
    expect(planned.ok).toBe(false);
    // A call that is refused rejects: catch it in the page to read its message.
    const why = await page.evaluate(
      (p) =>
        window.arm3r.moveTo(p).then(
          () => 'it moved',
          (e: Error) => e.message,
        ),
      far,
    );
    expect(why).toMatch(/^beyond reach: /);
    if (!planned.ok) expect(why).toBe(planned.message);
    expectJoints((await page.evaluate(() => window.arm3r.state)).commanded, before, COMMANDED_TOL);
    // A mistyped argument is named, with what is allowed.
    const typo = await page.evaluate(() =>
      window.arm3r.moveTo({ x: 12, y: 10, phi: 90 }, { duration: -1 }).then(
        () => 'it moved',
        (e: Error) => e.message,
      ),
    );
    expect(typo).toBe('moveTo: duration must be a number of s (or "auto") from 0.005 to 300, got -1');
  });

  await test.step('E-STOP stops a move; nothing moves until it is cleared', async () => {
    const why = await page.evaluate(async () => {
      const arm3r = window.arm3r;
      const move = arm3r.moveTo({ x: 16, y: 10, phi: 45 }, { duration: 20 }).then(
        () => 'it finished',
        (e: Error) => e.message,
      );
      // Once the board has executed a setpoint of the move, press E-STOP. (The move is long, 20 s,
      // so it is still under way however slowly the machine runs: E-STOP ends it anyway.)
      await new Promise<void>((resolve) => {
        const off = arm3r.on('progress', (job) => {
          if (job.done > 0) {
            off();
            resolve();
          }
        });
      });
      await arm3r.estop();
      return move;
    });
    expect(why).toMatch(/^E-STOP/);
    expect((await page.evaluate(() => window.arm3r.state)).estop).toBe(true);
    const refused = await page.evaluate(() =>
      window.arm3r.home().then(
        () => 'it moved',
        (e: Error) => e.message,
      ),
    );
    expect(refused).toMatch(/^E-STOP is on/);
    const cleared = await page.evaluate(() => window.arm3r.clear());
    expect(cleared.estop).toBe(false);
    const home = await page.evaluate(() => window.arm3r.home());
    expectJoints(home.commanded, [0, 0, 0], COMMANDED_TOL);
  });
});
