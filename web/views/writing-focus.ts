/**
 * The top view while writing: the writing's draft (strokes, area, travel) is drawn only while the
 * student edits it (focus in the Writing panel) or a writing job runs; a writing job zooms the
 * view to what it writes (its strokes, or its area when it has none: 2 cm letters are about 16 px
 * high at the whole reach on a 1280x720 page) and hides the last move's trace there, its path
 * being the ink. The zoom stays after the job, to look at the ink, until "Whole reach" or another
 * kind of move.
 */
import type { App } from '../state/app';
import { boundsOf } from '../../src/writing/geometry';
import type { InkOverlay, WritingDraft } from './ink';
import type { View2D, ZoomBox } from './view2d';

export function wireWritingView(app: App, view: View2D, overlay: InkOverlay): void {
  let editing = false;
  const panel = () => document.getElementById('panel-writing');
  document.addEventListener('focusin', (e) => {
    editing = !!panel()?.contains(e.target as Node);
    update();
  });

  const writingRuns = () => {
    const j = app.state.job;
    return (
      !!j && j.kind === 'writing' && (j.phase === 'running' || j.phase === 'held' || j.phase === 'aborting')
    );
  };
  const hasInk = () => app.state.ink.commanded.length > 0 || app.state.ink.measured.length > 0;

  function update(): void {
    overlay.setDraftShown(editing || writingRuns() || hasInk());
  }

  app.store.subscribe((s, prev) => {
    const j = s.job;
    if (j !== prev.job && j && j.id !== prev.job?.id) {
      // A new job: a writing job zooms to what it writes and hides the trace; any other shows the whole reach.
      const writing = j.kind === 'writing';
      view.setTraceShown(!writing);
      const box = writing ? writingBox(overlay.currentDraft) : null;
      if (box) view.zoomTo(box);
      else if (!writing) view.zoomTo(null);
    }
    if (j !== prev.job || s.ink !== prev.ink) update();
  });
  update();
}

/** What a writing job writes (cm): its strokes' bounds, else its area's (rotated) bounds. */
export function writingBox(d: WritingDraft | null): ZoomBox | null {
  if (!d) return null;
  const b = boundsOf(d.strokes);
  if (b) return { minX: b.minX, maxX: b.maxX, minY: b.minY, maxY: b.maxY };
  const a = d.area;
  if (!a) return null;
  // The rotated area's bounding box: half extents |cos| w/2 + |sin| h/2 and the converse.
  const c = Math.abs(Math.cos(a.angle)),
    s = Math.abs(Math.sin(a.angle));
  const ex = (c * a.width + s * a.height) / 2,
    ey = (s * a.width + c * a.height) / 2;
  return { minX: a.x - ex, maxX: a.x + ex, minY: a.y - ey, maxY: a.y + ey };
}
