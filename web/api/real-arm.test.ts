/**
 * window.arm3r where a real arm could move (issue 16, section 2): a script's first move on a real
 * board needs a person's gesture; a connect that cannot finish holds nothing up; disconnect() ends
 * the move running; plan()'s `from` is checked as the command line's --start-joints is; and the
 * E-STOP is said in one set of words, by the event and the rejection alike. On the simulated arm
 * with a manual clock; "a real board" is a connection entry marked as one (the page's USB entry is).
 */
import { afterEach, describe, expect, it, vi } from 'vitest';
import { flushAsync, rejection, settle, setup, type Env } from '../../test-support/api/simulated-app';
import { SimulatedArm } from '../../src/connection/simulated';
import { manualClock, type ManualClock } from '../../test-support/clock';
import { App } from '../state/app';
import { createArm3r } from './arm3r';
import type { Arm3r } from '../public/arm3r-api';
import { realArmRefusal } from './gesture';
import { PAPER } from '../../src/arm';
import { PAPER_WRITING_DEMO } from '../../src/program';
import type { Connection } from '../../src/connection/types';
import { SerialLinkConnection } from '../../src/link/connection';
import type { ByteTransport } from '../../src/link/transport';

afterEach(() => {
  vi.unstubAllGlobals();
});

describe('plan(..., { from })', () => {
  it('refuses joints outside their ranges as a bad argument naming from, in the command line’s words', async () => {
    const env = await setup();
    const { api } = env;
    const why = await rejection(env, api.plan({ kind: 'wait', seconds: 1 }, { from: [0, 10, 0] }));
    expect(why).toBe(
      'plan: from: θ2 = 10° is outside its range on the arm “Paper (Table 1)”: allowed -120° to 0°',
    );
    expect(await rejection(env, api.plan({ kind: 'home' }, { from: [180.5, -30, 40] }))).toMatch(
      /^plan: from: θ1 = 180\.5° is outside its range .*: allowed 0° to 180°$/,
    );
    // On a limit is inside.
    const p = await settle(env, api.plan({ kind: 'wait', seconds: 1 }, { from: [180, -120, 150] }));
    expect(p.ok).toBe(true);
    if (p.ok) [180, -120, 150].forEach((v, j) => expect(p.endJoints[j]).toBeCloseTo(v, 9));
  });
});

describe('the E-STOP’s words', () => {
  it('are the same in the estop event, the rejection of the call running and the page’s alert bar', async () => {
    const env = await setup();
    const { api, app } = env;
    const said: (string | null)[] = [];
    api.on('estop', (e) => said.push(e.message));
    const moving = api.moveTo({ x: 12, y: 10, phi: 90 }, { duration: 3 });
    const off = api.on('progress', (j) => {
      if (j.fraction > 0.2) {
        off();
        void api.estop();
      }
    });
    const why = await rejection(env, moving);
    app.tick();
    expect(said).toEqual([why]);
    expect(app.state.errors).toContain(why);
  });
});

describe('disconnect()', () => {
  it('ends the move running at once; calls made before it that have not started are refused, calls after it run after it', async () => {
    const env = await setup();
    const { api } = env;
    const goal = { x: 12, y: 10, phi: 90 };
    const moving = api.moveTo(goal, { duration: 3 });
    const waiting = api.home();
    let closed: Promise<unknown> | null = null;
    let after: Promise<unknown> | null = null;
    const off = api.on('progress', (j) => {
      if (j.fraction > 0.2 && !closed) {
        off();
        closed = api.disconnect();
        after = api.connect('simulated');
      }
    });
    expect(await rejection(env, moving)).toBe('The move was aborted: the link was closed.');
    expect(await rejection(env, waiting)).toBe('home: not run: disconnect() was called before it started');
    const s = (await settle(env, closed!)) as Awaited<ReturnType<Arm3r['disconnect']>>;
    expect(s.connection.state).toBe('disconnected');
    // The move ended where it was, well short of the goal (3 s at 20 %, not 3 s).
    expect(env.clock.now()).toBeLessThan(2500);
    const again = (await settle(env, after!)) as Awaited<ReturnType<Arm3r['connect']>>;
    expect(again.connection).toMatchObject({ kind: 'simulated', state: 'idle' });
  });
});

/** The page's connections with a real arm's entry (as the USB cable's is marked) whose link is `usb`. */
async function setupWithRealArm(usb: (clock: ManualClock) => Connection): Promise<Env> {
  const clock = manualClock();
  const app = new App({
    connections: [
      { id: 'simulated', label: 'Simulated arm', create: ({ arm }) => new SimulatedArm({ arm, clock }) },
      { id: 'webserial', label: 'USB cable (Web Serial)', realArm: true, create: () => usb(clock) },
    ],
  });
  await app.connect('simulated');
  return { app, api: createArm3r(app), clock };
}

/** navigator.userActivation.isActive as the browser would say it: a person just acted, or not. */
function gesture(active: boolean): void {
  vi.stubGlobal('navigator', { userActivation: { isActive: active, hasBeenActive: active } });
}

const simulatedUsb = (clock: ManualClock) => new SimulatedArm({ arm: PAPER, clock });
const USB = 'USB cable (Web Serial)';

describe('a real arm moves only after a person asked for it', () => {
  it('a script’s connect to a real arm needs a person’s gesture; once it has one, its moves need no more', async () => {
    const env = await setupWithRealArm(simulatedUsb);
    const { api, app } = env;
    gesture(false);
    expect(await rejection(env, api.connect('webserial' as never))).toBe(realArmRefusal('connect', USB));
    expect(app.state.connectionId).toBe('simulated');
    expect(app.state.errors.at(-1)).toBe(realArmRefusal('connect', USB));
    gesture(true);
    const s = await settle(env, api.connect('webserial' as never));
    expect(s.connection.state).toBe('idle');
    gesture(false);
    const moved = await settle(env, api.moveJoints([30, -30, 30], { duration: 1 }));
    expect(moved.commanded![0]).toBeCloseTo(30, 2);
  });

  it('on a real arm’s link the script did not open (the page’s Connect, a replug), its first move needs a gesture', async () => {
    const env = await setupWithRealArm(simulatedUsb);
    const { api, app } = env;
    await app.connect('webserial');
    gesture(false);
    const why = await rejection(env, api.moveTo({ x: 12, y: 10, phi: 90 }));
    expect(why).toBe(realArmRefusal('moveTo', USB));
    expect(why).toMatch(/click handler or type it in the browser’s console/);
    expect(await rejection(env, api.runProgram(PAPER_WRITING_DEMO))).toBe(realArmRefusal('runProgram', USB));
    expect(api.state.commanded).toEqual([0, 0, 0]);
    expect(app.state.errors.at(-1)).toBe(realArmRefusal('runProgram', USB));
    // plan() moves nothing: no gesture needed.
    expect((await settle(env, api.plan({ kind: 'home' }))).ok).toBe(true);
    gesture(true);
    await settle(env, api.moveJoints([20, -20, 20], { duration: 1 }));
    gesture(false);
    const s = await settle(env, api.moveJoints([30, -30, 30], { duration: 1 }));
    expect(s.commanded![0]).toBeCloseTo(30, 2);
    // A new link (connected again by the page) is asked for again.
    await app.connect('webserial');
    expect(await rejection(env, api.home())).toBe(realArmRefusal('home', USB));
  });

  it('the simulated arm needs no gesture', async () => {
    const env = await setup();
    gesture(false);
    await settle(env, env.api.connect('simulated'));
    const s = await settle(env, env.api.moveJoints([30, -30, 30], { duration: 1 }));
    expect(s.commanded![0]).toBeCloseTo(30, 2);
  });
});

describe('a connect that cannot finish holds nothing up', () => {
  /** A real board's link whose port never opens (a chooser no one answers); `late` opens it after all. */
  function neverOpening() {
    const closedTransports: string[] = [];
    let late: ((t: ByteTransport) => void) | null = null;
    const create = (clock: ManualClock) =>
      new SerialLinkConnection({
        kind: 'webserial',
        label: USB,
        openTransport: () => new Promise<ByteTransport>((resolve) => (late = resolve)),
        session: { clock },
      });
    const transport: ByteTransport = {
      write: async () => {},
      onData: () => () => {},
      onClose: () => () => {},
      close: async () => void closedTransports.push('closed'),
    };
    return { create, openLate: () => late?.(transport), closedTransports };
  }

  it('a later connect(), disconnect() or estop() ends it at once, with why; a port that opens late is closed again', async () => {
    gesture(true);
    const usb = neverOpening();
    const env = await setupWithRealArm(usb.create);
    const { api } = env;
    const first = api.connect('webserial' as never);
    await flushAsync();
    expect(api.state.connection.state).toBe('connecting');
    const sim = await settle(env, api.connect('simulated'));
    expect(sim.connection).toMatchObject({ kind: 'simulated', state: 'idle' });
    expect(await rejection(env, first)).toBe(
      "connect: replaced by connect('simulated') before the link opened",
    );
    usb.openLate();
    await flushAsync();
    expect(usb.closedTransports).toEqual(['closed']);

    const second = api.connect('webserial' as never);
    await flushAsync();
    const queued = api.moveTo({ x: 12, y: 10, phi: 90 });
    const off = await settle(env, api.disconnect());
    expect(off.connection.state).toBe('disconnected');
    expect(await rejection(env, second)).toBe('connect: ended by disconnect() before the link opened');
    expect(await rejection(env, queued)).toBe('moveTo: not run: disconnect() was called before it started');

    const third = api.connect('webserial' as never);
    const after = api.home();
    await flushAsync();
    expect(api.state.connection.state).toBe('connecting');
    await api.estop();
    expect(await rejection(env, third)).toBe('connect: ended by estop() before the link opened');
    expect(await rejection(env, after)).toBe('home: not run: estop() was called before it started');
    expect(api.state.connection.state).toBe('disconnected');
    await settle(env, api.connect('simulated'));
    expect((await settle(env, api.home())).connection.state).toBe('idle');
  });
});
