/**
 * window.arm3r on an App with the simulated arm on a manual clock (no wall time): calls resolve
 * when the arm has done them, with the state in cm and degrees; they reject with the page's own
 * words (the same message the page's Go gives for the same move); bad arguments are named; plan()
 * is plain data and moves nothing; calls run in order; the E-STOP rejects the call running and
 * refuses the next until clear().
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { flushAsync, rejection, settle, setup } from '../../test-support/api/simulated-app';
import { deg } from '../../src/arm';
import { ESTOP_MESSAGE, startRefusal } from '../../src/app/job';
import { PAPER_WRITING_DEMO } from '../../src/program';
import { CallQueue, MAX_WAITING_CALLS } from './queue';
import { MAX_LISTENERS } from './events';

const PAPER_GOAL = { x: 12, y: 10, phi: 90 };
/** The shared fixture the example test, the Program panel and `arm3r run` run too. */
const SQUARE = readFileSync(new URL('../../examples/square.program.json', import.meta.url), 'utf8');

describe('window.arm3r', () => {
  it('moves and resolves with the state in cm and degrees once the arm is there', async () => {
    const env = await setup();
    const { api } = env;
    expect(api.version).toMatch(/^1\.\d+\.\d+$/);
    const s = await settle(env, api.moveTo(PAPER_GOAL, { profile: 'quintic', duration: 2 }));
    // The paper's goal on its elbow: (77.5, -84.8, 97.3) degrees.
    [77.5, -84.8, 97.3].forEach((v, j) => expect(s.commanded![j]).toBeCloseTo(v, 1));
    expect(s.pose.x).toBeCloseTo(12, 1);
    expect(s.pose.y).toBeCloseTo(10, 1);
    expect(s.pose.phi).toBeCloseTo(90, 0);
    expect(s.job).toMatchObject({ kind: 'move', phase: 'done', fraction: 1 });
    expect(s.connection).toMatchObject({ kind: 'simulated', state: 'idle' });

    const l = await settle(env, api.line({ x: 12, y: 14, phi: 90 }));
    expect(l.pose.y).toBeCloseTo(14, 1);
    expect(l.pose.x).toBeCloseTo(12, 1);
    const j = await settle(env, api.moveJoints([60, -60, 90]));
    [60, -60, 90].forEach((v, k) => expect(j.commanded![k]).toBeCloseTo(v, 2));
    expect((await settle(env, api.pen('down'))).pen).toBe('down');
    expect((await settle(env, api.pen('up'))).pen).toBe('up');
    const h = await settle(env, api.home());
    h.commanded!.forEach((v) => expect(v).toBeCloseTo(0, 2));
  });

  it('refuses what the arm cannot do with the message the page shows for the same move', async () => {
    const env = await setup();
    const { app, api } = env;
    const far = { x: 30, y: 0, phi: 0 };
    const page = app.setTarget({ x: 30, y: 0, phi: 0 }, { preview: false });
    expect(page.ok).toBe(false);
    expect(await rejection(env, api.moveTo(far))).toBe(!page.ok && page.message);

    // Too fast: the page's Go with a 0.1 s duration says the same, with the duration that fits.
    app.setSettings({ duration: 0.1 });
    app.setTarget({ x: 12, y: 10, phi: deg(90) });
    const go = await app.plan();
    expect(go.ok).toBe(false);
    const message = await rejection(env, api.moveTo(PAPER_GOAL, { duration: 0.1 }));
    expect(message).toBe(!go.ok && go.message);
    expect(message).toMatch(/θ\d/);
    // Nothing moved.
    expect(api.state.commanded).toEqual([0, 0, 0]);
    expect(app.state.errors.at(-1)).toBe(message);
  });

  it('names the bad argument and what is allowed, before anything moves', async () => {
    const env = await setup();
    const { api } = env;
    const bad = (p: Promise<unknown>) => rejection(env, p);
    expect(await bad(api.moveTo({ x: '12cm', y: 10, phi: 90 } as never))).toBe(
      'moveTo: x must be a number of cm from -1000 to 1000, got "12cm"',
    );
    expect(await bad(api.moveTo({ x: 12, y: Number.NaN, phi: 90 }))).toMatch(
      /^moveTo: y must be a number of cm/,
    );
    expect(await bad(api.moveTo(PAPER_GOAL, { speed: 2 } as never))).toBe(
      'moveTo: options has an unknown field “speed”; allowed: elbow, profile, duration',
    );
    expect(await bad(api.moveTo(PAPER_GOAL, { profile: 'smooth' } as never))).toBe(
      'moveTo: profile must be one of cubic, quintic, lspb, jerk, got "smooth"',
    );
    expect(await bad(api.moveTo(PAPER_GOAL, { duration: 1e9 }))).toMatch(
      /^moveTo: duration must be a number of s/,
    );
    expect(await bad(api.moveJoints([1, 2] as never))).toMatch(/^moveJoints: q must be three joint angles/);
    // In range for the format, outside the arm's limits: the one limit check's words (src/arm/limits.ts).
    expect(await bad(api.moveJoints([0, 10, 0]))).toBe(
      'target: θ2 = 10° is outside its range on the arm “Paper (Table 1)”: allowed -120° to 0°',
    );
    expect(await bad(api.pen('sideways' as never))).toBe('pen: pen must be one of up, down, got "sideways"');
    expect(await bad(api.write('x'.repeat(201)))).toMatch(/^write: text is 201 characters long; at most 200/);
    expect(await bad(api.wait(-1))).toMatch(/^wait: seconds must be a number of s from 0 to/);
    expect(await bad(api.via([]))).toMatch(/^via: points must be a list of 1 to 50 poses/);
    expect(await bad(api.connect('usb' as never))).toBe('connect: kind must be one of simulated, got "usb"');
    expect(await bad(api.runProgram('{"arm3r":"program","version":9,"steps":[]}'))).toMatch(/newer Arm3R/);
    expect(() => api.on('moved' as never, () => {})).toThrow(
      'on: event must be one of connection, motion, progress, estop, got "moved"',
    );
    expect(() => api.on('motion', 'f' as never)).toThrow('on: fn must be a function, got string');
    expect(api.state.commanded).toEqual([0, 0, 0]);
  });

  it('plans without moving: plain data, the same end as the run', async () => {
    const env = await setup();
    const { api } = env;
    const p = await settle(env, api.plan(PAPER_WRITING_DEMO));
    expect(p.ok).toBe(true);
    if (!p.ok) return;
    expect(JSON.parse(JSON.stringify(p))).toEqual(p);
    expect(p.steps.map((s) => s.kind)).toEqual(['home', 'move', 'write', 'wait', 'home']);
    expect(p.durationS).toBeGreaterThan(3);
    expect(api.state.job).toBeNull();
    expect(api.state.commanded).toEqual([0, 0, 0]);

    const one = await settle(
      env,
      api.plan({ kind: 'move', pose: PAPER_GOAL, duration: 2 }, { trajectory: true }),
    );
    expect(one.ok && one.steps[0]!.trajectory!.t.length).toBe(101);
    const from = await settle(
      env,
      api.plan({ kind: 'line', pose: { x: 30, y: 0, phi: 0 } }, { from: [10, -10, 0] }),
    );
    expect(from).toMatchObject({ ok: false, step: 1 });
    expect(await rejection(env, api.plan({ kind: 'move' } as never))).toMatch(
      /^plan: pose must be an object/,
    );

    const ran = await settle(env, api.runProgram(PAPER_WRITING_DEMO));
    p.endJoints.forEach((v, j) => expect(ran.commanded![j]).toBeCloseTo(v, 2));
  });

  it('runs calls in the order they are made, each from where the one before left the arm', async () => {
    const env = await setup();
    const { api } = env;
    const a = api.moveTo(PAPER_GOAL);
    const b = api.line({ x: 12, y: 14, phi: 90 });
    const c = api.moveJoints([45, -45, 45]);
    const [sa, sb, sc] = await settle(env, Promise.all([a, b, c]));
    expect(sa.pose.y).toBeCloseTo(10, 1);
    expect(sb.pose.y).toBeCloseTo(14, 1);
    expect(sc.commanded![0]).toBeCloseTo(45, 2);
  });

  it('E-STOP: the call running rejects, the next is refused until clear(); events say so', async () => {
    const env = await setup();
    const { api } = env;
    const seen: string[] = [];
    const off = api.on('estop', (e) => seen.push(e.on ? 'on' : 'off'));
    const progress: number[] = [];
    api.on('progress', (j) => progress.push(j.fraction));
    const moving = api.moveTo(PAPER_GOAL, { duration: 3 });
    let stopped: Promise<unknown> | null = null;
    const off2 = api.on('progress', (j) => {
      if (j.fraction > 0.2 && !stopped) stopped = api.estop();
    });
    expect(await rejection(env, moving)).toBe(ESTOP_MESSAGE);
    off2();
    expect(api.state.estop).toBe(true);
    expect(await rejection(env, api.home())).toBe(startRefusal('stopped'));
    const cleared = await settle(env, api.clear());
    expect(cleared.estop).toBe(false);
    await settle(env, api.home());
    off();
    expect(seen).toEqual(['on', 'off']);
    expect(progress.some((f) => f > 0 && f < 1)).toBe(true);
  });

  it('runs the shared square program to the paper’s goal, with the pen drawn and lifted', async () => {
    const env = await setup();
    const { app, api } = env;
    const planned = await settle(env, api.plan(JSON.parse(SQUARE)));
    expect(planned.ok).toBe(true);
    const s = await settle(env, api.runProgram(SQUARE));
    // The paper's goal (12, 10, 90°) on its elbow.
    [77.46, -84.78, 97.32].forEach((v, j) => expect(s.commanded![j]).toBeCloseTo(v, 1));
    if (planned.ok) planned.endJoints.forEach((v, j) => expect(s.commanded![j]).toBeCloseTo(v, 2));
    expect(s.pen).toBe('up');
    expect(s.job).toMatchObject({ kind: 'move', phase: 'done' });
    // The square was drawn: ink along its four sides, from x = 10 to 14 and y = 10 to 14 cm.
    const ink = app.state.ink.commanded.flat();
    expect(Math.min(...ink.map((p) => p.x))).toBeCloseTo(10, 1);
    expect(Math.max(...ink.map((p) => p.y))).toBeCloseTo(14, 1);
  });

  it('refuses a program with an impossible step before anything moves, naming the step, in the page too', async () => {
    const env = await setup();
    const { app, api } = env;
    const program = {
      arm3r: 'program',
      version: 1,
      name: 'too far',
      steps: [
        { kind: 'move', pose: PAPER_GOAL },
        { kind: 'line', pose: { x: 40, y: 0, phi: 0 } },
      ],
    } as const;
    const why = await rejection(env, api.runProgram(program));
    expect(why).toMatch(/^step 2 \(Line to \(40, 0, 0°\)\): /);
    expect(app.state.errors.at(-1)).toBe(why);
    expect(api.state.commanded).toEqual([0, 0, 0]);
    expect(api.state.job).toBeNull();
  });

  it('writes text and goes through via points', async () => {
    const env = await setup();
    const { app, api } = env;
    const w = await settle(env, api.write('42', { x: 0, y: 17, height: 2 }));
    expect(w.job).toMatchObject({ kind: 'writing', label: 'Write “42”', phase: 'done' });
    expect(w.pen).toBe('up');
    expect(app.state.ink.commanded.length).toBeGreaterThan(0);
    const v = await settle(
      env,
      api.via([PAPER_GOAL, { x: 0, y: 17, phi: 90 }], { space: 'cartesian', profile: 'lspb' }),
    );
    expect(v.job).toMatchObject({ kind: 'via', phase: 'done' });
    expect(v.pose.x).toBeCloseTo(0, 1);
    expect(v.pose.y).toBeCloseTo(17, 1);
  });

  it('after disconnect, a move rejects with the page’s words and the connection state says so', async () => {
    const env = await setup();
    const { api } = env;
    const seen: string[] = [];
    api.on('connection', (c) => seen.push(c.state));
    const s = await settle(env, api.disconnect());
    expect(s.connection.state).toBe('disconnected');
    expect(await rejection(env, api.moveTo(PAPER_GOAL))).toBe(startRefusal('disconnected'));
    expect(seen).toContain('disconnected');
    const again = await settle(env, api.connect('simulated'));
    expect(again.connection).toMatchObject({ kind: 'simulated', state: 'idle' });
  });

  it('a listener that throws is shown in the page and does not stop the others; on() is bounded', async () => {
    const env = await setup();
    const { app, api } = env;
    const moved: number[] = [];
    api.on('motion', () => {
      throw new Error('my bug');
    });
    const off = api.on('motion', (m) => moved.push(m.joints[0]));
    await settle(env, api.moveJoints([30, -30, 30], { duration: 1 }));
    expect(moved.length).toBeGreaterThan(0);
    expect(moved.at(-1)).toBeCloseTo(30, 1);
    expect(app.state.errors).toContain("A script's arm3r.on('motion') listener failed: my bug");
    off();
    const n = moved.length;
    await settle(env, api.home());
    expect(moved.length).toBe(n);
    for (let i = 0; i < MAX_LISTENERS; i++) api.on('estop', () => {});
    expect(() => api.on('estop', () => {})).toThrow(/^on: estop has 100 listeners already/);
  });
});

describe('window.arm3r beside the Program panel', () => {
  it('a script’s moves run on the page’s one sequencer, as programs that are not the panel’s', async () => {
    const env = await setup();
    const runner = await env.app.programs();
    const ran: unknown[] = [];
    runner.subscribe((e) => {
      if (e.type === 'step') ran.push(runner.state.program);
    });
    await settle(env, env.api.moveTo(PAPER_GOAL));
    await settle(env, env.api.runProgram(SQUARE));
    expect(ran.length).toBeGreaterThan(2);
    // The Program panel highlights only the steps of its own program (app.state.program).
    expect(ran.every((p) => p !== null && p !== env.app.state.program)).toBe(true);
    expect(runner.state.running).toBe(false);
  });
});

describe('CallQueue', () => {
  it('runs calls in order, each after the one before has ended, and refuses past its bound', async () => {
    const q = new CallQueue();
    const order: string[] = [];
    let release!: () => void;
    const first = q.run('a', () => new Promise<void>((r) => (release = r)).then(() => void order.push('a')));
    const second = q.run('b', async () => void order.push('b'));
    await flushAsync();
    expect(order).toEqual([]);
    release();
    await Promise.all([first, second]);
    expect(order).toEqual(['a', 'b']);

    const stuck = new CallQueue();
    for (let i = 0; i < MAX_WAITING_CALLS; i++) void stuck.run('wait', () => new Promise(() => {}));
    await expect(stuck.run('moveTo', async () => 1)).rejects.toThrow(
      `moveTo: ${MAX_WAITING_CALLS} calls are already waiting for the arm, the most allowed; await each call before making the next`,
    );
  });
});
