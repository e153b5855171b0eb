/**
 * window.arm3r on the Virtual Arduino's link: the real Arm3R firmware in avr8js, its feedback
 * potentiometers read by a 10-bit ADC (270° over 1024 counts: 0.26° a count), on the simulation's
 * clock (test-support/virtual-arduino/fault-harness.ts). The measured joints differ from the
 * commanded ones by up to a count. "Holds still" must hold the commanded joints: each call plans
 * from where the call before told the arm to be, not from the potentiometers, or every wait() and
 * pen() moves the command by the reading's error and a lesson of them creeps.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { buildFirmware } from '../../tools/firmware-image';
import { harness, type Harness } from '../../test-support/virtual-arduino/fault-harness';
import { expectServosHold } from '../../test-support/virtual-arduino/fault-helpers';
import { App } from '../state/app';
import { createArm3r } from './arm3r';
import type { Arm3r } from '../public/arm3r-api';

let hex = '';
beforeAll(() => {
  hex = buildFirmware();
}, 180_000);

interface Env {
  readonly h: Harness;
  readonly app: App;
  readonly api: Arm3r;
}

async function setup(): Promise<Env> {
  const h = harness(hex);
  const app = new App({
    connections: [{ id: 'virtual-arduino', label: 'Virtual Arduino', create: () => h.link }],
  });
  const api = createArm3r(app);
  const env = { h, app, api };
  await settle(env, api.connect('virtual-arduino'));
  return env;
}

/** Runs the board (20 ms at a time, with the page's frame work) until `p` settles. */
async function settle<T>({ h, app }: Env, p: Promise<T>, maxMs = 30_000): Promise<T> {
  let done = false;
  const q = p.finally(() => (done = true));
  q.catch(() => undefined);
  for (let t = 0; t < maxMs && !done; t += 20) {
    await h.run(20, () => done);
    app.tick();
  }
  if (!done) throw new Error(`not settled within ${maxMs} ms of board time`);
  return q;
}

describe('window.arm3r on the Virtual Arduino', { timeout: 180_000 }, () => {
  it('wait() and pen() hold the commanded joints: no creep from the potentiometer readings', async () => {
    const env = await setup();
    const { api } = env;
    // The paper's goal: joints that are not whole ADC counts, so the pots read them off by a bit.
    const there = await settle(env, api.moveTo({ x: 12, y: 10, phi: 90 }, { duration: 1 }));
    const held = there.commanded!;
    // The reading is off the command (else this test would prove nothing).
    expect(Math.max(...there.joints.map((v, j) => Math.abs(v - held[j]!)))).toBeGreaterThan(0.01);
    const seen: (readonly number[])[] = [];
    for (let i = 0; i < 4; i++) {
      seen.push((await settle(env, api.wait(0.2))).commanded!);
      seen.push((await settle(env, api.pen(i % 2 === 0 ? 'down' : 'up'))).commanded!);
    }
    seen.push((await settle(env, api.wait(0.2))).commanded!);
    // The wire's unit is 0.01°: the command stays where the move left it, to the wire's rounding.
    for (const c of seen) c.forEach((v, j) => expect(Math.abs(v - held[j]!)).toBeLessThanOrEqual(0.011));
    // plan() starts where the run does: from the command.
    const p = await settle(env, api.plan({ kind: 'wait', seconds: 1 }));
    expect(p.ok && p.endJoints.map((v, j) => Math.abs(v - held[j]!) <= 0.011)).toEqual([true, true, true]);
  });

  it('disconnect() mid-move stops the arm where it is before the port closes: the board runs no queued setpoint on', async () => {
    const env = await setup();
    const { api, h } = env;
    const moving = api.moveJoints([120, -40, 60], { duration: 4 });
    let closing: Promise<unknown> | null = null;
    const off = api.on('progress', (j) => {
      if (j.fraction > 0.3 && !closing) {
        off();
        closing = api.disconnect();
      }
    });
    const why = await settle(env, moving).then(
      () => 'it finished',
      (e: Error) => e.message,
    );
    expect(why).toBe('The joint move was aborted: the link was closed.');
    await settle(env, closing!);
    expect(api.state.connection.state).toBe('disconnected');
    // From the moment disconnect() has resolved, every servo pulse is the same: the setpoints
    // that were queued on the board were cancelled, not left to run until its watchdog.
    await expectServosHold(h, 600);
  });
});
