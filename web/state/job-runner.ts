/**
 * Runs one job's action on a Connection and says how it ended: a stream through Connection.run
 * (with its progress), a slew through moveTo (ended when the link reports itself idle at the
 * target), or the pen (ended when the link reports it). Only the App calls this (web/state/app.ts): it owns the job's state.
 */
import type { JointVector } from '../../src/arm';
import type { JobAction } from '../../src/app/job';
import type { Connection, LinkStatus, RunProgress } from '../../src/connection/types';

export interface ActionEnd {
  readonly completed: boolean;
  readonly reason: string | null;
}

/** The commanded angles count as at the target within this (rad): the wire's 0.01 deg, rounded. */
const ARRIVED_RAD = 2e-4;

const messageOf = (e: unknown) => (e instanceof Error ? e.message : String(e));

export async function runAction(
  c: Connection,
  action: JobAction,
  signal: AbortSignal,
  onProgress: (p: RunProgress) => void,
): Promise<ActionEnd> {
  try {
    switch (action.type) {
      case 'stream': {
        const r = await c.run(action.plan, { signal, onProgress });
        return { completed: r.completed, reason: r.reason };
      }
      case 'slew':
        await c.moveTo(action.q);
        return await until(
          c,
          (s) => s.state === 'idle' && s.commanded !== null && near(s.commanded, action.q),
          signal,
        );
      case 'pen':
        // Done when the link reports the pen there and itself idle: a board queues the pen change
        // as a setpoint that lasts the pen's settle time (Run, then Idle in a later status report),
        // and refuses a stream's period while it is not idle.
        await c.setPen(action.pen);
        return await until(c, (s) => s.pen === action.pen && s.state === 'idle', signal);
    }
  } catch (e) {
    return { completed: false, reason: messageOf(e) };
  }
}

/** Why a slew cannot go on in this link state, or null while it can. */
function slewEnded(s: LinkStatus): string | null {
  switch (s.state) {
    case 'stopped':
      return 'stopped (e-stop)';
    case 'fault':
      return s.message ?? 'the board reports a fault';
    case 'disconnected':
      return s.message ?? 'the link closed';
    default:
      return null;
  }
}

const near = (a: JointVector, b: JointVector) => a.every((v, j) => Math.abs(v - b[j]!) <= ARRIVED_RAD);

/** Resolves when the link's status is `there`, or says why it will not get there. */
function until(c: Connection, there: (s: LinkStatus) => boolean, signal: AbortSignal): Promise<ActionEnd> {
  return new Promise((resolve) => {
    let unsubscribe = () => {};
    const finish = (end: ActionEnd) => {
      unsubscribe();
      signal.removeEventListener('abort', onAbort);
      resolve(end);
    };
    const check = (s: LinkStatus) => {
      const why = slewEnded(s);
      if (why) finish({ completed: false, reason: why });
      else if (there(s)) finish({ completed: true, reason: null });
    };
    const onAbort = () => finish({ completed: false, reason: 'cancelled' });
    if (signal.aborted) return onAbort();
    signal.addEventListener('abort', onAbort);
    unsubscribe = c.subscribe(check);
    check(c.status());
  });
}
