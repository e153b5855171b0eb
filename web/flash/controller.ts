/**
 * Installing a program on a board from the page: one flash at a time, over any board that gives a
 * raw port and a reset (a FlashTarget: the Virtual Arduino, a Web Serial port), through
 * src/flash's flashImage, with its state for a view to show. No DOM here (web/flash/panel.ts is
 * the view), so the Web Serial panel can reuse it as is.
 */
import type { FlashFailure, FlashProgress, FlashReport, FlashResult } from '../../src/flash';
import { realClock, within, type Clock } from '../../src/clock';
import type { ByteTransport } from '../../src/link/transport';

/** A board the page can flash. */
export interface FlashTarget {
  /** The board in words for messages ("the Virtual Arduino", "the board on the USB cable"). */
  readonly label: string;
  /**
   * Opens the board's port for the flasher alone (the page's own link must let go of it first).
   * Opening a Mega's port resets it, as `reset` does.
   */
  open(): Promise<ByteTransport>;
  /** Resets the board into its bootloader (a DTR pulse). */
  reset(): Promise<void>;
  /** The clock the flasher's timeouts run on (default: the wall clock). */
  readonly clock?: Clock;
  /** The latency allowance per exchange on that clock (default flashImage's 50 ms). */
  readonly slackMs?: number;
  /**
   * After the flash, whatever its outcome (the transport is already closed): reconnect, say.
   * What it resolves with is added to the result's message ("Connected: Arm3R 0.1.0 ...").
   */
  finish?(result: FlashResult, job: FlashJob): Promise<string | undefined>;
}

/** What is being installed, for messages: "Arm3R firmware 0.1.0", "blink.hex". */
export interface FlashJob {
  readonly name: string;
  readonly image: string | Uint8Array;
  /** Whether it is Arm3R's own firmware (the page connects to it afterwards). */
  readonly arm3r: boolean;
}

/**
 * What the flasher said on the way that is not a failure (a port that cannot reset the board, so
 * it carries on without resets), kept on every later state of the same install so a view can show
 * it to the end.
 */
interface Noticed {
  readonly notice?: string;
}

export type FlashState =
  | { readonly kind: 'idle' }
  | ({ readonly kind: 'running'; readonly job: FlashJob; readonly progress: FlashProgress | null } & Noticed)
  | ({
      readonly kind: 'done';
      readonly job: FlashJob;
      readonly report: FlashReport;
      /** What the target said after (the banner it connected to, or why it could not). */
      readonly note?: string;
    } & Noticed)
  | ({ readonly kind: 'failed'; readonly job: FlashJob; readonly failure: FlashFailure } & Noticed);

/** How long closing the port after a flash may take (wall clock). */
const CLOSE_MS = 2000;

export class FlashController {
  private state_: FlashState = { kind: 'idle' };
  private readonly listeners = new Set<(s: FlashState) => void>();
  private abort: AbortController | null = null;

  get state(): FlashState {
    return this.state_;
  }

  get busy(): boolean {
    return this.state_.kind === 'running';
  }

  subscribe(fn: (s: FlashState) => void): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  private set(s: FlashState): void {
    this.state_ = s;
    for (const l of [...this.listeners]) l(s);
  }

  /** Flashes `job` onto `target`; resolves with the result (also the controller's state). */
  async install(target: FlashTarget, job: FlashJob): Promise<FlashResult> {
    // The flasher is fetched with the first install: most visits never flash, so it stays out of
    // the page's first load.
    const { ATMEGA2560, flashImage, imageBytes } = await import('../../src/flash');
    if (this.busy) throw new Error('A flash is already running: wait for it or cancel it.');
    // A file that is not an image is refused before the board is touched.
    const bytes = imageBytes(job.image, ATMEGA2560);
    if (!(bytes instanceof Uint8Array)) {
      this.set({ kind: 'failed', job, failure: bytes });
      return { ok: false, failure: bytes };
    }
    const abort = new AbortController();
    this.abort = abort;
    let notice: Noticed = {};
    let progress: FlashProgress | null = null;
    this.set({ kind: 'running', job, progress });
    let result: FlashResult;
    let transport: ByteTransport | null = null;
    try {
      transport = await target.open();
      result = await flashImage(transport, bytes, {
        signal: abort.signal,
        reset: () => target.reset(),
        ...(target.clock ? { clock: target.clock } : {}),
        ...(target.slackMs !== undefined ? { slackMs: target.slackMs } : {}),
        onProgress: (p) => {
          progress = p;
          this.set({ kind: 'running', job, progress, ...notice });
        },
        onNotice: (message) => {
          notice = { notice: message };
          this.set({ kind: 'running', job, progress, ...notice });
        },
      });
    } catch (e) {
      result = {
        ok: false,
        failure: {
          kind: 'unplugged',
          message: `Could not use ${target.label}: ${e instanceof Error ? e.message : String(e)}`,
        },
      };
    } finally {
      this.abort = null;
      // Bounded: a wedged port (a write that never finished) may never close either.
      if (transport) await within(realClock, CLOSE_MS, transport.close()).catch(() => undefined);
    }
    const note = await target
      .finish?.(result, job)
      .catch((e: unknown) => (e instanceof Error ? e.message : String(e)));
    this.set(
      result.ok
        ? { kind: 'done', job, report: result.report, ...(note ? { note } : {}), ...notice }
        : { kind: 'failed', job, failure: result.failure, ...notice },
    );
    return result;
  }

  /** Stops the flash under way (it ends with a `cancelled` failure). */
  cancel(): void {
    this.abort?.abort();
  }
}
