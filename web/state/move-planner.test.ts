/**
 * The Move panel's moves are planned in the worker and come to the page in columns: the App over
 * a stand-in Worker that runs the worker's own code (src/app/move-service.ts) behind structured
 * clones, as a browser does, with the buffers it transfers recorded.
 */
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { serveMovePlanner, type FromMovePlanner, type ToMovePlanner } from '../../src/app/move-service';
import { App } from './app';

/** A Worker whose other side is serveMovePlanner, messages cloned (and transferred) both ways. */
class StandInWorker {
  static requests: ToMovePlanner[] = [];
  /** The buffers the worker's side transferred with its answers. */
  static transferred: ArrayBuffer[] = [];
  private readonly listeners: ((ev: { data: FromMovePlanner }) => void)[] = [];
  private inner: ((ev: { data: ToMovePlanner }) => void) | null = null;

  constructor(_url: URL, options: { name?: string }) {
    if (options.name !== 'move') throw new Error(`unexpected worker ${options.name}`);
    serveMovePlanner({
      postMessage: (m, transfer = []) => {
        StandInWorker.transferred.push(...(transfer as ArrayBuffer[]));
        const data = structuredClone(m, { transfer });
        setTimeout(() => this.listeners.forEach((l) => l({ data })));
      },
      addEventListener: (_type, l) => (this.inner = l),
    });
  }

  addEventListener(type: string, l: (ev: { data: FromMovePlanner }) => void): void {
    if (type === 'message') this.listeners.push(l);
  }

  postMessage(m: ToMovePlanner): void {
    const data = structuredClone(m);
    StandInWorker.requests.push(data);
    setTimeout(() => this.inner!({ data }));
  }

  terminate(): void {}
}

beforeEach(() => {
  StandInWorker.requests = [];
  StandInWorker.transferred = [];
  vi.stubGlobal('Worker', StandInWorker);
});
afterEach(() => vi.unstubAllGlobals());

async function connectedApp() {
  const app = new App();
  await app.connect('simulated');
  return app;
}

/** Every plain Array in a value (a row array would be one), with its path. */
function plainArrays(v: unknown, path = 'plan', out: string[] = []): string[] {
  if (Array.isArray(v)) out.push(`${path} (${v.length})`);
  if (v && typeof v === 'object' && !ArrayBuffer.isView(v))
    for (const [k, x] of Object.entries(v)) plainArrays(x, `${path}.${k}`, out);
  return out;
}

describe('the Move panel planned in the worker', () => {
  it('a 300 s move comes as columns, its buffers transferred, with no row arrays on the page', async () => {
    const app = await connectedApp();
    expect(app.movePlanner.where).toBe('worker');
    app.setSettings({ duration: 300 });
    await app.planned();
    const plan = app.state.plan!;
    expect(plan).not.toBeNull();
    expect(StandInWorker.requests.at(-1)).toMatchObject({ type: 'move', request: { kind: 'pose' } });
    const n = 15_001; // 300 s at 20 ms
    const cols = [plan.traj.t, ...plan.traj.q, ...plan.traj.qd, ...plan.traj.qdd, plan.pen.x, plan.pen.y];
    expect(cols).toHaveLength(12);
    for (const c of cols) {
      expect(c).toBeInstanceOf(Float64Array);
      expect(c.length).toBe(n);
    }
    // The worker's buffers were handed over, not copied: its side holds none of them any more.
    expect(StandInWorker.transferred.length).toBeGreaterThanOrEqual(12);
    for (const b of StandInWorker.transferred) expect(b.byteLength).toBe(0);
    // Nothing per sample is an object or an array: only short lists (the ends, the phases) are.
    expect(plainArrays(plan).filter((p) => Number(/\((\d+)\)$/.exec(p)![1]) > 3)).toEqual([]);
    // The plan as the planner checked it (its end is the target's IK, its duration as asked).
    expect(plan.duration).toBe(300);
    const q = app.state.targetCheck.ok ? app.state.targetCheck.q : null;
    q!.forEach((v, j) => expect(plan.traj.q[j]![n - 1]).toBeCloseTo(v, 9));
    await app.disconnect();
  });

  it('a refused move is refused by the worker, with the planner’s message, and nothing is shown ok', async () => {
    const app = await connectedApp();
    app.setSettings({ duration: 0.1 });
    await app.planned();
    const s = app.state;
    expect(s.plan).toBeNull();
    expect(s.planFailure).toMatchObject({ ok: false, field: 'duration' });
    expect(s.planMessage).toMatch(/θ\d/);
    // Go says the same and nothing moves.
    const r = await app.go();
    expect(r.ok).toBe(false);
    expect(app.connection!.status().commanded).toEqual([0, 0, 0]);
    await app.disconnect();
  });

  it('previews asked for while one is planned are dropped for the latest, and Go plays the latest', async () => {
    const app = await connectedApp();
    await app.planned();
    const before = StandInWorker.requests.length;
    // A burst of typing: 1, 1.5, 2, 2.5, 3 s while the first is being planned.
    for (const d of [1, 1.5, 2, 2.5, 3]) app.setSettings({ duration: d });
    await app.planned();
    const asked = StandInWorker.requests.slice(before).map((m) => m.request.settings.duration);
    expect(asked).toEqual([1, 3]);
    expect(app.state.plan!.duration).toBe(3);
    app.setSettings({ duration: 2.5 });
    const r = await app.go();
    expect(r.ok && r.move.duration).toBe(2.5);
    expect(app.state.job).toMatchObject({ kind: 'move', phase: 'done' });
    await app.disconnect();
  });
});
