/**
 * What a serial link shows (LinkStatus), from what it knows: its phase, the board's last status
 * report and what the host did since that the board has not reported yet.
 */
import type { FirmwareInfo, LinkState, LinkStatus } from '../connection/types';
import type { StatusReport } from '../protocol';
import { jointsFromWire } from './units';

const STATE: Record<StatusReport['state'], LinkState> = {
  Idle: 'idle',
  Run: 'moving',
  Hold: 'hold',
  Stop: 'stopped',
  Alarm: 'fault',
};

export interface LinkFacts {
  readonly phase: 'disconnected' | 'connecting' | 'ready';
  readonly report: StatusReport | null;
  /** The host reset the board and its banner has not come (shown as 'connecting'). */
  readonly resetting: boolean;
  /**
   * What the host did that the board has not reported yet: 'stopped' (E-STOP sent), 'moving' (a
   * stream is on: a board that runs its queue dry mid-stream reports Idle). Hold, Stop and
   * Alarm from the board still win.
   */
  readonly localState: LinkState | null;
  readonly firmware: FirmwareInfo | null;
  readonly message: string | null;
  /** The servos as last switched, until the board's next report (null: its word). */
  readonly servos: boolean | null;
  readonly calibrationUnsaved: boolean;
}

export function linkStatusOf(f: LinkFacts): LinkStatus {
  const rep = f.phase === 'ready' ? f.report : null;
  let state: LinkState = f.phase === 'ready' ? (rep ? STATE[rep.state] : 'idle') : f.phase;
  if (f.phase === 'ready' && f.resetting) state = 'connecting';
  if (f.phase === 'ready' && f.localState && (state === 'idle' || state === 'moving')) state = f.localState;
  return {
    state,
    commanded: rep ? jointsFromWire(rep.c) : null,
    measured: rep ? jointsFromWire(rep.f) : null,
    pen: f.report?.pen === 1 ? 'down' : 'up',
    queueFree: rep ? rep.q : null,
    firmware: f.phase === 'disconnected' ? null : f.firmware,
    message: f.message,
    ...(f.phase === 'ready'
      ? { servosEnabled: f.servos ?? rep?.enabled ?? true, calibrationUnsaved: f.calibrationUnsaved }
      : {}),
  };
}
