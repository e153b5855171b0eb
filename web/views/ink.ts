/**
 * The writing and its ink, drawn over the top view (a transparent canvas on top of it, mapped
 * with View2D.toScreen) and in the Writing panel's small preview: the writing area (dashed
 * green), the strokes to write (blue, red where out of reach, faded once ink is down), the pen-up
 * travel between them (dashed grey), and the ink: the commanded trace (the setpoints the arm
 * executed with the pen down, dark and smooth) with the measured one over it (thin orange: where
 * the link measured the pen, as often as it reports).
 *
 * No loop of its own: the page's frame loop calls render(), which draws only when the scene or
 * the top view's mapping changed, and then only what is new: the draft is cached and ink that
 * extends what was drawn is added point by point (InkPainter), so a long drawing costs the same
 * per frame as a short one.
 */
import type { Ink, InkRuns } from '../../src/app/job-trace';
import { boundsOf, type Stroke } from '../../src/writing/geometry';
import type { WritingArea } from '../../src/writing/layout';

/** What the Writing panel has planned (or failed to plan), for the views. */
export interface WritingDraft {
  readonly strokes: readonly Stroke[];
  readonly area: WritingArea | null;
  /** Strokes out of reach (drawn red). */
  readonly bad: ReadonlySet<number>;
}

/** What the overlay needs of the top view: its canvas and the cm -> canvas pixel mapping. */
export interface InkHost {
  readonly canvas: HTMLCanvasElement;
  toScreen(x: number, y: number): { px: number; py: number };
}

type Map = (x: number, y: number) => { px: number; py: number };

const COLORS = {
  ink: '#0f172a',
  measured: '#ea580c',
  stroke: '#2563eb',
  bad: '#dc2626',
  travel: '#94a3b8',
  area: '#16a34a',
};

function drawArea(ctx: CanvasRenderingContext2D, map: Map, a: WritingArea): void {
  const c = Math.cos(a.angle),
    s = Math.sin(a.angle);
  const corner = (u: number, v: number) => map(a.x + u * c - v * s, a.y + u * s + v * c);
  const hw = a.width / 2,
    hh = a.height / 2;
  ctx.setLineDash([4, 3]);
  ctx.strokeStyle = COLORS.area;
  ctx.lineWidth = 1;
  ctx.beginPath();
  [corner(-hw, -hh), corner(hw, -hh), corner(hw, hh), corner(-hw, hh)].forEach((p, i) =>
    i ? ctx.lineTo(p.px, p.py) : ctx.moveTo(p.px, p.py),
  );
  ctx.closePath();
  ctx.stroke();
}

/** Pen-up travel, dashed: from each stroke's end to the next stroke's start. */
function drawTravel(ctx: CanvasRenderingContext2D, map: Map, strokes: readonly Stroke[]): void {
  ctx.setLineDash([4, 3]);
  ctx.strokeStyle = COLORS.travel;
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (let i = 1; i < strokes.length; i++) {
    const e = strokes[i - 1]!.points.at(-1)!,
      b = strokes[i]!.points[0]!;
    const p = map(e[0], e[1]),
      q = map(b[0], b[1]);
    ctx.moveTo(p.px, p.py);
    ctx.lineTo(q.px, q.py);
  }
  ctx.stroke();
  ctx.setLineDash([]);
}

/** One polyline; a single point is drawn as a dot (round caps on a tiny segment). */
function polyline(ctx: CanvasRenderingContext2D, map: Map, n: number, at: (k: number) => [number, number]) {
  ctx.beginPath();
  for (let k = 0; k < n; k++) {
    const [x, y] = at(k);
    const p = map(x, y);
    if (k) ctx.lineTo(p.px, p.py);
    else ctx.moveTo(p.px, p.py);
  }
  if (n === 1) {
    const [x, y] = at(0);
    const p = map(x, y);
    ctx.lineTo(p.px + 0.01, p.py);
  }
  ctx.stroke();
}

/** Draws the draft (area, travel, strokes; faded once there is ink). */
function drawDraft(
  ctx: CanvasRenderingContext2D,
  map: Map,
  pxPerCm: number,
  draft: WritingDraft,
  inked: boolean,
): void {
  if (draft.area) drawArea(ctx, map, draft.area);
  drawTravel(ctx, map, draft.strokes);
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  ctx.lineWidth = Math.max(1.5, 0.05 * pxPerCm);
  ctx.globalAlpha = inked ? 0.35 : 1;
  draft.strokes.forEach((st, i) => {
    ctx.strokeStyle = draft.bad.has(i) ? COLORS.bad : COLORS.stroke;
    polyline(ctx, map, st.points.length, (k) => [st.points[k]![0], st.points[k]![1]]);
  });
  ctx.globalAlpha = 1;
}

/** Where the drawing of an ink trace got to: its runs as drawn, and points drawn of the last. */
interface Cursor {
  runs: InkRuns;
  last: number;
}

const START: Cursor = { runs: [], last: 0 };

/**
 * Whether the runs extend what the cursor drew: only the last run of a trace grows (the App's
 * trace recorder, src/app/job-trace.ts, shares every earlier run and its points between
 * snapshots), so they do when every earlier run is the same, and the last drawn run starts with
 * the same point and is at least as long. A new or cleared trace does not.
 */
function extendsCursor(runs: InkRuns, from: Cursor): boolean {
  const n = from.runs.length;
  if (runs.length < n) return false;
  for (let i = 0; i < n - 1; i++) if (runs[i] !== from.runs[i]) return false;
  if (n === 0) return true;
  const was = from.runs[n - 1]!,
    now = runs[n - 1]!;
  return now.length >= from.last && (from.last === 0 || now[0] === was[0]);
}

/** Draws what the runs have beyond the cursor (which they extend) and returns the new cursor. */
function drawFrom(ctx: CanvasRenderingContext2D, map: Map, runs: InkRuns, from: Cursor): Cursor {
  const n = from.runs.length;
  for (let i = Math.max(0, n - 1); i < runs.length; i++) {
    const run = runs[i]!;
    // Continue the last drawn run from its last drawn point (joining the segments).
    const k0 = i === n - 1 ? Math.max(0, from.last - 1) : 0;
    if (k0 > 0 && k0 >= run.length - 1) continue;
    polyline(ctx, map, run.length - k0, (k) => [run[k0 + k]!.x, run[k0 + k]!.y]);
  }
  return { runs, last: runs.length ? runs[runs.length - 1]!.length : 0 };
}

/**
 * Paints the draft and the ink on one canvas, cheaply while ink is added: the draft is drawn
 * into a cache when it (or the mapping) changes, and each repaint then only adds the ink points
 * that are new. Anything else (a new mapping, new ink that does not extend the old) repaints all.
 */
class InkPainter {
  private readonly cache = document.createElement('canvas');
  private key = '';
  private draftOf: WritingDraft | null = null;
  private commanded: Cursor = START;
  private measured: Cursor = START;

  /**
   * @param key identifies the mapping and the canvas size: a new key repaints everything.
   * @param scale canvas pixels per CSS pixel of the mapping (the device pixel ratio).
   */
  paint(
    target: HTMLCanvasElement,
    map: Map,
    pxPerCm: number,
    draft: WritingDraft | null,
    ink: Ink,
    key: string,
    scale = 1,
  ): void {
    const ctx = target.getContext('2d');
    // A hidden view (the phone's other tab) has a 0x0 canvas: nothing to paint, and drawImage of
    // the 0x0 cache would throw. The cache is rebuilt when the view is shown (its key changes).
    if (!ctx || target.width === 0 || target.height === 0) return;
    const inked = ink.commanded.length > 0 || ink.measured.length > 0;
    const full = `${key}|${inked}`;
    if (full !== this.key || this.draftOf !== draft) {
      this.key = full;
      this.draftOf = draft;
      this.cache.width = target.width;
      this.cache.height = target.height;
      const c = this.cache.getContext('2d');
      if (c && draft) {
        c.setTransform(scale, 0, 0, scale, 0, 0);
        drawDraft(c, map, pxPerCm, draft, inked);
      }
      this.commanded = START;
      this.measured = START;
    }
    if (
      this.commanded === START ||
      !extendsCursor(ink.commanded, this.commanded) ||
      !extendsCursor(ink.measured, this.measured)
    ) {
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.clearRect(0, 0, target.width, target.height);
      ctx.drawImage(this.cache, 0, 0);
      this.commanded = START;
      this.measured = START;
    }
    ctx.setTransform(scale, 0, 0, scale, 0, 0);
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    ctx.strokeStyle = COLORS.ink;
    ctx.lineWidth = Math.max(1.5, 0.06 * pxPerCm);
    this.commanded = drawFrom(ctx, map, ink.commanded, this.commanded);
    ctx.strokeStyle = COLORS.measured;
    ctx.lineWidth = 1;
    this.measured = drawFrom(ctx, map, ink.measured, this.measured);
  }
}

/** The Writing panel's small preview: the draft and ink fitted into its canvas. */
export class InkPreview {
  private readonly painter = new InkPainter();
  private fit: { ox: number; oy: number; k: number } | null = null;
  private fitFor: WritingDraft | null = null;

  constructor(private readonly canvas: HTMLCanvasElement) {}

  paint(draft: WritingDraft | null, ink: Ink): void {
    if (draft !== this.fitFor) {
      this.fitFor = draft;
      this.fit = draft ? fitInto(this.canvas.width, this.canvas.height, draft) : null;
    }
    const f = this.fit;
    if (!f) {
      this.canvas.getContext('2d')?.clearRect(0, 0, this.canvas.width, this.canvas.height);
      return;
    }
    const key = `${f.ox},${f.oy},${f.k},${this.canvas.width},${this.canvas.height}`;
    this.painter.paint(
      this.canvas,
      (x, y) => ({ px: f.ox + x * f.k, py: f.oy - y * f.k }),
      f.k,
      draft,
      ink,
      key,
    );
  }
}

/** The scale and offset that fit the draft's area (and any stroke outside it) into w x h pixels. */
function fitInto(w: number, h: number, draft: WritingDraft): { ox: number; oy: number; k: number } | null {
  const b = boundsOf(draft.strokes);
  const a = draft.area;
  const xs: number[] = [],
    ys: number[] = [];
  if (b) {
    xs.push(b.minX, b.maxX);
    ys.push(b.minY, b.maxY);
  }
  if (a) {
    xs.push(a.x - a.width / 2, a.x + a.width / 2);
    ys.push(a.y - a.height / 2, a.y + a.height / 2);
  }
  if (xs.length === 0) return null;
  const minX = Math.min(...xs),
    maxX = Math.max(...xs),
    minY = Math.min(...ys),
    maxY = Math.max(...ys);
  const k = Math.min((w - 12) / Math.max(maxX - minX, 1e-3), (h - 12) / Math.max(maxY - minY, 1e-3));
  return { ox: w / 2 - ((minX + maxX) / 2) * k, oy: h / 2 + ((minY + maxY) / 2) * k, k };
}

/** The transparent canvas over the top view. */
export class InkOverlay {
  private readonly canvas: HTMLCanvasElement;
  private readonly painter = new InkPainter();
  private draft: WritingDraft | null = null;
  /** Whether the draft is drawn (web/views/writing-focus.ts: while writing or editing it). */
  private draftShown = true;
  private ink: Ink = { commanded: [], measured: [] };
  private dirty = true;
  private lastKey = '';

  constructor(private readonly host: InkHost) {
    const canvas = document.createElement('canvas');
    canvas.id = 'writing-ink';
    canvas.setAttribute('aria-hidden', 'true');
    Object.assign(canvas.style, { position: 'absolute', pointerEvents: 'none', left: '0', top: '0' });
    const parent = host.canvas.parentElement;
    if (parent && getComputedStyle(parent).position === 'static') parent.style.position = 'relative';
    host.canvas.after(canvas); // above the view's canvas, below its legend and other overlays
    this.canvas = canvas;
  }

  setDraft(draft: WritingDraft | null): void {
    this.draft = draft;
    this.dirty = true;
  }

  /** The draft shown (strokes and area, cm), or null: for zooming the top view to it. */
  get currentDraft(): WritingDraft | null {
    return this.draft;
  }

  setDraftShown(on: boolean): void {
    if (on === this.draftShown) return;
    this.draftShown = on;
    this.dirty = true;
  }

  setInk(ink: Ink): void {
    this.ink = ink;
    this.dirty = true;
  }

  /** Once a frame: paints when the scene changed or the top view re-fitted or resized. */
  render(): void {
    const host = this.host.canvas;
    const o = this.host.toScreen(0, 0),
      u = this.host.toScreen(1, 0);
    const dpr = window.devicePixelRatio || 1;
    const w = host.clientWidth,
      h = host.clientHeight;
    const key = `${o.px},${o.py},${u.px},${w},${h},${host.offsetLeft},${host.offsetTop},${dpr}`;
    if (!this.dirty && key === this.lastKey) return;
    this.dirty = false;
    if (key !== this.lastKey) {
      this.lastKey = key;
      const canvas = this.canvas;
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
      Object.assign(canvas.style, {
        left: `${host.offsetLeft}px`,
        top: `${host.offsetTop}px`,
        width: `${w}px`,
        height: `${h}px`,
      });
    }
    this.painter.paint(
      this.canvas,
      (x, y) => this.host.toScreen(x, y),
      u.px - o.px,
      this.draftShown ? this.draft : null,
      this.ink,
      key,
      dpr,
    );
  }
}
