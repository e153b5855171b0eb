/**
 * The same program through the page's path (the App's job runner and its one program sequencer,
 * what the Program panel and window.arm3r run) and the command line's (`arm3r run`'s
 * runProgramOn), each on a simulated arm on its own manual clock: the same step events at the same
 * simulated times, and the same end pose.
 *
 * The arm's pen behaves as the protocol makes a board's (docs/protocol.md, section 5): `U` / `D`
 * is accepted at once (the `ok`) and queued as a setpoint lasting the pen's settle time; the next
 * status report shows it running, and the board is idle again only when it has settled. A step
 * counted done on the `ok` (what the command line did) starts the next step 250 ms early; the page
 * waited for the report. Both now run on one runner with one rule.
 */
import { describe, expect, it } from 'vitest';
import { PAPER } from '../src/arm';
import type { ProgramEvent } from '../src/app/program-runner';
import { SimulatedArm } from '../src/connection/simulated';
import type {
  Connection,
  LinkStatus,
  MotionPlan,
  PenState,
  RunOptions,
  RunResult,
} from '../src/connection/types';
import type { JointVector } from '../src/arm';
import type { Program } from '../src/program';
import { manualClock, type ManualClock } from '../test-support/clock';
import { App } from '../web/state/app';
import { runProgramOn } from './program-run';

/** A board's pen: the settle time of `$C 4` on the MG995 defaults, and the status report period. */
const PEN_SETTLE_MS = 250;
const REPORT_MS = 20;

/** The simulated arm with a board's pen: accepted at once, reported later, idle once settled. */
class BoardPenArm implements Connection {
  readonly kind = 'simulated' as const;
  readonly label = 'simulated arm with a board’s pen';
  private pending: { reported: boolean } | null = null;
  private readonly listeners = new Set<(s: LinkStatus) => void>();

  constructor(
    private readonly inner: SimulatedArm,
    private readonly clock: ManualClock,
  ) {
    inner.subscribe(() => this.emit());
  }

  open = () => this.inner.open();
  close = () => this.inner.close();
  setArm = (arm: Parameters<Connection['setArm']>[0]) => this.inner.setArm(arm);
  stop = () => this.inner.stop();
  hold = () => this.inner.hold();
  resume = () => this.inner.resume();
  clearFault = () => this.inner.clearFault();

  async moveTo(q: JointVector): Promise<void> {
    await this.penSettled();
    return this.inner.moveTo(q);
  }

  async setPen(pen: PenState): Promise<void> {
    // The `ok`: queued. The next report shows it running with the pen set; idle once settled.
    const p = { reported: false };
    this.pending = p;
    this.clock.setTimeout(() => {
      p.reported = true;
      void this.inner.setPen(pen);
    }, REPORT_MS);
    this.clock.setTimeout(() => {
      if (this.pending === p) this.pending = null;
      this.emit();
    }, PEN_SETTLE_MS);
  }

  async run(plan: MotionPlan, options?: RunOptions): Promise<RunResult> {
    // The board runs a stream after the pen setpoint queued before it.
    await this.penSettled();
    return this.inner.run(plan, options);
  }

  status(): LinkStatus {
    const s = this.inner.status();
    return this.pending?.reported && s.state === 'idle' ? { ...s, state: 'moving' } : s;
  }

  subscribe(listener: (s: LinkStatus) => void): () => void {
    this.listeners.add(listener);
    return () => void this.listeners.delete(listener);
  }

  private penSettled(): Promise<void> {
    return new Promise((resolve) => {
      const off = this.subscribe(() => check());
      const check = () => {
        if (this.pending) return;
        off();
        resolve();
      };
      check();
    });
  }

  private emit(): void {
    const s = this.status();
    for (const l of [...this.listeners]) l(s);
  }
}

const flushAsync = () => new Promise<void>((r) => setTimeout(r, 0));

/** Simulated time in 10 ms steps, every promise settled between two, until `p` settles. */
async function settle<T>(clock: ManualClock, p: Promise<T>, tick: () => void = () => {}, maxMs = 60_000) {
  let done = false;
  void p.then(
    () => (done = true),
    () => (done = true),
  );
  await flushAsync();
  for (let t = 0; !done && t < maxMs; t += 10) {
    clock.advance(10);
    tick();
    await flushAsync();
  }
  if (!done) throw new Error(`did not settle within ${maxMs} ms of simulated time`);
  return p;
}

const PROGRAM: Program = {
  arm3r: 'program',
  version: 1,
  name: 'parity',
  steps: [
    { kind: 'move', pose: { x: 12, y: 10, phi: 90 } },
    { kind: 'pen', pen: 'down' },
    { kind: 'line', pose: { x: 8, y: 12, phi: 90 } },
    { kind: 'pen', pen: 'up' },
    { kind: 'wait', seconds: 0.3 },
    { kind: 'joints', q: [60, -60, 60] },
  ],
};

interface Ran {
  readonly events: readonly ProgramEvent[];
  readonly end: LinkStatus;
}

async function throughThePage(): Promise<Ran> {
  const clock = manualClock();
  const app = new App({
    clock,
    connections: [
      {
        id: 'board-pen',
        label: 'simulated arm with a board’s pen',
        create: ({ arm }) => new BoardPenArm(new SimulatedArm({ arm, clock }), clock),
      },
    ],
  });
  await app.connect('board-pen');
  const events: ProgramEvent[] = [];
  const programs = await app.programs();
  programs.subscribe((e) => events.push(e));
  const r = await settle(clock, programs.run(PROGRAM), () => app.tick());
  expect(r).toEqual({ ok: true, passes: 1 });
  return { events, end: app.connection!.status() };
}

async function throughTheCli(): Promise<Ran> {
  const clock = manualClock();
  const c = new BoardPenArm(new SimulatedArm({ arm: PAPER, clock }), clock);
  await c.open();
  const events: ProgramEvent[] = [];
  await settle(clock, runProgramOn(c, PAPER, PROGRAM, clock, { onEvent: (e) => events.push(e) }));
  return { events, end: c.status() };
}

describe('one job runner for the page and the command line', () => {
  it('the same program gives the same step events, at the same times, and the same end pose', async () => {
    const page = await throughThePage();
    const cli = await throughTheCli();
    expect(page.events.filter((e) => e.type === 'step').map((e) => e.label)).toHaveLength(6);
    expect(cli.events).toEqual(page.events);
    // The step after a pen step starts only once the pen has settled.
    const penDown = page.events.findIndex((e) => e.type === 'step' && e.index === 1);
    const [start, end] = [page.events[penDown]!, page.events[penDown + 1]!];
    expect(end).toMatchObject({ type: 'step-end', index: 1, ok: true });
    expect(end.at - start.at).toBeGreaterThanOrEqual(PEN_SETTLE_MS);
    expect(cli.end.commanded).toEqual(page.end.commanded);
    expect(cli.end.measured).toEqual(page.end.measured);
    expect([cli.end.pen, cli.end.state]).toEqual([page.end.pen, page.end.state]);
    expect(page.end.commanded!.map((v) => +((v * 180) / Math.PI).toFixed(2))).toEqual([60, -60, 60]);
  });
});
