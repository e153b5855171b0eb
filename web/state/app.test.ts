import { describe, expect, it } from 'vitest';
import { PAPER, PAPER_PEN_HOLDER, deg } from '../../src/arm';
import { SimulatedArm } from '../../src/connection/simulated';
import { App } from './app';

const R2D = 180 / Math.PI;

async function connectedApp() {
  const app = new App();
  await app.connect('simulated');
  app.setSettings({ duration: 'auto' }); // the shortest plan the servos can follow
  return app;
}

describe('App (page state and actions, simulated arm)', () => {
  it('starts on the paper arm at home, targeting the paper goal, with its IK solved', async () => {
    const app = await connectedApp();
    const s = app.state;
    expect(s.arm).toBe(PAPER);
    expect(s.link.state).toBe('idle');
    expect(s.q).toEqual([0, 0, 0]);
    expect(s.targetCheck.ok).toBe(true);
    if (s.targetCheck.ok)
      expect(s.targetCheck.q.map((v) => +(v * R2D).toFixed(1))).toEqual([77.5, -84.8, 97.3]);
    await app.disconnect();
  });

  it('go: plans, plays on the connection and arrives; the trace records the pen path', async () => {
    const app = await connectedApp();
    const r = await app.go();
    expect(r.ok).toBe(true);
    // The run resolves when the arm has settled.
    const s = app.state;
    expect(s.playback).toMatchObject({ state: 'idle', t: r.ok ? r.move.duration : NaN });
    if (!s.targetCheck.ok) throw new Error('unreachable');
    const q = s.targetCheck.q;
    s.q.forEach((v, j) => expect(v).toBeCloseTo(q[j]!, 3));
    expect(s.trace.length).toBeGreaterThan(5);
    await app.disconnect();
  });

  it('an unreachable target: the reason is kept, go plans nothing and nothing moves', async () => {
    const app = await connectedApp();
    const check = app.setTarget({ x: 30, y: 0, phi: 0 });
    expect(check.ok).toBe(false);
    if (!check.ok) expect(check.message).toMatch(/beyond reach/);
    const r = await app.go();
    expect(r.ok).toBe(false);
    expect(app.state.plan).toBeNull();
    expect(app.state.planMessage).toMatch(/beyond reach/);
    expect(app.connection!.status().commanded).toEqual([0, 0, 0]);
    await app.disconnect();
  });

  it('setTarget previews a plan from the current pose; scrub moves the playback time only', async () => {
    const app = await connectedApp();
    app.setTarget({ x: 16, y: 10, phi: deg(45) });
    await app.planned(); // planned in the worker (here, where there is none, on the main thread)
    expect(app.state.plan).not.toBeNull();
    app.scrub(0.1);
    expect(app.state.playback.t).toBeCloseTo(0.1, 12);
    expect(app.planPose()).not.toEqual([0, 0, 0]);
    expect(app.connection!.status().commanded).toEqual([0, 0, 0]);
    await app.disconnect();
  });

  it('a changed arm model drops the plan and re-checks the target', async () => {
    const app = await connectedApp();
    app.setArm(PAPER_PEN_HOLDER);
    expect(app.state.plan).toBeNull();
    expect(app.state.arm).toBe(PAPER_PEN_HOLDER);
    expect(app.state.targetCheck.ok).toBe(true);
    if (app.state.targetCheck.ok) expect(+(app.state.targetCheck.q[1] * R2D).toFixed(1)).toBe(-107.6);
    await app.disconnect();
  });

  it('e-stop latches: moves are refused (shown as an error) until cleared', async () => {
    const app = await connectedApp();
    app.stop();
    const refused = await app.moveJoints([deg(10), 0, 0]);
    app.tick();
    const clearFirst = 'E-STOP is on: press “Clear e-stop” at the top of the page first, then try again.';
    expect(refused).toMatchObject({ ok: false, message: clearFirst });
    expect(app.state.errors).toContain(clearFirst);
    // Go says the same, not "The move did not finish".
    const go = await app.go();
    expect(go).toMatchObject({ ok: false, message: clearFirst });
    expect(app.state.errors.some((e) => /did not finish/.test(e))).toBe(false);
    expect(app.state.link.state).toBe('stopped');
    await app.clearFault();
    await app.moveJoints([deg(10), 0, 0]);
    expect(app.connection!.status().commanded![0]).toBeCloseTo(deg(10), 12);
    await app.disconnect();
  });

  it('disconnect: a status the link reported just before is not applied at the next frame', async () => {
    const app = await connectedApp();
    // The link reports (pen down); the page applies reports once per frame, and the user
    // disconnects before the next one.
    await app.connection!.setPen('down');
    await app.disconnect();
    app.tick();
    expect(app.state.link.state).toBe('disconnected');
    expect(app.connection).toBeNull();
  });

  it('disconnect while the link opens: the page stays disconnected when the open completes', async () => {
    let letOpen = () => {};
    const gate = new Promise<void>((r) => (letOpen = r));
    const app = new App({
      connections: [
        {
          id: 'slow',
          label: 'A board that takes its time to start',
          create: ({ arm }) => {
            const c = new SimulatedArm({ arm });
            const open = c.open.bind(c);
            c.open = async () => {
              await gate;
              await open();
            };
            return c;
          },
        },
      ],
    });
    const connecting = app.connect('slow');
    await app.disconnect();
    letOpen();
    await connecting;
    app.tick();
    expect(app.state.link.state).toBe('disconnected');
    expect(app.connection).toBeNull();
    expect(app.state.errors).toEqual([]);
  });
});
