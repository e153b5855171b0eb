/**
 * The 2D top view (orthographic, canvas 2D): a centimetre grid with labels, the region the pen can
 * reach at the current phi shaded, the joint limits as arcs at each joint, the target marker, the
 * planned pen path (dashed) and the traced path of the last move, the followed arm solid and the
 * commanded arm as a ghost.
 *
 * Clicking or dragging picks a target (onPick, in cm); with the keyboard, the arrow keys move the
 * target by 0.5 cm (2 cm with Shift) and Enter asks to go there (onCommit). Joint positions come
 * from the kinematics' frames; this file only draws.
 *
 * Layers, bottom to top: background (shade, grid), limit wedges, the last move's trace, the
 * planned path, the arm (ghost, then followed), the target; over the canvas the writing's ink
 * (web/views/ink.ts, its own canvas) and the axis labels (text). The trace can be hidden
 * (setTraceShown: a writing job's path is shown as ink instead), and the view can zoom to a box
 * (zoomTo: the writing area while writing), with a "Whole reach" button back.
 */
import type { ArmModel, JointVector, Pose } from '../../src/arm';
import { forwardFrames } from '../../src/kinematics';
import type { PathPoint } from './view3d';
import { AxisLabelLayer } from './axis-labels';
import { NO_PATH, simplifyPath, type PathColumns } from './decimate';

/**
 * How far (CSS px) the drawn planned path may be from the full one: a quarter pixel, less than the
 * line's own antialiasing shows. The trace skips points closer than TRACE_STEP_PX to the last
 * one drawn (so it is within that of the full trace).
 */
export const PATH_TOL_PX = 0.25;
const TRACE_STEP_PX = 0.25;

/** A path as drawn: a Path2D in CSS px for one view transform, built once. */
interface DrawnPath {
  pts: readonly PathPoint[];
  readonly key: string;
  readonly path: Path2D;
  /** Trace only: how many of pts are in path, and the last point added (screen px). */
  n: number;
  lastPx: number;
  lastPy: number;
}

/** A reachability grid: cell (i, j) centred at (x0 + i cell, y0 + j cell), row-major by y. */
export interface ShadeGrid {
  readonly x0: number;
  readonly y0: number;
  readonly cell: number;
  readonly nx: number;
  readonly ny: number;
  readonly inside: Uint8Array;
}

export type PickPhase = 'start' | 'move' | 'end';

/** A box in cm (the writing area, for zoomTo). */
export interface ZoomBox {
  readonly minX: number;
  readonly maxX: number;
  readonly minY: number;
  readonly maxY: number;
}

export interface View2DOptions {
  onPick: (x: number, y: number, phase: PickPhase) => void;
  onNudge: (dx: number, dy: number) => void;
  onCommit: () => void;
}

const COLORS = {
  bg: '#ffffff',
  minor: '#eef2f7',
  major: '#cbd5e1',
  axis: '#64748b',
  label: '#475569',
  shade: 'rgba(34, 197, 94, 0.16)',
  shadeEdge: '#22c55e',
  limit: 'rgba(100, 116, 139, 0.16)',
  limitEdge: '#94a3b8',
  limitNear: '#dc2626',
  links: ['#2563eb', '#0891b2', '#7c3aed'],
  joint: '#0f172a',
  planned: '#2563eb',
  traced: '#ea580c',
  targetOk: '#16a34a',
  targetBad: '#dc2626',
};

export class View2D {
  readonly canvas: HTMLCanvasElement;
  private ctx: CanvasRenderingContext2D;
  private bg: HTMLCanvasElement | null = null;
  private bgDirty = true;
  private arm: ArmModel | null = null;
  private followed: JointVector | null = null;
  private commanded: JointVector | null = null;
  private target: Pose | null = null;
  private targetOk = true;
  private planned: PathColumns = NO_PATH;
  private traced: readonly PathPoint[] = [];
  private plannedDrawn: DrawnPath | null = null;
  /** The planned path plannedDrawn was built from. */
  private plannedOf: PathColumns | null = null;
  private tracedDrawn: DrawnPath | null = null;
  private traceShown = true;
  /** The box (cm) the view is zoomed to, or null: the arm's whole reach. */
  private focus: ZoomBox | null = null;
  private readonly wholeButton: HTMLButtonElement;
  private shade: ShadeGrid | null = null;
  private shadeImage: HTMLCanvasElement | null = null;
  private dirty = true;
  private scale = 10; // px per cm
  private cx = 0;
  private cy = 0;
  private dpr = 1;
  private dragging = false;
  private readonly resizeObserver: ResizeObserver;
  private readonly labels: AxisLabelLayer;

  constructor(
    private readonly host: HTMLElement,
    private readonly options: View2DOptions,
  ) {
    this.canvas = document.createElement('canvas');
    this.canvas.id = 'view2d-canvas';
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute('role', 'application');
    this.canvas.setAttribute(
      'aria-label',
      'Top view: click or drag to set the target; arrow keys move it, Enter goes there',
    );
    host.appendChild(this.canvas);
    this.labels = new AxisLabelLayer(host);
    this.wholeButton = document.createElement('button');
    this.wholeButton.type = 'button';
    this.wholeButton.className = 'view-zoom-out';
    this.wholeButton.id = 'view2d-whole';
    this.wholeButton.textContent = 'Whole reach';
    this.wholeButton.title = 'Zoom out to the arm’s whole reach';
    this.wholeButton.hidden = true;
    this.wholeButton.addEventListener('click', () => this.zoomTo(null));
    host.appendChild(this.wholeButton);
    this.ctx = this.canvas.getContext('2d')!;

    this.canvas.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      this.dragging = true;
      this.canvas.setPointerCapture(e.pointerId);
      this.canvas.focus();
      this.pick(e, 'start');
      e.preventDefault();
    });
    this.canvas.addEventListener('pointermove', (e) => {
      if (this.dragging) this.pick(e, 'move');
    });
    const end = (e: PointerEvent) => {
      if (!this.dragging) return;
      this.dragging = false;
      this.pick(e, 'end');
    };
    this.canvas.addEventListener('pointerup', end);
    this.canvas.addEventListener('pointercancel', end);
    this.canvas.addEventListener('keydown', (e) => {
      const step = e.shiftKey ? 2 : 0.5;
      const moves: Record<string, [number, number]> = {
        ArrowLeft: [-step, 0],
        ArrowRight: [step, 0],
        ArrowUp: [0, step],
        ArrowDown: [0, -step],
      };
      const m = moves[e.key];
      if (m) {
        this.options.onNudge(m[0], m[1]);
        e.preventDefault();
      } else if (e.key === 'Enter') {
        this.options.onCommit();
        e.preventDefault();
      }
    });

    // The page's type size changed (projector mode): the labels and the margins follow it.
    document.addEventListener('arm3r:display', () => this.resize());

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(host);
    this.resize();
  }

  setArm(arm: ArmModel): void {
    if (arm === this.arm) return;
    this.arm = arm;
    this.fit();
    this.bgDirty = true;
    this.invalidate();
  }

  setJoints(followed: JointVector, commanded: JointVector | null): void {
    this.followed = followed;
    this.commanded = commanded;
    this.invalidate();
  }

  setTarget(pose: Pose | null, reachable: boolean): void {
    this.target = pose;
    this.targetOk = reachable;
    this.invalidate();
  }

  setPaths(planned: PathColumns, traced: readonly PathPoint[]): void {
    this.planned = planned;
    this.traced = traced;
    this.invalidate();
  }

  /** Show or hide the last move's trace (a writing job's path is drawn as ink instead). */
  setTraceShown(on: boolean): void {
    if (on === this.traceShown) return;
    this.traceShown = on;
    this.invalidate();
  }

  /**
   * Zoom to a box (cm), with a margin, or back to the arm's whole reach (null). A box smaller than
   * 4 cm across is widened to 4 cm, so a dot of writing is not blown up to the whole view.
   */
  zoomTo(box: ZoomBox | null): void {
    const valid =
      box &&
      [box.minX, box.maxX, box.minY, box.maxY].every(Number.isFinite) &&
      box.maxX >= box.minX &&
      box.maxY >= box.minY;
    const next = valid ? box : null;
    if (next === this.focus) return;
    this.focus = next;
    this.wholeButton.hidden = next === null;
    this.fit();
    this.bgDirty = true;
    this.invalidate();
  }

  /** Whether the view is zoomed to a box (not the whole reach). */
  get zoomed(): boolean {
    return this.focus !== null;
  }

  /** The reachable region at the current phi (null: none drawn). */
  setShade(grid: ShadeGrid | null): void {
    if (grid === this.shade) return;
    this.shade = grid;
    this.shadeImage = grid ? shadeToImage(grid) : null;
    this.bgDirty = true;
    this.invalidate();
  }

  /** Screen (CSS px, relative to the canvas) of a point in cm: for tests and the perf bench. */
  toScreen(x: number, y: number): { px: number; py: number } {
    return { px: this.cx + x * this.scale, py: this.cy - y * this.scale };
  }

  invalidate(): void {
    this.dirty = true;
  }

  render(): boolean {
    if (!this.dirty) return false;
    this.dirty = false;
    this.draw();
    return true;
  }

  dispose(): void {
    this.resizeObserver.disconnect();
  }

  private pick(e: PointerEvent, phase: PickPhase): void {
    const r = this.canvas.getBoundingClientRect();
    const x = (e.clientX - r.left - this.cx) / this.scale;
    const y = -(e.clientY - r.top - this.cy) / this.scale;
    this.options.onPick(Math.round(x * 10) / 10, Math.round(y * 10) / 10, phase);
  }

  private resize(): void {
    this.dpr = Math.min(2, window.devicePixelRatio || 1);
    const w = Math.max(1, this.host.clientWidth);
    const h = Math.max(1, this.host.clientHeight);
    this.canvas.width = Math.round(w * this.dpr);
    this.canvas.height = Math.round(h * this.dpr);
    this.fit();
    this.bgDirty = true;
    this.invalidate();
    this.render();
  }

  /** Fit the arm's reach (a half-disc and a little below the base) into the canvas. */
  private fit(): void {
    const w = this.canvas.width / this.dpr;
    const h = this.canvas.height / this.dpr;
    const reach = this.arm ? this.arm.links[0] + this.arm.links[1] + this.arm.links[2] : 22;
    let xmin = -reach - 1.5,
      xmax = reach + 1.5,
      ymin = -reach * 0.55,
      ymax = reach + 1.5;
    const f = this.focus;
    if (f) {
      // The box with a margin of an eighth of its size (at least 1 cm), at least 4 cm across.
      const mx = Math.max(1, (f.maxX - f.minX) / 8, (4 - (f.maxX - f.minX)) / 2);
      const my = Math.max(1, (f.maxY - f.minY) / 8, (4 - (f.maxY - f.minY)) / 2);
      [xmin, xmax, ymin, ymax] = [f.minX - mx, f.maxX + mx, f.minY - my, f.maxY + my];
    }
    const pad = Math.max(28, this.labelPx() * 2 + 4);
    this.scale = Math.max(1, Math.min((w - pad * 2) / (xmax - xmin), (h - pad * 2) / (ymax - ymin)));
    this.cx = w / 2 - ((xmin + xmax) / 2) * this.scale;
    this.cy = h / 2 + ((ymin + ymax) / 2) * this.scale;
  }

  /** The static layer (background, shaded workspace, grid, labels), redrawn only when it changes. */
  private drawBackground(): void {
    const bg = (this.bg ??= document.createElement('canvas'));
    if (bg.width !== this.canvas.width || bg.height !== this.canvas.height) {
      bg.width = this.canvas.width;
      bg.height = this.canvas.height;
    }
    const real = this.ctx;
    this.ctx = bg.getContext('2d')!;
    const w = this.canvas.width / this.dpr;
    const h = this.canvas.height / this.dpr;
    this.ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    this.ctx.fillStyle = COLORS.bg;
    this.ctx.fillRect(0, 0, w, h);
    this.drawShade();
    this.drawGrid(w, h);
    this.labels.update({ width: w, height: h, cx: this.cx, cy: this.cy, scale: this.scale }, this.labelPx());
    this.ctx = real;
    this.bgDirty = false;
  }

  private draw(): void {
    // Hidden (the phone shows one view at a time): a 0x0 canvas has nothing to draw, and drawImage
    // of its 0x0 background would throw. It is drawn again when shown, as a resize.
    if (this.canvas.width === 0 || this.canvas.height === 0) return;
    if (this.bgDirty || !this.bg) this.drawBackground();
    const ctx = this.ctx;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(this.bg!, 0, 0);
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    if (this.arm && this.followed) this.drawLimits(this.arm, this.followed);
    if (this.planned.x.length >= 2) this.strokePath(this.plannedPath(), COLORS.planned, [6, 4], 2);
    if (this.traceShown && this.traced.length >= 2)
      this.strokePath(this.tracedPath(), COLORS.traced, [], 2.5);
    if (this.arm && this.commanded && this.followed && differs(this.commanded, this.followed))
      this.drawArm(this.arm, this.commanded, true);
    if (this.arm && this.followed) this.drawArm(this.arm, this.followed, false);
    if (this.target) this.drawTarget(this.target);
  }

  private drawShade(): void {
    const g = this.shade;
    if (!g || !this.shadeImage) return;
    const ctx = this.ctx;
    const { px, py } = this.toScreen(g.x0 - g.cell / 2, g.y0 + (g.ny - 0.5) * g.cell);
    ctx.save();
    ctx.imageSmoothingEnabled = true;
    ctx.drawImage(this.shadeImage, px, py, g.nx * g.cell * this.scale, g.ny * g.cell * this.scale);
    ctx.restore();
  }

  private drawGrid(w: number, h: number): void {
    const ctx = this.ctx;
    const s = this.scale;
    const x0 = Math.floor(-this.cx / s),
      x1 = Math.ceil((w - this.cx) / s);
    const y0 = Math.floor((this.cy - h) / s),
      y1 = Math.ceil(this.cy / s);
    ctx.lineWidth = 1;
    for (const major of [false, true]) {
      ctx.strokeStyle = major ? COLORS.major : COLORS.minor;
      ctx.beginPath();
      for (let x = x0; x <= x1; x++) {
        if ((x % 5 === 0) !== major) continue;
        const p = Math.round(this.cx + x * s) + 0.5;
        ctx.moveTo(p, 0);
        ctx.lineTo(p, h);
      }
      for (let y = y0; y <= y1; y++) {
        if ((y % 5 === 0) !== major) continue;
        const p = Math.round(this.cy - y * s) + 0.5;
        ctx.moveTo(0, p);
        ctx.lineTo(w, p);
      }
      ctx.stroke();
    }
    // Axes through the base.
    ctx.strokeStyle = COLORS.axis;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(0, Math.round(this.cy) + 0.5);
    ctx.lineTo(w, Math.round(this.cy) + 0.5);
    ctx.moveTo(Math.round(this.cx) + 0.5, 0);
    ctx.lineTo(Math.round(this.cx) + 0.5, h);
    ctx.stroke();
  }

  /** The labels' size (CSS px): the page's type size, larger in projector mode. */
  private labelPx(): number {
    const page = parseFloat(getComputedStyle(this.host).fontSize) || 15;
    return Math.round(Math.max(12, page * 0.82));
  }

  /** Each joint's allowed range as a wedge at the joint (red edge when within 5 deg of a limit). */
  private drawLimits(arm: ArmModel, q: JointVector): void {
    const frames = forwardFrames(arm, q);
    const ctx = this.ctx;
    const radii = [4.2, 2.8, 1.8];
    for (let j = 0; j < 3; j++) {
      const f = frames[j]!; // the frame the joint turns from (base, link 1, link 2)
      const origin = frames[j + 1]!; // the joint's own axis position
      const from = Math.atan2(f[1]!, f[0]!);
      const [min, max] = arm.limits[j]!;
      const { px, py } = this.toScreen(origin[12]!, origin[13]!);
      const r = radii[j]! * this.scale;
      // Canvas angles grow clockwise (y down): negate.
      ctx.beginPath();
      ctx.moveTo(px, py);
      ctx.arc(px, py, r, -(from + min), -(from + max), true);
      ctx.closePath();
      ctx.fillStyle = COLORS.limit;
      ctx.fill();
      const near = Math.min(q[j]! - min, max - q[j]!) < (5 * Math.PI) / 180;
      ctx.strokeStyle = near ? COLORS.limitNear : COLORS.limitEdge;
      ctx.lineWidth = near ? 2 : 1;
      ctx.stroke();
    }
  }

  /** The view transform a Path2D was built for. */
  private viewKey(): string {
    return `${this.cx},${this.cy},${this.scale}`;
  }

  /**
   * The planned path as a Path2D, simplified to PATH_TOL_PX (a 300 s move has 15,001 points, a
   * few hundred of which the screen can tell apart), built once per plan and view transform and
   * stroked every frame.
   */
  private plannedPath(): Path2D {
    const key = this.viewKey();
    const d = this.plannedDrawn;
    if (d && this.plannedOf === this.planned && d.key === key) return d.path;
    const path = new Path2D();
    simplifyPath(this.planned, PATH_TOL_PX / this.scale).forEach((p, i) => {
      const { px, py } = this.toScreen(p.x, p.y);
      if (i === 0) path.moveTo(px, py);
      else path.lineTo(px, py);
    });
    this.plannedOf = this.planned;
    this.plannedDrawn = { pts: [], key, path, n: 0, lastPx: 0, lastPy: 0 };
    return path;
  }

  /**
   * The trace as a Path2D. It grows by a point or so a frame (the recorder's copy keeps the same
   * point objects), so while it only grows the new points are appended to the same Path2D; a new
   * trace or a new transform builds it again.
   */
  private tracedPath(): Path2D {
    const pts = this.traced;
    const key = this.viewKey();
    let d = this.tracedDrawn;
    const grows = d && d.key === key && d.n <= pts.length && d.n > 0 && pts[d.n - 1] === d.pts[d.n - 1];
    if (!d || !grows) {
      const { px, py } = this.toScreen(pts[0]!.x, pts[0]!.y);
      const path = new Path2D();
      path.moveTo(px, py);
      d = this.tracedDrawn = { pts, key, path, n: 1, lastPx: px, lastPy: py };
    }
    for (let i = d.n; i < pts.length; i++) {
      const { px, py } = this.toScreen(pts[i]!.x, pts[i]!.y);
      // The last point is always drawn (the pen's place now), the others once they are apart.
      if (i < pts.length - 1 && Math.hypot(px - d.lastPx, py - d.lastPy) < TRACE_STEP_PX) continue;
      d.path.lineTo(px, py);
      d.lastPx = px;
      d.lastPy = py;
    }
    d.pts = pts;
    d.n = pts.length;
    return d.path;
  }

  private strokePath(path: Path2D, color: string, dash: number[], width: number): void {
    const ctx = this.ctx;
    ctx.save();
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.setLineDash(dash);
    ctx.lineJoin = 'round';
    ctx.stroke(path);
    ctx.restore();
  }

  private drawArm(arm: ArmModel, q: JointVector, ghost: boolean): void {
    const frames = forwardFrames(arm, q);
    const ctx = this.ctx;
    const pts = frames.slice(1).map((m) => this.toScreen(m[12]!, m[13]!));
    ctx.save();
    ctx.globalAlpha = ghost ? 0.35 : 1;
    ctx.lineCap = 'round';
    for (let i = 0; i < 3; i++) {
      ctx.strokeStyle = COLORS.links[i]!;
      ctx.lineWidth = [12, 10, 7][i]!;
      ctx.beginPath();
      ctx.moveTo(pts[i]!.px, pts[i]!.py);
      ctx.lineTo(pts[i + 1]!.px, pts[i + 1]!.py);
      ctx.stroke();
    }
    for (let i = 0; i < 3; i++) {
      ctx.fillStyle = COLORS.joint;
      ctx.beginPath();
      ctx.arc(pts[i]!.px, pts[i]!.py, i === 0 ? 7 : 5, 0, Math.PI * 2);
      ctx.fill();
      ctx.fillStyle = '#fff';
      ctx.beginPath();
      ctx.arc(pts[i]!.px, pts[i]!.py, 2, 0, Math.PI * 2);
      ctx.fill();
    }
    // Pen tip.
    ctx.fillStyle = '#f59e0b';
    ctx.strokeStyle = COLORS.joint;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.arc(pts[3]!.px, pts[3]!.py, 4.5, 0, Math.PI * 2);
    ctx.fill();
    ctx.stroke();
    ctx.restore();
  }

  private drawTarget(t: Pose): void {
    const ctx = this.ctx;
    const { px, py } = this.toScreen(t.x, t.y);
    const color = this.targetOk ? COLORS.targetOk : COLORS.targetBad;
    ctx.save();
    ctx.strokeStyle = color;
    ctx.fillStyle = color;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(px, py, 9, 0, Math.PI * 2);
    ctx.moveTo(px - 14, py);
    ctx.lineTo(px + 14, py);
    ctx.moveTo(px, py - 14);
    ctx.lineTo(px, py + 14);
    ctx.stroke();
    // phi: an arrow in the pen's direction.
    const len = 26;
    const ex = px + Math.cos(t.phi) * len,
      ey = py - Math.sin(t.phi) * len;
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    ctx.moveTo(px, py);
    ctx.lineTo(ex, ey);
    ctx.stroke();
    const a = -t.phi;
    ctx.beginPath();
    ctx.moveTo(ex, ey);
    ctx.lineTo(ex - 8 * Math.cos(a - 0.45), ey - 8 * Math.sin(a - 0.45));
    ctx.lineTo(ex - 8 * Math.cos(a + 0.45), ey - 8 * Math.sin(a + 0.45));
    ctx.closePath();
    ctx.fill();
    ctx.restore();
  }
}

function differs(a: JointVector, b: JointVector): boolean {
  return a.some((v, i) => Math.abs(v - b[i]!) > 0.002);
}

/** One pixel per cell, y flipped (row 0 of the image is the top row of cells). */
function shadeToImage(g: ShadeGrid): HTMLCanvasElement {
  const c = document.createElement('canvas');
  c.width = g.nx;
  c.height = g.ny;
  const ctx = c.getContext('2d')!;
  const img = ctx.createImageData(g.nx, g.ny);
  for (let j = 0; j < g.ny; j++) {
    for (let i = 0; i < g.nx; i++) {
      if (!g.inside[j * g.nx + i]) continue;
      const k = ((g.ny - 1 - j) * g.nx + i) * 4;
      img.data[k] = 34;
      img.data[k + 1] = 197;
      img.data[k + 2] = 94;
      img.data[k + 3] = 60;
    }
  }
  ctx.putImageData(img, 0, 0);
  return c;
}
