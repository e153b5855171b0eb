/**
 * `window.arm3r`, the page's scripting API (types: web/public/arm3r-api.d.ts, documented in
 * docs/api.md). A feature of the page, in the production build, unlike the e2e test hooks.
 *
 * No second code path: every call that moves the arm is a program of one step (src/program's
 * step, validated as a program file is), run by the page's one program sequencer
 * (src/app/program-runner.ts, App.programs(): the Program panel's too, on one planner worker):
 * planned and checked from where the arm is with the page's planners and servo checks, then run on
 * the App's job runner, as the page's own moves are. So a call rejects with the words the page
 * uses, and the page shows what a script does (the plan, the job's progress, the trace, the
 * E-STOP, a refusal in the alert bar).
 *
 * The Program panel highlights only the steps of its own program. One program and one job run at
 * a time: a script's move started while the panel runs a program ends the panel's step ("replaced
 * by a new move"), as the page's Go does.
 *
 * Calls run one after the other, in the order they are made (./queue.ts). estop() and disconnect()
 * act at once: estop() latches the E-STOP, disconnect() ends the move running (the App aborts its
 * job, which cancels what is queued on the board, then closes the link) and drops the calls made
 * before it that have not started. A connect still waiting for its link (the browser's port
 * chooser, bounded in web/connection/serial-ports.ts) gives way to a later connect(), disconnect()
 * or estop(), so nothing waits behind a connect that cannot finish.
 *
 * On a real board (the USB cable) a script's connect, and its first move on a link it did not
 * open itself, need a person's gesture (./gesture.ts).
 */
import { describeValue } from '../../src/errors';
import type { Program, Step } from '../../src/program/types';
import { parseProgram } from '../../src/program/validate';
import type { App } from '../state/app';
import type { ProgramRunResult } from '../../src/app/program-runner';
import type * as Api from '../public/arm3r-api';
import { ApiArgumentError, MOVE, options, step, TIMING, VIA, WRITE } from './args';
import { ApiEvents } from './events';
import { oneStepProgram, planOnApp, planRequest } from './plan';
import { CallQueue } from './queue';
import { apiState } from './state';
import { untilCleared } from './clear';
import { personActed, realArmRefusal } from './gesture';
import type { Connection } from '../../src/connection/types';

/** Semver of the API (web/public/arm3r-api.d.ts): the major changes only when a script would break. */
export const API_VERSION = '1.0.0';

/**
 * The API on this App. `started` is the page's own start (its first connection): calls made
 * before it has settled wait for it.
 */
export function createArm3r(app: App, started: Promise<unknown> = Promise.resolve()): Api.Arm3r {
  const events = new ApiEvents(app);
  const queue = new CallQueue(started);
  /** Real-arm links a person asked a script to drive (./gesture.ts): by a gesture at a call. */
  const asked = new WeakSet<Connection>();
  /** The connect running now, while its link opens: end(why) makes it give up and reject. */
  let opening: { readonly end: (why: string) => void } | null = null;

  const entryOf = (id: string) => app.connections.find((e) => e.id === id);

  /**
   * Before a move runs: on a real arm's link not yet asked for, the call must have come with a
   * person's gesture (`gesture`, read when the call was made). @throws the refusal, shown in the page.
   */
  function mayMove(call: string, gesture: boolean): void {
    const c = app.connection;
    const entry = entryOf(app.state.connectionId);
    if (!c || !entry?.realArm || asked.has(c)) return;
    if (!gesture) {
      const message = realArmRefusal(call, entry.label);
      app.reportError(message);
      throw new Error(message);
    }
    asked.add(c);
  }

  /** Runs a checked program on the runner; a refusal rejects with `say` of it. */
  async function runOnRunner(program: Program, say: (r: Extract<ProgramRunResult, { ok: false }>) => string) {
    const runner = await app.programs();
    const r = await runner.run(program);
    if (r.ok) return apiState(app);
    const message = say(r);
    // A program refused by its check never reached the App: show it as the page shows its own
    // refusals. (The App shows a job that failed, or was refused at its start, itself.)
    if (runner.state.refused) app.reportError(message);
    throw new Error(message);
  }

  /** Checks the arguments now (a bad one rejects at once, nothing queued), then runs the step in turn. */
  function move(call: string, build: () => Step): Promise<Api.State> {
    let s: Step;
    try {
      s = build();
    } catch (e) {
      return Promise.reject(e);
    }
    const gesture = personActed();
    // One step: the page's words for that move, without "step 1 (...)".
    return queue.run(call, () => {
      mayMove(call, gesture);
      return runOnRunner(oneStepProgram(call, s), (r) => r.reason);
    });
  }

  function runProgram(input: unknown): Promise<Api.State> {
    const p = parseProgram(input);
    if (!p.ok) return Promise.reject(new ApiArgumentError(`runProgram: ${p.message}`));
    const gesture = personActed();
    return queue.run('runProgram', () => {
      mayMove('runProgram', gesture);
      return runOnRunner(p.program, (r) => r.message);
    });
  }

  function plan(what: unknown, opts?: unknown): Promise<Api.Plan> {
    try {
      const req = planRequest(app.state.arm, what, opts);
      return queue.run('plan', async () => planOnApp(app, req, (await app.programs()).planner));
    } catch (e) {
      return Promise.reject(e);
    }
  }

  function connect(kind: unknown): Promise<Api.State> {
    const ids = app.connections.map((e) => e.id);
    if (typeof kind !== 'string' || !ids.includes(kind))
      return Promise.reject(
        new ApiArgumentError(`connect: kind must be one of ${ids.join(', ')}, got ${describeValue(kind)}`),
      );
    const entry = entryOf(kind)!;
    const gesture = personActed();
    if (entry.realArm && !gesture && !entry.unavailable?.()) {
      const message = realArmRefusal('connect', entry.label);
      app.reportError(message);
      return Promise.reject(new Error(message));
    }
    // A connect still waiting for its link gives way to this one: the last request wins, as the
    // page's own connect does (App.connect).
    opening?.end(`replaced by connect('${kind}') before the link opened`);
    return queue.run('connect', async () => {
      const before = app.state.errors;
      let endedBy: string | null = null;
      const ended = new Promise<void>((resolve) => {
        opening = {
          end: (why) => {
            endedBy ??= why;
            resolve();
          },
        };
      });
      try {
        await Promise.race([app.connect(kind), ended]);
      } catch (e) {
        // Unavailable here (no Web Serial in this browser): the page says why where it can.
        app.reportError(e);
        throw e;
      } finally {
        opening = null;
      }
      if (endedBy !== null) {
        // The link being opened is let go (App.disconnect ends its open: SerialLinkConnection),
        // so the next call finds nothing half-open.
        await app.disconnect();
        throw new Error(`connect: ${endedBy as string}`);
      }
      const c = app.connection;
      if (c && entry.realArm && gesture) asked.add(c);
      const st = c?.status();
      if (!st || st.state === 'disconnected') {
        // The App showed why the link did not open: reject with the same words.
        const errs = app.state.errors;
        const said = errs !== before ? errs[errs.length - 1] : undefined;
        throw new Error(said ?? st?.message ?? `The connection “${kind}” did not open.`);
      }
      return apiState(app);
    });
  }

  const api = {
    version: API_VERSION,
    get connections() {
      return app.connections.map((e) => ({
        kind: e.id as Api.ConnectionKind,
        label: e.label,
        unavailable: e.unavailable?.() ?? null,
      }));
    },
    get state() {
      return apiState(app);
    },
    connect,
    disconnect: () => {
      // At once, not after the call running: its move ends (App.disconnect aborts the job, which
      // cancels the setpoints queued on the board so the arm stops where it is, a writing job
      // lifts the pen, and only then closes the link); a connect still opening gives up; the calls
      // made before this one that have not started are refused; the calls after it run after it.
      opening?.end('ended by disconnect() before the link opened');
      queue.dropWaiting('not run: disconnect() was called before it started');
      const closing = app.disconnect();
      return queue.run('disconnect', async () => {
        await closing;
        return apiState(app);
      });
    },
    on: (event, fn) => events.on(event, fn),
    moveTo: (pose, o) =>
      move('moveTo', () => step('moveTo', { kind: 'move', pose }, options('moveTo', o, MOVE))),
    moveJoints: (q, o) =>
      move('moveJoints', () => step('moveJoints', { kind: 'joints', q }, options('moveJoints', o, TIMING))),
    line: (pose, o) => move('line', () => step('line', { kind: 'line', pose }, options('line', o, MOVE))),
    via: (points, o) => move('via', () => step('via', { kind: 'via', points }, options('via', o, VIA))),
    pen: (pen) => move('pen', () => step('pen', { kind: 'pen', pen })),
    write: (text, o) =>
      move('write', () => step('write', { kind: 'write', text }, options('write', o, WRITE))),
    wait: (seconds) => move('wait', () => step('wait', { kind: 'wait', seconds })),
    home: (o) => move('home', () => step('home', { kind: 'home' }, options('home', o, TIMING))),
    estop: () => {
      // At once, not queued: the call running rejects with the E-STOP's message, and the calls
      // waiting are refused until clear().
      app.stop();
      // Nothing made before the E-STOP runs after it: not a move (the latched link refuses those
      // anyway), nor a connect to another link that would not be latched; and a connect still
      // waiting for its link (a port chooser no one answers) ends.
      queue.dropWaiting('not run: estop() was called before it started');
      opening?.end('ended by estop() before the link opened');
      return Promise.resolve(apiState(app));
    },
    clear: () =>
      queue.run('clear', async () => {
        await app.clearFault();
        await untilCleared(app);
        return apiState(app);
      }),
    plan,
    runProgram,
  } satisfies Api.Arm3r;
  return Object.freeze(api);
}
