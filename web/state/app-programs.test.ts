/**
 * The program sequencer through the App, on the simulated arm with a manual clock (no wall time):
 * a program runs its steps in order and ends where the last one goes; a program with an impossible
 * step is refused before anything moves; a loop repeats until stopped; stepping runs one step at
 * a time and re-plans the rest when the arm was moved in between.
 */
import { describe, expect, it } from 'vitest';
import { deg, type JointVector } from '../../src/arm';
import { forward } from '../../src/kinematics';
import { SimulatedArm } from '../../src/connection/simulated';
import { manualClock, type ManualClock } from '../../test-support/clock';
import type { Program, Step } from '../../src/program';
import { App } from './app';
import type { ProgramRunner } from '../../src/app/program-runner';
import type { ColumnMove } from '../../src/app/move-columns';

const flushAsync = () => new Promise<void>((r) => setTimeout(r, 0));

async function setup(): Promise<{ app: App; clock: ManualClock; runner: ProgramRunner<ColumnMove> }> {
  const clock = manualClock();
  const app = new App({
    connections: [
      { id: 'sim', label: 'Simulated arm', create: ({ arm }) => new SimulatedArm({ arm, clock }) },
    ],
  });
  await app.connect('sim');
  return { app, clock, runner: await app.programs() };
}

/** Advance simulated time in 10 ms steps until `p` settles (at most `maxS` simulated seconds). */
async function settle<T>(app: App, clock: ManualClock, p: Promise<T>, maxS = 60): Promise<T> {
  let done = false;
  void p.finally(() => (done = true));
  for (let t = 0; !done && t < maxS * 1000; t += 10) {
    clock.advance(10);
    if (t % 50 === 0) {
      await flushAsync();
      app.tick();
    }
  }
  await flushAsync();
  app.tick();
  if (!done) throw new Error(`did not settle within ${maxS} s of simulated time`);
  return p;
}

/** Advance simulated time until `cond` holds. */
async function until(app: App, clock: ManualClock, cond: () => boolean, maxS = 60): Promise<void> {
  for (let t = 0; !cond() && t < maxS * 1000; t += 10) {
    clock.advance(10);
    if (t % 50 === 0) {
      await flushAsync();
      app.tick();
    }
  }
  if (!cond()) throw new Error(`condition not met within ${maxS} s of simulated time`);
}

const program = (steps: Step[]): Program => ({ arm3r: 'program', version: 1, name: 'test', steps });
const move = (x: number, y: number, phi: number): Step => ({ kind: 'move', pose: { x, y, phi } });
const THREE = program([move(12, 10, 90), move(0, 17, 90), move(-8, 12, 120)]);

const near = (q: JointVector, r: JointVector, tol = 1e-3) => q.every((v, j) => Math.abs(v - r[j]!) < tol);

describe('ProgramRunner', () => {
  it('runs every step in order and ends where the last goes, with progress up to the planned total', async () => {
    const { app, clock, runner } = await setup();
    const seen: number[] = [];
    const doneS: number[] = [];
    runner.store.subscribe((s, prev) => {
      if (s.current !== null && s.current !== prev.current) seen.push(s.current);
      doneS.push(s.doneS);
    });
    const r = await settle(app, clock, runner.run(THREE));
    expect(r).toEqual({ ok: true, passes: 1 });
    expect(seen).toEqual([0, 1, 2]);
    const p = forward(app.state.arm, app.state.q);
    expect(p.x).toBeCloseTo(-8, 2);
    expect(p.y).toBeCloseTo(12, 2);
    expect(p.phi).toBeCloseTo(deg(120), 3);
    const s = runner.state;
    expect(s).toMatchObject({ running: false, mode: 'run', passes: 1, refused: null, message: null });
    expect(s.doneS).toBeCloseTo(s.totalS, 9);
    for (let i = 1; i < doneS.length; i++) if (doneS[i]! < doneS[i - 1]!) expect(doneS[i]).toBe(0); // only a new run starts over
  });

  it('refuses a program with an impossible step before anything moves, naming the step', async () => {
    const { app, clock, runner } = await setup();
    const q0 = app.state.q;
    const bad = program([move(12, 10, 90), move(40, 0, 0), move(0, 17, 90)]);
    const r = await settle(app, clock, runner.run(bad));
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.step).toBe(2);
    expect(r.message).toMatch(/^step 2 \(Move to \(40, 0, 0°\)\): /);
    expect(r.message).toBe(`step 2 (Move to (40, 0, 0°)): ${r.reason}`);
    expect(runner.state.refused).toEqual({ step: 2, message: r.message });
    expect(app.state.job).toBeNull();
    expect(app.state.q).toEqual(q0);
  });

  it('loops until stopped; stop ends the run with the arm at rest', async () => {
    const { app, clock, runner } = await setup();
    const looping = runner.run(THREE, { loop: true });
    await until(app, clock, () => runner.state.passes >= 2 && runner.state.current === 1);
    expect(runner.state).toMatchObject({ running: true, mode: 'loop' });
    const stopped = runner.stop();
    const r = await settle(app, clock, looping);
    await settle(app, clock, stopped);
    expect(r).toMatchObject({ ok: false, step: 2, message: 'the program was stopped' });
    expect(runner.state).toMatchObject({ running: false, passes: 2, message: 'Stopped.' });
    expect(app.state.job?.phase).toBe('aborted');
  });

  it('steps one at a time; after the arm is moved, the rest is planned from where it is', async () => {
    const { app, clock, runner } = await setup();
    let r = await settle(app, clock, runner.step(THREE));
    expect(r.ok).toBe(true);
    expect(runner.state).toMatchObject({ mode: 'step', next: 1, current: 0 });
    // Someone drags the arm elsewhere between steps.
    const elsewhere: JointVector = [deg(60), deg(-60), deg(60)];
    await settle(app, clock, app.moveJoints(elsewhere));
    expect(near(app.state.q, elsewhere)).toBe(true);
    const started: JointVector[] = [];
    app.store.subscribe((s, prev) => {
      if (s.plan !== prev.plan && s.plan) started.push(s.plan.from);
    });
    r = await settle(app, clock, runner.step(THREE));
    expect(r.ok).toBe(true);
    expect(started).toHaveLength(1);
    expect(near(started[0]!, elsewhere)).toBe(true);
    const p = forward(app.state.arm, app.state.q);
    expect([p.x, p.y]).toEqual([expect.closeTo(0, 2), expect.closeTo(17, 2)]);
    r = await settle(app, clock, runner.step(THREE));
    expect(r).toEqual({ ok: true, passes: 1 });
    expect(runner.state.next).toBe(3);
    // After the last step, the next step starts the program again.
    r = await settle(app, clock, runner.step(THREE));
    expect(r.ok).toBe(true);
    expect(runner.state).toMatchObject({ next: 1, current: 0 });
  });

  it('a second run replaces the one running, as a new job replaces the one running', async () => {
    const { app, clock, runner } = await setup();
    const first = runner.run(THREE);
    await until(app, clock, () => runner.state.current === 1);
    const second = runner.run(THREE);
    expect(await settle(app, clock, first)).toMatchObject({
      ok: false,
      step: 2,
      end: 'failed',
      message: 'step 2 (Move to (0, 17, 90°)): The move was aborted: replaced by a new move.',
    });
    expect(await settle(app, clock, second)).toEqual({ ok: true, passes: 1 });
    expect(runner.state).toMatchObject({ running: false, passes: 1, current: 2, program: THREE });
  });
});
