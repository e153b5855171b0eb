/**
 * A compiled step as it crosses from the planning worker to the page: its numbers in typed arrays
 * (transferred, not copied) instead of one object per sample. Structured cloning a 5-minute move
 * as objects (15,001 setpoints, and the trajectory's t, q, qd, qdd and pen path) costs the page
 * some 70-80 ms of its main thread to read; typed arrays cost a copy-free hand-over, and building
 * the setpoints again from them is a few milliseconds (bench/program-bounds.ts measures both). The
 * move stays in columns (src/app/move-columns.ts): the plots, the views and playback read those.
 *
 * unpackStep(packStep(c)) equals c with its move in columns (a unit test checks it).
 */
import type { JointVector } from '../arm/model';
import { moveBuffers, toColumns, type ColumnMove } from '../app/move-columns';
import type { JobAction, JobSpec } from '../app/job';
import type { PenState, Setpoint } from '../connection/types';
import type { CheckedStep, CompiledStep } from './check';

/** n rows of 3 numbers, row after row. */
type Rows3 = Float64Array;

type PackedAction =
  | { readonly type: 'stream'; readonly periodS: number; readonly q: Rows3; readonly down: Uint8Array }
  | Exclude<JobAction, { type: 'stream' }>;

export interface PackedStep {
  readonly checked: CheckedStep;
  readonly job: Omit<JobSpec, 'action'> & { readonly action: PackedAction };
  /** The move in columns (src/app/move-columns.ts): the page reads it as it comes. */
  readonly move: ColumnMove | null;
}

/** A compiled step as the page holds it: its job as the link runs it, its move in columns. */
export interface PageStep extends CheckedStep {
  readonly job: JobSpec;
  readonly move: ColumnMove | null;
}

export type PageStepCompile =
  { readonly ok: true; readonly step: PageStep } | { readonly ok: false; readonly message: string };

const rows3 = (rows: readonly (readonly number[])[]): Rows3 => {
  const out = new Float64Array(rows.length * 3);
  rows.forEach((r, i) => out.set(r.slice(0, 3), i * 3));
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

/** The step with its samples in typed arrays, and the buffers to transfer. */
export function packStep(c: CompiledStep): { packed: PackedStep; transfer: ArrayBuffer[] } {
  const { job, move, ...checked } = c;
  const packed: PackedStep = {
    checked,
    job: { ...job, action: packAction(job.action) },
    move: move ? toColumns(move) : null,
  };
  const transfer: ArrayBuffer[] = [];
  const a = packed.job.action;
  if (a.type === 'stream') transfer.push(a.q.buffer as ArrayBuffer, a.down.buffer as ArrayBuffer);
  if (packed.move) transfer.push(...moveBuffers(packed.move));
  return { packed, transfer };
}

/** The compiled step for the page: its job's setpoints as the link takes them, its move in columns. */
export function unpackStep(p: PackedStep): PageStep {
  return { ...p.checked, job: { ...p.job, action: unpackAction(p.job.action) }, move: p.move };
}
