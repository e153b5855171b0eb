/**
 * window.arm3r on an App with the simulated arm on a manual clock (no wall time), for the API's
 * unit tests: `setup` makes the App and its API, `settle` runs the simulation until a call settles,
 * `rejection` gives the words a call rejects with.
 */
import { SimulatedArm } from '../../src/connection/simulated';
import { manualClock, type ManualClock } from '../clock';
import { App } from '../../web/state/app';
import { createArm3r } from '../../web/api/arm3r';
import type { Arm3r } from '../../web/public/arm3r-api';

export const flushAsync = () => new Promise<void>((r) => setTimeout(r, 0));

export interface Env {
  app: App;
  api: Arm3r;
  clock: ManualClock;
}

export async function setup(): Promise<Env> {
  const clock = manualClock();
  const app = new App({
    connections: [
      { id: 'simulated', label: 'Simulated arm', create: ({ arm }) => new SimulatedArm({ arm, clock }) },
    ],
  });
  await app.connect('simulated');
  return { app, api: createArm3r(app), clock };
}

/**
 * Runs the simulation (10 ms steps) until the promise settles, at most `maxMs` of simulated time,
 * with the page's frame work (app.tick) every 20 ms.
 */
export async function settle<T>({ app, clock }: Env, p: Promise<T>, maxMs = 120_000): Promise<T> {
  let settled = false;
  p.then(
    () => (settled = true),
    () => (settled = true),
  );
  for (let t = 0; t < maxMs && !settled; t += 10) {
    clock.advance(10);
    if (t % 20 === 0) app.tick();
    if (t % 50 === 0) await flushAsync();
  }
  await flushAsync();
  return p;
}

/** The message a promise rejects with. */
export async function rejection(env: Env, p: Promise<unknown>): Promise<string> {
  try {
    await settle(env, p);
  } catch (e) {
    return e instanceof Error ? e.message : String(e);
  }
  throw new Error('it resolved');
}
