/**
 * `window.__arm3rWriting`, the Writing panel's read-only hook for the e2e tests (installed only
 * by the e2e build's entry, ./entry.ts): the ink (cm: commanded and measured), the planned job's
 * strokes, its plan's size and whether the planner is busy, read from the panel's view
 * (web/panels/writing.ts's WritingPanelView).
 */
import type { App } from '../state/app';
import type { WritingPanelView } from '../panels/writing';

const runs = (r: readonly (readonly { x: number; y: number }[])[]) => r.map((l) => l.map((p) => [p.x, p.y]));

export function installWritingHook(app: App, view: WritingPanelView): void {
  (window as unknown as { __arm3rWriting?: unknown }).__arm3rWriting = Object.freeze({
    ink: () => runs(app.state.ink.commanded),
    measuredInk: () => runs(app.state.ink.measured),
    strokes: () => view.build()?.strokes.map((s) => s.points.map((p) => [p[0], p[1]])) ?? [],
    plan: () => {
      const b = view.build();
      return b?.ok ? { durationS: b.plan.durationS, setpoints: b.plan.plan.setpoints.length } : null;
    },
    planning: () => view.planning(),
  });
}
