/**
 * Jobs through the App, on the simulated arm with a manual clock (no wall time): a writing job's
 * progress, hold, resume and abort; the ink recorded once, from the executed setpoints; one job
 * at a time.
 */
import { describe, expect, it } from 'vitest';
import { PAPER } from '../../src/arm';
import { SimulatedArm } from '../../src/connection/simulated';
import { manualClock, type ManualClock } from '../../test-support/clock';
import { distToPolyline } from '../../src/writing';
import { buildWriting, writingJob } from '../../src/writing/job';
import { App } from './app';

const flushAsync = () => new Promise<void>((r) => setTimeout(r, 0));

async function appWithClock(): Promise<{ app: App; clock: ManualClock }> {
  const clock = manualClock();
  const app = new App({
    connections: [
      { id: 'sim', label: 'Simulated arm', create: ({ arm }) => new SimulatedArm({ arm, clock }) },
    ],
  });
  await app.connect('sim');
  return { app, clock };
}

/** Advance the simulation in 10 ms steps (as its timer runs), letting promises settle. */
async function advance(app: App, clock: ManualClock, ms: number): Promise<void> {
  for (let t = 0; t < ms; t += 10) {
    clock.advance(10);
    if (t % 100 === 0) await flushAsync();
  }
  await flushAsync();
  app.tick();
}

function writing42(app: App) {
  const b = buildWriting(PAPER, {
    source: { kind: 'text', text: '42' },
    area: { x: 0, y: 17, angle: 0, letterHeight: 2 },
    phi: 'auto',
    corners: 'blend',
    start: app.state.q,
  });
  if (!b.ok) throw new Error(b.message);
  return b;
}

describe('a writing job through the App', () => {
  it('runs to the end: progress, then done; the ink is every executed pen-down setpoint, on the strokes', async () => {
    const { app, clock } = await appWithClock();
    const b = writing42(app);
    const done = app.run(writingJob(b.plan, 'Writing “42”'));
    await advance(app, clock, 1000);
    expect(app.state.job).toMatchObject({ kind: 'writing', label: 'Writing “42”', phase: 'running' });
    expect(app.state.job!.done).toBeGreaterThan(0);
    await advance(app, clock, b.plan.durationS * 1000 + 2000);
    const r = await done;
    expect(r.ok).toBe(true);
    expect(app.state.job).toMatchObject({ phase: 'done', done: b.plan.plan.setpoints.length });
    const ink = app.state.ink.commanded;
    expect(ink).toHaveLength(b.strokes.length);
    const downs = b.plan.plan.setpoints.filter((s) => s.pen === 'down').length;
    // Every pen-down setpoint is a point (minus repeats: the pen drops and settles in place).
    expect(ink.flat().length).toBeGreaterThan(downs * 0.8);
    let worst = 0;
    for (const p of ink.flat())
      worst = Math.max(worst, Math.min(...b.strokes.map((s) => distToPolyline(p.x, p.y, s.points))));
    expect(worst).toBeLessThanOrEqual(0.02);
    expect(app.state.ink.measured.length).toBeGreaterThan(0);
    expect(app.state.errors).toEqual([]);
  });

  it('hold stops the progress and the arm, resume goes on, abort ends it with the pen lifted', async () => {
    const { app, clock } = await appWithClock();
    const b = writing42(app);
    const done = app.run(writingJob(b.plan, 'Writing “42”'));
    await advance(app, clock, 2500);
    app.hold();
    expect(app.state.job!.phase).toBe('held');
    await advance(app, clock, 100);
    const held = app.state.job!.done;
    const inkHeld = app.state.ink.commanded.flat().length;
    expect(app.state.link.state).toBe('hold');
    await advance(app, clock, 1000);
    expect(app.state.job!.done).toBe(held);
    expect(app.state.ink.commanded.flat().length).toBe(inkHeld);
    app.resume();
    expect(app.state.job!.phase).toBe('running');
    await advance(app, clock, 500);
    expect(app.state.job!.done).toBeGreaterThan(held);
    const aborting = app.abort();
    expect(app.state.job!.phase).toBe('aborting');
    await advance(app, clock, 500);
    await aborting;
    const r = await done;
    expect(r).toMatchObject({ ok: false, message: 'The writing was aborted.' });
    expect(app.state.job!.phase).toBe('aborted');
    expect(app.state.job!.done).toBeLessThan(b.plan.plan.setpoints.length);
    expect(app.state.link.pen).toBe('up');
    const ink = app.state.ink.commanded.flat().length;
    const q = app.state.q;
    await advance(app, clock, 1000);
    expect(app.state.ink.commanded.flat().length).toBe(ink);
    app.state.q.forEach((v, j) => expect(v).toBeCloseTo(q[j]!, 4));
    expect(app.state.errors).toEqual([]); // an abort is not an error
  });

  it('one job at a time: a new one ends the running one (replaced), E-STOP ends it as stopped', async () => {
    const { app, clock } = await appWithClock();
    const b = writing42(app);
    const first = app.run(writingJob(b.plan, 'Writing “42”'));
    await advance(app, clock, 1000);
    const second = app.run(writingJob(b.plan, 'Writing “42” again'));
    await advance(app, clock, 300);
    expect(await first).toMatchObject({
      ok: false,
      message: 'The writing was aborted: replaced by a new move.',
    });
    expect(app.state.job).toMatchObject({ label: 'Writing “42” again', phase: 'running' });
    app.stop();
    expect(app.state.job!.phase).toBe('stopped');
    await advance(app, clock, 100);
    expect(await second).toMatchObject({
      ok: false,
      message: 'E-STOP: the arm holds still until the e-stop is cleared.',
    });
    // Starting during the E-STOP says to clear it first.
    const third = await app.run(writingJob(b.plan, 'Writing “42”'));
    expect(third).toMatchObject({
      ok: false,
      message: 'E-STOP is on: press “Clear e-stop” at the top of the page first, then try again.',
    });
  });
});
