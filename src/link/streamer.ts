/**
 * The streamer: sends a MotionPlan to the firmware as timed setpoints (docs/protocol.md 5.1-5.2).
 *
 *   $P                                   asks the board's stream period (a query: taken at any time)
 *   $P <period ms>                       only when it differs, once the board is idle (setPeriod)
 *   S <a1> <a2> <a3> <pen>               one per setpoint, angles in 0.01 degree
 *
 * The firmware's 32-slot queue does the timing: it executes one setpoint per period, and a line
 * that finds the queue full waits unanswered, so the host simply keeps lines flowing within the
 * session's byte count (<= 128 unanswered bytes) and at most `window` lines ahead of the replies.
 * Every reply is handled: `ok` counts a setpoint acknowledged (its `Q` tells how many are still
 * queued, hence how many were executed), a transmission error is resent by the session, a command
 * error (a limit, a latched stop) ends the stream with the firmware's own words. E-stop, the abort
 * signal, unplugging and a board reset end it too; the result says why, with the line statistics.
 *
 * A board that stops answering while the port stays open (firmware hung, USB-serial adapter stuck,
 * TX wire off) would leave the run waiting for replies or for the Idle report forever. So while
 * the run is active (streaming or draining) it is under the session's silence watch
 * (`session.watchRun`), which checks the time of the last byte received (any byte: a noisy but
 * live board keeps answering the status polls, even when its lines fail their CRC, and must keep
 * its run). Past half the limit the watch asks for a status report itself; after `silenceMs` of
 * nothing at all the run ends with a message saying so, and the session is abandoned: the stop
 * byte is sent (it cannot hurt a live board and stops a half-alive one) and no line after it, and
 * the link reports itself closed, so the page shows it disconnected with that message.
 *
 * The user's abort (`options.signal`) of a run that has setpoints on the board, and its
 * replacement by a new move (`replace`), drop the lines not yet sent and then send the cancel byte (0x18, docs/protocol.md 4): the firmware drops its queue
 * and the lines still in its receive buffer (answered `error:30`), and holds where the arm is,
 * without latching. The run resolves once every line it wrote is answered and a status report
 * after the cancel shows the board Idle with its queue empty (the firmware answers the cancel with
 * one), or after `cancelWaitMs`, saying the board did not confirm. The cancel is sent again if a
 * report after it still shows the board running (a cancel byte lost to noise). An e-stop, a close
 * or a reset (`stop`) never sends it: the e-stop is `^`, and it latches.
 *
 * Everything is validated before the first byte is sent: a plan with a bad period or a setpoint
 * outside the board's limits sends nothing.
 */
import type { MotionPlan, RunOptions, RunResult } from '../connection/types';
import type { LineReply, ProtocolSession } from './session';
import { LinkError } from './session';
import {
  commandBody,
  parsePeriodData,
  period,
  PERIOD_MS,
  REALTIME,
  setpoint,
  type StatusReport,
} from '../protocol';
import { checkWireJoints, jointsToWire, type WireLimit } from './units';

export interface StreamContext {
  readonly session: ProtocolSession;
  readonly limits: readonly WireLimit[];
  /** The firmware's queue size (`queue=` in the banner). */
  readonly queueSize: number;
  /** Subscribe to status reports; returns the unsubscribe function. */
  readonly onStatus: (listener: (s: StatusReport) => void) => () => void;
  /** Aborted by the connection: e-stop, close, board reset (reason as the abort reason string). */
  readonly stop: AbortSignal;
  /**
   * Aborted by the connection when a new move (`moveTo`, `setPen`, another run) replaces this
   * one: as the user's abort, the setpoints already on the board are cancelled there (the cancel
   * byte) and the run resolves once the board has confirmed, so the new move starts from rest
   * instead of after the old stream's queue. The abort reason string is the run's reason.
   */
  readonly replace?: AbortSignal;
  /** Lines in the session beyond the last reply (default 8). */
  readonly window?: number;
  /** After the last ok, wait at most the plan's remaining time plus this for the queue to drain. */
  readonly drainSlackMs?: number;
  /**
   * After the cancel byte, wait at most this long (session clock) for the board to report itself
   * Idle with an empty queue (default 1000 ms). The firmware acts on the byte within about a
   * millisecond and answers it with a status report; the lines it still holds are answered within
   * a few ms each. A second is five status polls, room for a cancel or report lost to noise.
   */
  readonly cancelWaitMs?: number;
}

/**
 * How long a stream that must change the period waits for the board to be idle (after a pen move:
 * its settle time, at most 5 s), ms.
 */
export const PERIOD_BUSY_MS = 6000;
/** How often it asks for a status report meanwhile (the session sends one `?` at a time), ms. */
const PERIOD_RETRY_MS = 50;

/**
 * The longest stream, s: one hour, a lesson. The page's longest single stream is a writing job
 * (30 minutes, src/writing/limits.ts); a single move is at most 300 s. The lines are built before
 * the first byte is sent, so this also bounds their memory: at the shortest period (5 ms) an hour
 * is 720,001 lines of about 30 bytes.
 */
export const MAX_STREAM_S = 3600;

/** The `$P` and `S` lines for a plan, or the reason it cannot be sent. */
export function planLines(
  plan: MotionPlan,
  limits: readonly WireLimit[],
): { lines: string[]; periodMs: number } | string {
  const ms = plan.periodS * 1000;
  const periodMs = Math.round(ms);
  if (
    !Number.isFinite(ms) ||
    Math.abs(ms - periodMs) > 1e-6 ||
    periodMs < PERIOD_MS[0] ||
    periodMs > PERIOD_MS[1]
  )
    return `the plan's period must be a whole number of milliseconds from ${PERIOD_MS[0]} to ${PERIOD_MS[1]}, got ${ms} ms`;
  if (plan.setpoints.length === 0) return 'the plan has no setpoints';
  // Setpoint k runs at k periods: checked before any line is built.
  const lasts = (plan.setpoints.length - 1) * periodMs;
  if (lasts > MAX_STREAM_S * 1000)
    return `the plan would stream for ${+(lasts / 1000).toFixed(2)} s (${plan.setpoints.length} setpoints at ${periodMs} ms); a stream may last at most ${MAX_STREAM_S} s (one hour)`;
  const lines: string[] = [];
  for (const [i, sp] of plan.setpoints.entries()) {
    const a = jointsToWire(sp.q);
    const bad = checkWireJoints(a, limits, `setpoint ${i}`);
    if (bad) return bad;
    if (sp.pen !== 'up' && sp.pen !== 'down')
      return `setpoint ${i}: pen must be "up" or "down", got ${String(sp.pen)}`;
    lines.push(commandBody(setpoint(a, sp.pen === 'down')));
  }
  return { lines, periodMs };
}

export async function streamPlan(
  ctx: StreamContext,
  plan: MotionPlan,
  options: RunOptions = {},
): Promise<RunResult> {
  const { session } = ctx;
  const base = { ...session.stats };
  const stats = () => ({
    linesSent: session.stats.linesSent - base.linesSent,
    rejected: session.stats.rejected - base.rejected,
    resent: session.stats.resent - base.resent,
  });
  const prepared = planLines(plan, ctx.limits);
  if (typeof prepared === 'string') return { completed: false, reason: prepared, stats: stats() };
  const { lines, periodMs } = prepared;
  const total = lines.length;
  const window = ctx.window ?? 8;
  // One time base: the session's clock (the board's in a simulation, the wall's on a real line).
  const now = () => session.clock.now();

  /** Tags this stream's lines in the session, so cancelling drops only them. */
  const owner = {};
  let acked = 0;
  let sent = 0;
  /** Setpoint lines handed to the session and not yet answered (or failed). */
  let unsettled = 0;
  let queueFree = ctx.queueSize;
  let ended: string | null = null;
  let wake: (() => void) | null = null;
  const poke = () => {
    const w = wake;
    wake = null;
    w?.();
  };
  const end = (reason: string) => {
    if (ended === null) ended = reason;
    poke();
  };
  const abortReason = (s: AbortSignal) => (typeof s.reason === 'string' ? s.reason : 'cancelled');
  const onStop = () => end(abortReason(ctx.stop));
  let userAborted = false;
  const cancelled = (reason: string) => {
    if (ended === null) userAborted = true;
    end(reason);
  };
  const onUser = () => cancelled('cancelled');
  const onReplace = () => cancelled(ctx.replace ? abortReason(ctx.replace) : 'replaced');
  ctx.stop.addEventListener('abort', onStop);
  options.signal?.addEventListener('abort', onUser);
  ctx.replace?.addEventListener('abort', onReplace);
  if (ctx.stop.aborted) onStop();
  if (options.signal?.aborted) onUser();
  if (ctx.replace?.aborted) onReplace();
  const seen: { status: StatusReport | null } = { status: null };
  const latest = (): StatusReport | null => seen.status;
  const unsubscribe = ctx.onStatus((s) => {
    seen.status = s;
    if (s.state === 'Stop') end('stopped (e-stop)');
    else if (s.state === 'Alarm') end(`the board raised alarm ${s.alarm} and holds still`);
    poke();
  });
  const progress = () =>
    options.onProgress?.({ sent: acked, done: Math.max(0, acked - (ctx.queueSize - queueFree)), total });
  const failed = (e: unknown) => {
    if (e instanceof LinkError) {
      if (e.kind === 'reset')
        end('the board reset in the middle of the move (its banner arrived again); the stream was aborted');
      else if (e.kind === 'closed') end(`the link closed: ${e.message}`);
      else if (e.kind !== 'cancelled') end(e.message);
    } else end(e instanceof Error ? e.message : String(e));
  };
  const waitChange = () => new Promise<void>((r) => (wake = r));

  /**
   * Sends the cancel byte and waits until the board confirms (see the header). Returns null when
   * it did (or the run was taken over: stop, close, reset, a latched stop or alarm), else what
   * went wrong.
   */
  const cancelOnBoard = async (): Promise<string | null> => {
    const limit = ctx.cancelWaitMs ?? 1000;
    const t0 = session.clock.now();
    let lastCancel = t0;
    seen.status = null;
    session.realtime(REALTIME.cancel);
    const timer = session.clock.setTimeout(poke, limit);
    try {
      for (;;) {
        if (ctx.stop.aborted || !session.isOpen) return null;
        const s = latest();
        if (s && (s.state === 'Stop' || s.state === 'Alarm')) return null;
        if (unsettled === 0 && s && s.state === 'Idle' && s.q >= ctx.queueSize) return null;
        const t = session.clock.now();
        if (t - t0 >= limit)
          return (
            `the board did not report itself idle within ${(limit / 1000).toFixed(1)} s of the cancel byte; ` +
            'if the arm still moves, press E-STOP'
          );
        if (s && s.state !== 'Idle' && t - lastCancel >= 200) {
          // A report taken after the cancel and still running: the byte was lost. Again.
          seen.status = null;
          lastCancel = t;
          session.realtime(REALTIME.cancel);
        }
        await waitChange();
      }
    } finally {
      session.clock.clearTimeout(timer);
    }
  };

  /**
   * `$P` is a setting, which the firmware takes only when idle: its queue empty and the arm at its
   * target. Refused (`error:27 busy`), it would stay on the board as its last error, shown on its
   * LCD (`E27`) until the board restarts, so the period is never set blind (see setPeriod).
   * Waits until a status report taken after now shows the board Idle with its queue empty, asking
   * for one at once and every PERIOD_RETRY_MS (the session sends a `?` only when none is
   * outstanding), at most PERIOD_BUSY_MS. Null when it is idle or the run ended, else why not.
   */
  const waitIdle = async (): Promise<string | null> => {
    const t0 = session.clock.now();
    seen.status = null;
    session.poll();
    for (;;) {
      if (ended !== null) return null;
      const s = latest();
      if (s && s.state === 'Idle' && s.q >= ctx.queueSize) return null;
      if (session.clock.now() - t0 >= PERIOD_BUSY_MS)
        return (
          `the board was still busy (${s ? `${s.state}, ${ctx.queueSize - s.q} setpoints queued` : 'no status report'}) ` +
          `after ${PERIOD_BUSY_MS / 1000} s, so the stream period could not be set`
        );
      const timer = session.clock.setTimeout(() => {
        session.poll();
        poke();
      }, PERIOD_RETRY_MS);
      await waitChange();
      session.clock.clearTimeout(timer);
    }
  };

  /**
   * Sets the stream period without ever provoking an error on the board: first asks it (`$P`
   * alone is a query, answered at any time); when it is already the plan's (every run of a page
   * uses one period), nothing is set. Otherwise waits until the board is idle (waitIdle: a pen
   * move just before is a queued setpoint lasting the pen's settle time, at most 5 s, `$C 4`),
   * then sets it.
   */
  const setPeriod = async (): Promise<void> => {
    const line = async (body: string): Promise<LineReply | null> => {
      const r = await session.send(body, owner).catch((e: unknown) => {
        failed(e);
        return null;
      });
      if (r && !r.ok && ended === null) end(`the board refused “${body}”: ${errText(r)}`);
      return r?.ok && ended === null ? r : null;
    };
    const asked = await line(commandBody(period()));
    if (!asked) return;
    if (asked.data.some((d) => parsePeriodData(d) === periodMs)) return;
    const busy = await waitIdle();
    if (busy !== null) return end(busy);
    if (ended === null) await line(commandBody(period(periodMs)));
  };

  // The silence watch (see the header): the session's, with this run's reason.
  const unwatch = ended === null ? session.watchRun(end) : () => undefined;

  try {
    await setPeriod();
    const onReply = (i: number) => (r: LineReply) => {
      if (r.ok) {
        acked++;
        if (r.reply.kind === 'ok' && !r.inferred) queueFree = r.reply.q;
        progress();
      } else end(`setpoint ${i} was refused: ${errText(r)}`);
      poke();
    };
    while (ended === null && acked < total) {
      while (ended === null && sent < total && sent - acked < window) {
        const i = sent++;
        unsettled++;
        session
          .send(lines[i]!, owner)
          .then(onReply(i), (e: unknown) => {
            failed(e);
          })
          .finally(() => {
            unsettled--;
            poke();
          });
      }
      if (ended === null && acked < total) await waitChange();
    }
    // Every setpoint is queued; wait until the firmware has executed them.
    if (ended === null) {
      const slack = ctx.drainSlackMs ?? 2000;
      let deadline = now() + (ctx.queueSize - queueFree + 1) * periodMs + slack;
      // Status reports (5 Hz) wake this loop; so do stop, close, reset and the silence watch. A
      // board that stops answering is caught by the watch: no timer checks this deadline, which
      // an Idle report merely late on a noisy line must not trip. Only a report taken after the
      // last ok counts (an earlier one may show a queue that ran dry mid-stream).
      seen.status = null;
      for (;;) {
        const s = latest();
        if (ended !== null) break;
        if (s && s.state === 'Idle' && s.q >= ctx.queueSize) break;
        // A feed hold stops the stream's clock: the deadline moves with it.
        if (s && s.state === 'Hold') deadline = now() + (ctx.queueSize - s.q + 1) * periodMs + slack;
        if (now() > deadline) {
          end('the board did not report the move finished in time');
          break;
        }
        await waitChange();
        const st = latest();
        if (st) {
          queueFree = st.q;
          progress();
        }
      }
    }
    // The user's abort: what is already on the board is cancelled there too (see the header).
    if (userAborted && !ctx.stop.aborted && session.isOpen) {
      const dropped = session.cancelUnsent('cancelled', owner);
      if (sent - dropped > 0) {
        const unconfirmed = await cancelOnBoard();
        if (unconfirmed) ended = `${ended ?? 'cancelled'}, but ${unconfirmed}`;
      }
    }
  } finally {
    unwatch();
    ctx.stop.removeEventListener('abort', onStop);
    options.signal?.removeEventListener('abort', onUser);
    ctx.replace?.removeEventListener('abort', onReplace);
    unsubscribe();
    if (ended !== null) session.cancelUnsent(ended, owner);
  }
  if (ended === null) {
    options.onProgress?.({ sent: total, done: total, total });
    return { completed: true, reason: null, stats: stats() };
  }
  return { completed: false, reason: ended, stats: stats() };
}

function errText(r: LineReply): string {
  return r.reply.kind === 'error' ? `error:${r.reply.code} ${r.reply.text}` : 'ok';
}
