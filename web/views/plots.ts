/**
 * Plots of a planned move (uPlot): position, velocity, acceleration and jerk of each joint against time,
 * like the paper's Figures 6-9, in degrees. LSPB blend phases (accel/decel) are shaded; the position
 * plot also shows the followed joint angles (dashed) recorded while the move plays; a cursor line
 * marks the playback time.
 */
import uPlot from 'uplot';
import { minMaxColumns } from './decimate';

export interface PlotPhase {
  readonly name: string;
  readonly t0: number;
  readonly t1: number;
}

/** Three columns, one per joint (a plan's TrajColumns: src/app/move-columns.ts). */
type Columns3 = readonly [ArrayLike<number>, ArrayLike<number>, ArrayLike<number>];

export interface PlotInput {
  /** Sample times, s. */
  readonly t: ArrayLike<number>;
  /** A column per joint, a value per sample, in radians, rad/s, rad/s^2. */
  readonly q: Columns3;
  readonly qd: Columns3;
  readonly qdd: Columns3;
  readonly phases?: readonly PlotPhase[];
}

const JOINT_COLORS = ['#2563eb', '#0891b2', '#7c3aed'];
const AXIS_FONT = '12px system-ui, -apple-system, "Segoe UI", Roboto, sans-serif';
let measurer: CanvasRenderingContext2D | null = null;

/**
 * The y axis's width: as wide as its longest tick label ("-3,000" for a steep acceleration) plus
 * the tick and the gap, so a label's minus sign is never cut off.
 */
function axisSize(u: uPlot, values: string[] | null, axisIdx: number): number {
  const axis = u.axes[axisIdx]!;
  let longest = '';
  for (const v of values ?? []) if (v != null && String(v).length > longest.length) longest = String(v);
  measurer ??= document.createElement('canvas').getContext('2d');
  let width = longest.length * 7;
  if (measurer) {
    measurer.font = AXIS_FONT;
    width = measurer.measureText(longest).width;
  }
  return Math.max(36, Math.ceil(width + (axis.ticks?.size ?? 10) + (axis.gap ?? 5) + 4));
}
const R2D = 180 / Math.PI;

interface Chart {
  host: HTMLElement;
  plot: uPlot;
  cursor: HTMLDivElement;
}

const KINDS = [
  { key: 'q', title: 'Position', unit: 'deg' },
  { key: 'qd', title: 'Velocity', unit: 'deg/s' },
  { key: 'qdd', title: 'Acceleration', unit: 'deg/s²' },
  { key: 'qddd', title: 'Jerk', unit: 'deg/s³' },
] as const;

/**
 * The jerk of each joint: the change of acceleration over each sample interval, d(qdd)/dt between
 * samples k - 1 and k (0 at the first sample). Every profile gets it the same way, so LSPB's steps
 * of acceleration show as spikes of a / dt and the jerk-limited profile's plateaus at its limit.
 */
function jerkColumns(t: ArrayLike<number>, acc: readonly Float64Array[]): Float64Array[] {
  const n = t.length;
  return acc.map((a) => {
    const out = new Float64Array(n);
    for (let i = 1; i < n; i++) out[i] = (a[i]! - a[i - 1]!) / (t[i]! - t[i - 1]!);
    return out;
  });
}

export class Plots {
  private readonly charts: Chart[] = [];
  private input: PlotInput | null = null;
  private data: uPlot.AlignedData[] = [];
  /** The plan's columns in degrees, full resolution (position, velocity, acceleration, jerk; 3 each). */
  private full: Float64Array[][] = [];
  /** Buckets the plots are drawn with (decimate.ts): one per pixel column of the widest plot. */
  private buckets = 0;
  /** The followed joint angles (degrees) at each sample of the plan, null where none was recorded. */
  private followed: (number | null)[][] | null = null;
  /** The latest sample recorded in the followed trace, and the bucket drawn at the last flush. */
  private followedAt = -1;
  private flushedBucket = -1;
  private phases: readonly PlotPhase[] = [];
  private cursorT: number | null = null;
  private readonly empty: HTMLElement;
  private readonly resizeObserver: ResizeObserver;

  constructor(private readonly host: HTMLElement) {
    host.classList.add('plots');
    this.empty = document.createElement('p');
    this.empty.className = 'plots-empty';
    this.empty.textContent = 'Plan a move to see each joint’s position, velocity and acceleration.';
    host.appendChild(this.empty);
    for (const kind of KINDS) {
      const box = document.createElement('figure');
      box.className = 'plot';
      box.setAttribute('aria-label', `${kind.title} of each joint against time, ${kind.unit}`);
      host.appendChild(box);
      const series: uPlot.Series[] = [
        { label: 't (s)' },
        ...[0, 1, 2].map((j) => ({
          label: `θ${j + 1}`,
          stroke: JOINT_COLORS[j],
          width: 2,
          spanGaps: false,
        })),
      ];
      if (kind.key === 'q')
        series.push(
          ...[0, 1, 2].map((j) => ({
            label: `θ${j + 1} followed`,
            stroke: JOINT_COLORS[j],
            width: 1.5,
            dash: [5, 4],
            spanGaps: false,
          })),
        );
      const plot = new uPlot(
        {
          title: `${kind.title} (${kind.unit})`,
          width: 300,
          height: 160,
          pxAlign: false,
          series,
          scales: { x: { time: false } },
          axes: [
            { stroke: '#334155', grid: { stroke: '#e2e8f0' }, ticks: { stroke: '#cbd5e1' }, font: AXIS_FONT },
            {
              stroke: '#334155',
              grid: { stroke: '#e2e8f0' },
              ticks: { stroke: '#cbd5e1' },
              font: AXIS_FONT,
              size: axisSize,
            },
          ],
          legend: { show: false },
          cursor: { drag: { x: false, y: false }, points: { show: false } },
          hooks: { drawClear: [(u) => this.drawPhases(u)] },
        },
        this.blank(kind.key === 'q'),
        box,
      );
      const cursor = document.createElement('div');
      cursor.className = 'plot-cursor';
      plot.over.appendChild(cursor);
      this.charts.push({ host: box, plot, cursor });
    }
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(host);
    this.resize();
    this.update();
  }

  /** Show a planned move (null: clear). */
  setTrajectory(input: PlotInput | null): void {
    this.input = input;
    this.phases =
      input?.phases?.filter((p) => p.name === 'accel' || p.name === 'decel' || p.name === 'blend') ?? [];
    this.followed = null;
    this.followedAt = -1;
    this.flushedBucket = -1;
    if (input) {
      const n = input.t.length;
      // The plan's columns in degrees (a typed-array loop: no per-sample objects).
      const cols = (c: Columns3) =>
        c.map((col) => {
          const out = new Float64Array(n);
          for (let i = 0; i < n; i++) out[i] = col[i]! * R2D;
          return out;
        });
      const acc = cols(input.qdd);
      this.full = [cols(input.q), cols(input.qd), acc, jerkColumns(input.t, acc)];
      this.followed = [0, 1, 2].map(() => new Array<number | null>(n).fill(null));
    } else {
      this.full = [];
    }
    this.decimate();
    this.update();
  }

  /**
   * The drawn data: each plot's columns reduced to min/max per pixel column (decimate.ts), so a
   * 300 s plan (15,001 samples) costs what the plot's width costs, with every peak still drawn.
   * Built once per plan and per width; the followed trace is reduced again when it is redrawn.
   */
  private decimate(): void {
    const input = this.input;
    if (!input) {
      this.data = [];
      return;
    }
    const b = this.buckets;
    const pos = minMaxColumns(input.t, [...this.full[0]!, ...this.followed!], b);
    const vel = minMaxColumns(input.t, this.full[1]!, b);
    const acc = minMaxColumns(input.t, this.full[2]!, b);
    const jerk = minMaxColumns(input.t, this.full[3]!, b);
    this.data = [
      [pos.t, ...pos.cols],
      [vel.t, ...vel.cols],
      [acc.t, ...acc.cols],
      [jerk.t, ...jerk.cols],
    ] as uPlot.AlignedData[];
  }

  /** The followed columns of the position plot, reduced as the plan is. */
  private decimateFollowed(): void {
    const input = this.input;
    if (!input || !this.followed || !this.data[0]) return;
    const f = minMaxColumns(input.t, this.followed, this.buckets);
    const d = this.data[0] as unknown as unknown[];
    for (let j = 0; j < 3; j++) d[4 + j] = f.cols[j];
  }

  /** Record the followed joint angles (radians) at sample index i of the plan; redraw with flush(). */
  recordFollowed(i: number, q: readonly number[]): void {
    if (!this.followed || i < 0 || i >= this.followed[0]!.length) return;
    for (let j = 0; j < 3; j++) this.followed[j]![i] = q[j]! * R2D;
    this.followedAt = i;
  }

  /** Forget the followed trace (a new run starts). */
  clearFollowed(): void {
    if (this.followed) for (const f of this.followed) f.fill(null);
    this.followedAt = -1;
    this.flushedBucket = -1;
  }

  /** Redraw the position plot with the followed trace recorded so far. */
  flushFollowed(): void {
    if (!this.input || !this.data[0]) return;
    // Redrawn when the trace reaches a new pixel column (a bucket): a 300 s move's column is half
    // a second, so the plot is not rebuilt every few frames for a change it cannot show yet.
    // (A short plan, drawn sample by sample, and the last sample are drawn at once.)
    const n = this.input.t.length;
    const bucket = Math.floor((this.followedAt * this.buckets) / n);
    const decimated = n > 2 * this.buckets;
    if (decimated && this.followedAt < n - 1 && bucket === this.flushedBucket) return this.placeCursor();
    this.flushedBucket = bucket;
    this.decimateFollowed();
    const u = this.charts[0]!.plot;
    u.batch(() => u.setData(this.data[0]!, false));
    this.placeCursor();
  }

  /** The playback time to mark (null: hide). */
  setCursor(t: number | null): void {
    this.cursorT = t;
    this.placeCursor();
  }

  private update(): void {
    const has = this.input !== null;
    this.empty.hidden = has;
    this.charts.forEach((c, k) => {
      c.host.classList.toggle('is-empty', !has);
      // batch: redraw now, not in a later microtask, so a frame's cost is measured in that frame.
      c.plot.batch(() => c.plot.setData(has ? this.data[k]! : this.blank(k === 0), true));
      // For tests and assistive tech: what is drawn.
      c.host.dataset.series = has
        ? c.plot.series
            .slice(1)
            .map((s) => s.label)
            .join(',')
        : '';
      c.host.dataset.samples = has ? String(this.input!.t.length) : '0';
      // How many of them are drawn (min/max per pixel column: decimate.ts).
      c.host.dataset.drawn = has ? String(this.data[k]![0].length) : '0';
      c.host.dataset.blends = String(this.phases.length);
    });
    this.placeCursor();
  }

  private blank(withFollowed: boolean): uPlot.AlignedData {
    return [[], [], [], [], ...(withFollowed ? [[], [], []] : [])] as unknown as uPlot.AlignedData;
  }

  private placeCursor(): void {
    for (const c of this.charts) {
      if (this.cursorT === null || !this.input) {
        if (!c.cursor.hidden) c.cursor.hidden = true;
        continue;
      }
      if (c.cursor.hidden) c.cursor.hidden = false;
      // A transform, not `left`: moving the line every frame then needs no layout or repaint.
      c.cursor.style.transform = `translateX(${c.plot.valToPos(this.cursorT, 'x')}px)`;
    }
  }

  private drawPhases(u: uPlot): void {
    if (!this.phases.length) return;
    const ctx = u.ctx;
    const { top, height } = u.bbox;
    ctx.save();
    ctx.fillStyle = 'rgba(245, 158, 11, 0.13)';
    for (const p of this.phases) {
      const x0 = u.valToPos(p.t0, 'x', true);
      const x1 = u.valToPos(p.t1, 'x', true);
      ctx.fillRect(Math.min(x0, x1), top, Math.abs(x1 - x0), height);
    }
    ctx.restore();
  }

  private resize(): void {
    // One bucket per CSS pixel of the widest plot: a bucket's span is then at most a pixel column.
    const buckets = Math.max(60, ...this.charts.map((c) => Math.ceil(c.host.clientWidth)));
    if (buckets !== this.buckets) {
      this.buckets = buckets;
      if (this.input) {
        this.decimate();
        this.update();
      }
    }
    for (const c of this.charts) {
      const w = Math.max(120, c.host.clientWidth);
      const h = Math.max(80, c.host.clientHeight);
      const title = c.plot.root.querySelector('.u-title') as HTMLElement | null;
      const extra = title?.offsetHeight ?? 20;
      c.plot.setSize({ width: w, height: Math.max(60, h - extra) });
    }
    this.placeCursor();
  }

  dispose(): void {
    this.resizeObserver.disconnect();
    for (const c of this.charts) c.plot.destroy();
  }
}
