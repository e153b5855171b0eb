/**
 * A compiled step as it crosses from the planning worker to the page: its numbers in typed arrays
 * (transferred, not copied) instead of one object per sample. Structured cloning a 5-minute move
 * as objects (15,001 setpoints, and the trajectory's t, q, qd, qdd and pen path) costs the page
 * some 70-80 ms of its main thread to read; typed arrays cost a copy-free hand-over, and building
 * the objects again from them is a few milliseconds (bench/program-bounds.ts measures both).
 *
 * unpackStep(packStep(c)) equals c (a unit test checks it).
 */
import type { JointVector } from '../arm/model';
import type { PathPoint, PlannedMove } from '../app/plan';
import type { JobAction, JobSpec } from '../app/job';
import type { PenState, Setpoint } from '../connection/types';
import type { TrajectoryN } from '../trajectory/types';
import type { CheckedStep, CompiledStep } from './check';

/** n rows of 3 numbers, row after row. */
type Rows3 = Float64Array;

type PackedAction =
  | { readonly type: 'stream'; readonly periodS: number; readonly q: Rows3; readonly down: Uint8Array }
  | Exclude<JobAction, { type: 'stream' }>;

interface PackedTraj extends Omit<TrajectoryN, 't' | 'q' | 'qd' | 'qdd'> {
  readonly t: Float64Array;
  readonly q: Rows3;
  readonly qd: Rows3;
  readonly qdd: Rows3;
}

type PackedMove = Omit<PlannedMove, 'traj' | 'pen'> & {
  readonly traj: PackedTraj;
  /** x, y of each pen point. */
  readonly pen: Float64Array;
};

export interface PackedStep {
  readonly checked: CheckedStep;
  readonly job: Omit<JobSpec, 'action'> & { readonly action: PackedAction };
  readonly move: PackedMove | null;
}

const rows3 = (rows: readonly (readonly number[])[]): Rows3 => {
  const out = new Float64Array(rows.length * 3);
  rows.forEach((r, i) => out.set(r.slice(0, 3), i * 3));
  return out;
};

const unrows3 = (a: Rows3): number[][] => {
  const out: number[][] = new Array(a.length / 3);
  for (let i = 0; i < out.length; i++) out[i] = [a[i * 3]!, a[i * 3 + 1]!, a[i * 3 + 2]!];
  return out;
};

function packAction(a: JobAction): PackedAction {
  if (a.type !== 'stream') return a;
  const sp = a.plan.setpoints;
  return {
    type: 'stream',
    periodS: a.plan.periodS,
    q: rows3(sp.map((s) => s.q)),
    down: Uint8Array.from(sp, (s) => (s.pen === 'down' ? 1 : 0)),
  };
}

function unpackAction(a: PackedAction): JobAction {
  if (a.type !== 'stream') return a;
  const setpoints: Setpoint[] = new Array(a.down.length);
  for (let i = 0; i < setpoints.length; i++)
    setpoints[i] = {
      q: [a.q[i * 3]!, a.q[i * 3 + 1]!, a.q[i * 3 + 2]!] as unknown as JointVector,
      pen: (a.down[i] ? 'down' : 'up') as PenState,
    };
  return { type: 'stream', plan: { periodS: a.periodS, setpoints } };
}

function packMove(m: PlannedMove): PackedMove {
  const { traj, pen, ...rest } = m;
  const xy = new Float64Array(pen.length * 2);
  pen.forEach((p, i) => ((xy[i * 2] = p.x), (xy[i * 2 + 1] = p.y)));
  return {
    ...rest,
    traj: {
      ...traj,
      t: Float64Array.from(traj.t),
      q: rows3(traj.q),
      qd: rows3(traj.qd),
      qdd: rows3(traj.qdd),
    },
    pen: xy,
  };
}

function unpackMove(m: PackedMove): PlannedMove {
  const { traj, pen, ...rest } = m;
  const points: PathPoint[] = new Array(pen.length / 2);
  for (let i = 0; i < points.length; i++) points[i] = { x: pen[i * 2]!, y: pen[i * 2 + 1]! };
  return {
    ...rest,
    traj: {
      ...traj,
      t: Array.from(traj.t),
      q: unrows3(traj.q),
      qd: unrows3(traj.qd),
      qdd: unrows3(traj.qdd),
    },
    pen: points,
  };
}

/** The step with its samples in typed arrays, and the buffers to transfer. */
export function packStep(c: CompiledStep): { packed: PackedStep; transfer: ArrayBuffer[] } {
  const { job, move, ...checked } = c;
  const packed: PackedStep = {
    checked,
    job: { ...job, action: packAction(job.action) },
    move: move ? packMove(move) : null,
  };
  const transfer: ArrayBuffer[] = [];
  const a = packed.job.action;
  if (a.type === 'stream') transfer.push(a.q.buffer as ArrayBuffer, a.down.buffer as ArrayBuffer);
  if (packed.move) {
    const t = packed.move.traj;
    for (const x of [t.t, t.q, t.qd, t.qdd, packed.move.pen]) transfer.push(x.buffer as ArrayBuffer);
  }
  return { packed, transfer };
}

/** The compiled step again, as the worker had it. */
export function unpackStep(p: PackedStep): CompiledStep {
  return {
    ...p.checked,
    job: { ...p.job, action: unpackAction(p.job.action) },
    move: p.move ? unpackMove(p.move) : null,
  };
}
