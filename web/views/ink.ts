/**
 * The writing and its ink, drawn over the top view (a transparent canvas on top of it, mapped
 * with View2D.toScreen) and in the Writing panel's small preview: the writing area (dashed
 * green), the strokes to write (blue, red where out of reach, faded once ink is down), the pen-up
 * travel between them (dashed grey), and the ink: the commanded trace (the setpoints the arm
 * executed with the pen down, dark and smooth) with the measured one over it (thin orange: where
 * the link measured the pen, as often as it reports).
 *
 * No loop of its own: the page's frame loop calls render(), which draws only when the scene or
 * the top view's mapping changed.
 */
import type { Ink, InkRuns } from '../../src/app/job-trace';
import type { Stroke, WritingArea } from '../../src/writing';
import { boundsOf } from '../../src/writing';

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

function drawRuns(ctx: CanvasRenderingContext2D, map: Map, runs: InkRuns): void {
  for (const run of runs) polyline(ctx, map, run.length, (k) => [run[k]!.x, run[k]!.y]);
}

/** Draws the draft and the ink with the given mapping (pxPerCm: the scale, for line widths). */
export function drawWriting(
  ctx: CanvasRenderingContext2D,
  map: Map,
  pxPerCm: number,
  draft: WritingDraft | null,
  ink: Ink,
): void {
  const inked = ink.commanded.length > 0 || ink.measured.length > 0;
  if (draft) {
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
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  ctx.strokeStyle = COLORS.ink;
  ctx.lineWidth = Math.max(1.5, 0.06 * pxPerCm);
  drawRuns(ctx, map, ink.commanded);
  ctx.strokeStyle = COLORS.measured;
  ctx.lineWidth = 1;
  drawRuns(ctx, map, ink.measured);
}

/** Draws the draft and ink fitted into a small canvas (the Writing panel's preview). */
export function drawPreview(canvas: HTMLCanvasElement, draft: WritingDraft | null, ink: Ink): void {
  const ctx = canvas.getContext('2d');
  if (!ctx) return;
  const w = canvas.width,
    h = canvas.height;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, w, h);
  if (!draft) return;
  const b = boundsOf(draft.strokes);
  const a = draft.area;
  // Fit the area (and any stroke outside it) into the canvas.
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
  if (xs.length === 0) return;
  const minX = Math.min(...xs),
    maxX = Math.max(...xs),
    minY = Math.min(...ys),
    maxY = Math.max(...ys);
  const k = Math.min((w - 12) / Math.max(maxX - minX, 1e-3), (h - 12) / Math.max(maxY - minY, 1e-3));
  const ox = w / 2 - ((minX + maxX) / 2) * k,
    oy = h / 2 + ((minY + maxY) / 2) * k;
  drawWriting(ctx, (x, y) => ({ px: ox + x * k, py: oy - y * k }), k, draft, ink);
}

/** The transparent canvas over the top view. */
export class InkOverlay {
  private readonly canvas: HTMLCanvasElement;
  private readonly ctx: CanvasRenderingContext2D | null;
  private draft: WritingDraft | null = null;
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
    this.ctx = canvas.getContext('2d');
  }

  setDraft(draft: WritingDraft | null): void {
    this.draft = draft;
    this.dirty = true;
  }

  setInk(ink: Ink): void {
    this.ink = ink;
    this.dirty = true;
  }

  /** Once a frame: redraws when the scene changed or the top view re-fitted or resized. */
  render(): void {
    const host = this.host.canvas;
    const o = this.host.toScreen(0, 0),
      u = this.host.toScreen(1, 0);
    const key = `${o.px},${o.py},${u.px},${host.clientWidth},${host.clientHeight},${host.offsetLeft},${host.offsetTop}`;
    if (!this.dirty && key === this.lastKey) return;
    this.dirty = false;
    this.lastKey = key;
    const ctx = this.ctx;
    if (!ctx) return;
    const canvas = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = host.clientWidth,
      h = host.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    Object.assign(canvas.style, {
      left: `${host.offsetLeft}px`,
      top: `${host.offsetTop}px`,
      width: `${w}px`,
      height: `${h}px`,
    });
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    drawWriting(ctx, (x, y) => this.host.toScreen(x, y), u.px - o.px, this.draft, this.ink);
  }
}
