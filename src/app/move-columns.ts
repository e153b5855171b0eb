/**
 * A planned move as the page holds it: its samples in columns (one typed array per joint and per
 * quantity, and the pen's x and y), not rows of one small array per sample. A 5-minute move has
 * 15,001 samples; as rows (t, q, qd, qdd and the pen path) that is some 75,000 small objects,
 * which cost the page's main thread tens of milliseconds to receive from a worker (structured
 * clone), to convert for the plots, and again to collect as garbage. As columns it is eleven
 * buffers, transferred from the planning worker without a copy (moveBuffers), and read as they
 * are by the plots, the views, playback and the scrub ghost.
 *
 * toColumns is the one conversion from the planners' rows (src/app/plan.ts, via.ts); it runs where
 * the move was planned (the worker). rowsOf gives the rows back for what needs them (the CSV
 * export, the scripting API's trajectory), on demand.
 */
import type { JointVector } from '../arm/model';
import type { MotionPlan, PenState } from '../connection/types';
import type { Phase, TrajectoryN } from '../trajectory/types';
import { InputError } from '../errors';
import type { PlanFailure, PlannedMove } from './plan';

/** Three columns, one per joint: `c[j][k]` is joint j at sample k. */
export type JointColumns = readonly [Float64Array, Float64Array, Float64Array];

/** A joint trajectory in columns: t (s), q (rad), qd (rad/s), qdd (rad/s²). */
export interface TrajColumns {
  readonly t: Float64Array;
  readonly q: JointColumns;
  readonly qd: JointColumns;
  readonly qdd: JointColumns;
  readonly source: string;
  readonly phases?: Phase[];
}

/** The pen at every sample (cm). */
export interface PenColumns {
  readonly x: Float64Array;
  readonly y: Float64Array;
}

/** A PlannedMove with its samples in columns. */
export interface ColumnMove extends Omit<PlannedMove, 'traj' | 'pen'> {
  readonly traj: TrajColumns;
  readonly pen: PenColumns;
}

/** A plan's result with the move in columns. */
export type ColumnPlanResult = { readonly ok: true; readonly move: ColumnMove } | PlanFailure;

function columns(rows: readonly (readonly number[])[]): JointColumns {
  const n = rows.length;
  const c: JointColumns = [new Float64Array(n), new Float64Array(n), new Float64Array(n)];
  for (let k = 0; k < n; k++) {
    const r = rows[k]!;
    c[0][k] = r[0]!;
    c[1][k] = r[1]!;
    c[2][k] = r[2]!;
  }
  return c;
}

/** The move in columns (where it was planned: the rows are then garbage there, not on the page). */
export function toColumns(m: PlannedMove): ColumnMove {
  const { traj, pen, ...rest } = m;
  const x = new Float64Array(pen.length);
  const y = new Float64Array(pen.length);
  pen.forEach((p, i) => ((x[i] = p.x), (y[i] = p.y)));
  return {
    ...rest,
    traj: {
      source: traj.source,
      ...(traj.phases ? { phases: traj.phases } : {}),
      t: Float64Array.from(traj.t),
      q: columns(traj.q),
      qd: columns(traj.qd),
      qdd: columns(traj.qdd),
    },
    pen: { x, y },
  };
}

/** A plan's result in columns. */
export function resultColumns(r: { ok: true; move: PlannedMove } | PlanFailure): ColumnPlanResult {
  return r.ok ? { ok: true, move: toColumns(r.move) } : r;
}

/** The buffers of a move, to transfer (not copy) with postMessage. */
export function moveBuffers(m: ColumnMove): ArrayBuffer[] {
  const t = m.traj;
  return [t.t, ...t.q, ...t.qd, ...t.qdd, m.pen.x, m.pen.y].map((a) => a.buffer as ArrayBuffer);
}

/** The rows again (the CSV export, the scripting API's trajectory): built on demand only. */
export function rowsOf(traj: TrajColumns): TrajectoryN {
  const rows = (c: JointColumns) => Array.from(c[0], (v, k) => [v, c[1][k]!, c[2][k]!]);
  return {
    source: traj.source,
    ...(traj.phases ? { phases: traj.phases } : {}),
    t: Array.from(traj.t),
    q: rows(traj.q),
    qd: rows(traj.qd),
    qdd: rows(traj.qdd),
  };
}

/** The sample index nearest to time t (as sampleIndex of plan.ts). */
export function columnsIndex(traj: TrajColumns, t: number): number {
  const n = traj.t.length;
  const tf = traj.t[n - 1]!;
  if (tf <= 0) return 0;
  return Math.max(0, Math.min(n - 1, Math.round((t / tf) * (n - 1))));
}

/**
 * Joint angles at time t (s), linearly interpolated between samples, clamped to [0, duration]:
 * the same numbers as sampleAt of plan.ts on the rows.
 */
export function sampleColumnsAt(traj: TrajColumns, t: number, out: number[] = [0, 0, 0]): JointVector {
  const ts = traj.t;
  const q = traj.q;
  const n = ts.length;
  if (t <= ts[0]! || n === 1) {
    for (let j = 0; j < 3; j++) out[j] = q[j]![0]!;
    return out as unknown as JointVector;
  }
  if (t >= ts[n - 1]!) {
    for (let j = 0; j < 3; j++) out[j] = q[j]![n - 1]!;
    return out as unknown as JointVector;
  }
  // Uniform sampling is the common case: guess, then step.
  let i = Math.min(n - 2, Math.max(0, Math.floor((t / ts[n - 1]!) * (n - 1))));
  while (i > 0 && ts[i]! > t) i--;
  while (i < n - 2 && ts[i + 1]! <= t) i++;
  const u = (t - ts[i]!) / (ts[i + 1]! - ts[i]!);
  for (let j = 0; j < 3; j++) {
    const c = q[j]!;
    out[j] = c[i]! + (c[i + 1]! - c[i]!) * u;
  }
  return out as unknown as JointVector;
}

/**
 * toMotionPlan for a move however its samples are held (rows here, columns in move-columns.ts):
 * `at(t)` gives a fresh joint vector at trajectory time t. (Here, not in plan.ts: the page's first load needs it, not the planners.)
 */
export function motionPlan(
  move: Pick<PlannedMove, 'check' | 'duration' | 'periodS'>,
  at: (t: number) => JointVector,
  options: { fromT?: number; speed?: number; pen?: PenState },
): MotionPlan {
  const speed = options.speed ?? 1;
  if (!(speed > 0) || !Number.isFinite(speed))
    throw new InputError(`speed must be a positive factor, got ${speed}`, 'speed');
  // Played `speed` times faster, speeds grow by speed and accelerations by speed^2: the check's
  // usage (a time-scaling factor) grows by speed.
  const usage = move.check.usage * speed;
  if (usage > 1 + 1e-9) {
    const by = move.check.limitedBy;
    throw new InputError(
      `at ${speed}× the move is too fast for ${by ? `${by.name}'s servo` : 'the servos'}; ` +
        `it plays at up to ${Math.floor((100 * speed) / usage) / 100}×: choose a slower speed or a longer duration`,
      'speed',
    );
  }
  const fromT = Math.max(0, Math.min(move.duration, options.fromT ?? 0));
  const pen = options.pen ?? 'up';
  const dt = move.periodS;
  const n = Math.max(1, Math.ceil((move.duration - fromT) / (dt * speed) - 1e-9));
  const setpoints = [];
  for (let k = 0; k <= n; k++)
    setpoints.push({ q: at(Math.min(move.duration, fromT + k * dt * speed)), pen });
  return { periodS: dt, setpoints };
}

/** The setpoints to stream for the move (toMotionPlan of plan.ts: the same timing and speed check). */
export function columnsMotionPlan(
  move: ColumnMove,
  options: { fromT?: number; speed?: number; pen?: PenState } = {},
): MotionPlan {
  return motionPlan(move, (t) => [...sampleColumnsAt(move.traj, t)] as unknown as JointVector, options);
}
