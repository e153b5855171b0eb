/**
 * `arm3r.on(event, fn)`: the scripting API's events, read from the App's store (one subscription
 * for all listeners). connection: the link or its state changed; motion: the joints moved (the
 * store applies the link's status once a frame, so at most once per frame); progress: the job's
 * progress or phase changed; estop: the E-STOP latched or was cleared.
 *
 * Bounded: at most MAX_LISTENERS per event. A listener that throws is reported in the page's
 * alert bar and stays subscribed; it does not stop the others.
 */
import type { App, AppState } from '../state/app';
import type * as Api from '../public/arm3r-api';
import { connectionState, jobState, toJoints, toPose } from './state';
import { ApiArgumentError } from './args';
import { ESTOP_MESSAGE } from '../../src/connection/types';

export const EVENT_NAMES: readonly Api.EventName[] = Object.freeze([
  'connection',
  'motion',
  'progress',
  'estop',
]);
export const MAX_LISTENERS = 100;

type AnyListener = (e: unknown) => void;

/** What each event says, from the new and the previous state (null: nothing to say). */
const EMIT: { [E in Api.EventName]: (app: App, s: AppState, prev: AppState) => Api.Events[E] | null } = {
  connection: (app, s, prev) =>
    s.connectionId !== prev.connectionId ||
    s.link.state !== prev.link.state ||
    s.link.message !== prev.link.message
      ? connectionState(app, s.link)
      : null,
  motion: (app, s, prev) =>
    s.q !== prev.q || s.commanded !== prev.commanded
      ? {
          joints: toJoints(s.q),
          commanded: s.commanded ? toJoints(s.commanded) : null,
          pose: toPose(s.arm, s.q),
        }
      : null,
  progress: (_app, s, prev) => (s.job && s.job !== prev.job ? jobState(s.job) : null),
  estop: (_app, s, prev) => {
    const on = s.link.state === 'stopped';
    // The E-STOP's words (the same the call it stopped rejects with), whatever the link said last.
    return on !== (prev.link.state === 'stopped') ? { on, message: on ? ESTOP_MESSAGE : null } : null;
  },
};

export class ApiEvents {
  private readonly listeners = new Map<Api.EventName, Set<AnyListener>>(
    EVENT_NAMES.map((n) => [n, new Set()]),
  );
  private unsubscribe: (() => void) | null = null;

  constructor(private readonly app: App) {}

  on<E extends Api.EventName>(event: E, fn: (e: Api.Events[E]) => void): () => void {
    const set = this.listeners.get(event);
    if (!set)
      throw new ApiArgumentError(
        `on: event must be one of ${EVENT_NAMES.join(', ')}, got ${JSON.stringify(String(event)).slice(0, 40)}`,
      );
    if (typeof fn !== 'function') throw new ApiArgumentError(`on: fn must be a function, got ${typeof fn}`);
    if (set.size >= MAX_LISTENERS)
      throw new ApiArgumentError(
        `on: ${event} has ${MAX_LISTENERS} listeners already, the most allowed; call the function on() returned to remove one`,
      );
    const l = fn as AnyListener;
    set.add(l);
    this.unsubscribe ??= this.app.store.subscribe((s, prev) => this.emit(s, prev));
    return () => {
      set.delete(l);
    };
  }

  private emit(s: AppState, prev: AppState): void {
    for (const name of EVENT_NAMES) {
      const set = this.listeners.get(name)!;
      if (set.size === 0) continue;
      const e = EMIT[name](this.app, s, prev);
      if (e === null) continue;
      for (const l of [...set]) {
        try {
          l(e);
        } catch (err) {
          this.app.reportError(
            `A script's arm3r.on('${name}') listener failed: ${err instanceof Error ? err.message : String(err)}`,
          );
        }
      }
    }
  }
}
