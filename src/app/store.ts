/**
 * A tiny typed state store: one immutable state value, shallow patches, synchronous listeners.
 *
 * Pure (no DOM): the page keeps its one AppState here, and the views and panels subscribe.
 * Listeners run after every change, in subscription order, with the new and the previous state,
 * so a listener can compare fields (`s.plan !== prev.plan`) and redraw only what changed.
 */
export type Listener<S> = (state: S, prev: S) => void;

export interface Store<S extends object> {
  /** The current state (treat it as read-only; change it with set()). */
  get(): S;
  /** Shallow-merge a patch (or the patch a function returns); listeners run if any field changed. */
  set(patch: Partial<S> | ((state: S) => Partial<S>)): void;
  /** Listen to changes; returns the unsubscribe function. */
  subscribe(listener: Listener<S>): () => void;
}

export function createStore<S extends object>(initial: S): Store<S> {
  let state = initial;
  const listeners = new Set<Listener<S>>();
  return {
    get: () => state,
    set(patch) {
      const p = typeof patch === 'function' ? patch(state) : patch;
      let changed = false;
      for (const k of Object.keys(p) as (keyof S)[]) {
        if (!Object.is(p[k], state[k])) {
          changed = true;
          break;
        }
      }
      if (!changed) return;
      const prev = state;
      state = { ...state, ...p };
      for (const l of [...listeners]) l(state, prev);
    },
    subscribe(listener) {
      listeners.add(listener);
      return () => {
        listeners.delete(listener);
      };
    },
  };
}
