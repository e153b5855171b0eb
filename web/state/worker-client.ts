/**
 * The page's side of a planning worker (writing: planner.ts, programs: program-planner.ts, Move
 * panel moves: move-planner.ts): requests numbered and answered by id, progress messages passed
 * on, and a worker that fails or is cancelled ending every request waiting on it. The worker is
 * started at the first request (its code is its own chunk, fetched then) and again after it ended.
 *
 * A worker answers its requests in order, one at a time: each is one synchronous computation, so
 * the only way to stop one midway is to end the worker (cancel()).
 */

/** What a worker sends: progress (done of total) or an answer, each naming its request. */
export interface WorkerMessage {
  readonly type: string;
  readonly id: number;
}

export interface Progress {
  readonly done: number;
  readonly total: number;
}

/** A request that got no answer: cancelled (reason null), or the worker failed (its reason). */
export interface Ended {
  readonly type: 'ended';
  readonly reason: string | null;
}

interface Pending<From> {
  readonly resolve: (m: From | Ended) => void;
  readonly onProgress: ((p: Progress) => void) | undefined;
}

export class WorkerClient<To, From extends WorkerMessage> {
  private worker: Worker | null = null;
  private readonly pending = new Map<number, Pending<From>>();
  private seq = 0;

  /** `spawn` starts the worker (a `new Worker(new URL(...))` there, so the bundler finds it). */
  constructor(private readonly spawn: () => Worker) {}

  /** Whether a request is waiting for its answer. */
  get busy(): boolean {
    return this.pending.size > 0;
  }

  /**
   * Sends the request `make(id)` (with `transfer`red buffers); resolves with its answer, or Ended.
   * Messages of type 'progress' (with done and total) go to onProgress.
   */
  request(
    make: (id: number) => To,
    options: { onProgress?: (p: Progress) => void; transfer?: Transferable[] } = {},
  ): Promise<From | Ended> {
    const id = ++this.seq;
    return new Promise((resolve) => {
      this.pending.set(id, { resolve, onProgress: options.onProgress });
      this.ensureWorker().postMessage(make(id), options.transfer ?? []);
    });
  }

  /** Ends the worker: every request waiting resolves as Ended (reason null). */
  cancel(): void {
    this.end(null);
  }

  private end(reason: string | null): void {
    this.worker?.terminate();
    this.worker = null;
    const waiting = [...this.pending.values()];
    this.pending.clear();
    for (const p of waiting) p.resolve({ type: 'ended', reason });
  }

  private ensureWorker(): Worker {
    if (this.worker) return this.worker;
    const w = this.spawn();
    w.addEventListener('message', (ev: MessageEvent<From>) => this.onMessage(ev.data));
    // A worker that failed answers nothing more: the next request starts a fresh one.
    w.addEventListener('error', (ev) => {
      if (this.worker === w) this.end(ev.message || 'unknown error');
    });
    this.worker = w;
    return w;
  }

  private onMessage(m: From): void {
    const p = this.pending.get(m.id);
    if (!p) return;
    if (m.type === 'progress') {
      const { done, total } = m as unknown as Progress;
      p.onProgress?.({ done, total });
      return;
    }
    this.pending.delete(m.id);
    p.resolve(m);
  }
}
