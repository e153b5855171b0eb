/**
 * `window.__arm3r`, the page's read-only hook for the e2e tests (installed only in the e2e build,
 * see ./index.ts): { ready, state(), frames(), resetFrames(), toScreen(x, y) }. state() returns a
 * plain snapshot in degrees and cm; frames() the script time (ms, performance.now()) of each
 * recent animation frame's work -- link status, drag re-solve and re-plan, plots (drawn
 * synchronously) and both views -- with whether it handled a drag or played; toScreen(x, y) the
 * top view's canvas pixel for a point in cm.
 */
import type { App } from '../state/app';
import type { View2D } from '../views/view2d';
import { snapshot } from './snapshot';

import type { FrameRecord } from '../main';

export type { FrameRecord };

export interface AppHookDeps {
  readonly app: App;
  readonly view2d: View2D;
  /** The frame loop's log of recent frames (main.ts keeps it; the hook reads and clears it). */
  readonly frames: FrameRecord[];
  /** Whether the page has finished starting (the simulated arm connected, the first plan drawn). */
  readonly ready: () => boolean;
}

declare global {
  interface Window {
    __arm3r?: {
      readonly ready: boolean;
      state(): ReturnType<typeof snapshot>;
      frames(): FrameRecord[];
      resetFrames(): void;
      toScreen(x: number, y: number): { px: number; py: number };
    };
  }
}

export function installAppHook({ app, view2d, frames, ready }: AppHookDeps): void {
  window.__arm3r = Object.freeze({
    get ready() {
      return ready();
    },
    state: () => snapshot(app.state),
    frames: () => frames.slice(),
    resetFrames: () => {
      frames.length = 0;
    },
    toScreen: (x: number, y: number) => view2d.toScreen(x, y),
  });
}
