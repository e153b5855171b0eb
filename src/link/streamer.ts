/**
 * The streamer: sends a MotionPlan to the firmware as timed setpoints (docs/protocol.md 5.1-5.2).
 *
 *   $P <period ms>                       once: the duration of every following S line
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
 * the run is active (streaming or draining) a silence watch on the session's clock checks the time
 * of the last byte received (any byte: a noisy but live board keeps answering the status polls,
 * even when its lines fail their CRC, and must keep its run). Past half the limit the watch asks
 * for a status report itself; after `silenceMs` of nothing at all the run ends with a message
 * saying so, and the session is abandoned: the stop byte is sent (it cannot hurt a live board and
 * stops a half-alive one) and no line after it, and the link reports itself closed, so the page
 * shows it disconnected with that message.
 *
 * Everything is validated before the first byte is sent: a plan with a bad period or a setpoint
 * outside the board's limits sends nothing.
 */
import type { MotionPlan, RunOptions, RunResult } from '../connection/types';
import type { LineReply, ProtocolSession } from './session';
import { LinkError } from './session';
import { commandBody, period, setpoint, type StatusReport } from '../protocol';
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
  /** Lines in the session beyond the last reply (default 8). */
  readonly window?: number;
  /** After the last ok, wait at most the plan's remaining time plus this for the queue to drain. */
  readonly drainSlackMs?: number;
  /** No byte from the board for this long ends the run (default: the session's `silenceMs`). */
  readonly silenceMs?: number;
  readonly now?: () => number;
}

export const PERIOD_MS_RANGE = [5, 1000] as const;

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
    periodMs < PERIOD_MS_RANGE[0] ||
    periodMs > PERIOD_MS_RANGE[1]
  )
    return `the plan's period must be a whole number of milliseconds from ${PERIOD_MS_RANGE[0]} to ${PERIOD_MS_RANGE[1]}, got ${ms} ms`;
  if (plan.setpoints.length === 0) return 'the plan has no setpoints';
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
  const now = ctx.now ?? (() => Date.now());

  /** Tags this stream's lines in the session, so cancelling drops only them. */
  const owner = {};
  let acked = 0;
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
  const onUser = () => end('cancelled');
  ctx.stop.addEventListener('abort', onStop);
  options.signal?.addEventListener('abort', onUser);
  if (ctx.stop.aborted) onStop();
  if (options.signal?.aborted) onUser();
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

  // The silence watch (see the header). Time counts from the last byte or the run's start,
  // whichever is later. Past half the limit each check also asks for a status report itself
  // (`\n?`), in case noise swallowed the polls: a live board then gets several more chances to
  // answer, a dead one changes nothing. A check that runs far later than asked means this page
  // itself was stalled (a busy main thread, a throttled background tab): bytes may be waiting
  // undelivered, so the count restarts there instead of blaming the board.
  const clock = session.clock;
  const silenceMs = ctx.silenceMs ?? session.silenceMs;
  const tickMs = Math.max(20, Math.min(250, silenceMs / 8));
  let quietFrom = clock.now();
  let lastCheck = quietFrom;
  let watch: unknown = null;
  const check = () => {
    watch = null;
    if (ended !== null) return;
    const t = clock.now();
    if (t - lastCheck > tickMs + silenceMs / 2) quietFrom = t;
    lastCheck = t;
    const quiet = t - Math.max(session.lastByteAt, quietFrom);
    if (quiet >= silenceMs) {
      const reason =
        `the board stopped answering: nothing was received from it for ${(quiet / 1000).toFixed(1)} s during the move. ` +
        'The move was abandoned and a stop was sent; check the USB cable and the board’s power, then connect again (that resets the board)';
      end(reason);
      session.abandon(reason);
      return;
    }
    if (quiet >= silenceMs / 2) session.probe();
    watch = clock.setTimeout(check, tickMs);
  };
  if (silenceMs > 0 && ended === null) watch = clock.setTimeout(check, tickMs);

  try {
    const p = await session.send(commandBody(period(periodMs)), owner).catch((e: unknown) => {
      failed(e);
      return null;
    });
    if (p && !p.ok) end(`the board refused the stream period: ${errText(p)}`);
    let sent = 0;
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
        session.send(lines[i]!, owner).then(onReply(i), (e: unknown) => {
          failed(e);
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
  } finally {
    if (watch !== null) clock.clearTimeout(watch);
    ctx.stop.removeEventListener('abort', onStop);
    options.signal?.removeEventListener('abort', onUser);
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
