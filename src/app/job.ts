/**
 * A job: one thing the arm is asked to do, from start to end (a planned move, a via path, writing,
 * a paper example, a joint slew, the pen). This file is the plain-data part: what a job is
 * (JobSpec), where it stands (JobStatus) and how it moves between states (jobStep, a pure
 * reducer). The job runner (./job-runner.ts) runs jobs against the Connection and drives this
 * reducer; the page's App (web/state/app.ts) keeps its current JobStatus in the store.
 *
 *   running --hold--> held --resume--> running
 *   running | held --abort--> aborting --end--> aborted
 *   running | held | aborting --end(completed)--> done
 *   running | held --end(not completed)--> failed (with the reason in the page's words)
 *   running | held | aborting --estop--> stopped
 *
 * done, aborted, failed and stopped are final: later events change nothing.
 */
import type { JointVector } from '../arm/model';
import { ESTOP_MESSAGE, type LinkState, type MotionPlan, type PenState } from '../connection/types';

export type JobKind = 'move' | 'via' | 'writing' | 'example' | 'joints' | 'home' | 'pen' | 'wait';

/** What the Connection is asked to do. */
export type JobAction =
  /** Setpoints at a fixed period, executed in real time (Connection.run). */
  | { readonly type: 'stream'; readonly plan: MotionPlan }
  /** Go straight to q, slew-limited by the device (Connection.moveTo); done when it is idle there. */
  | { readonly type: 'slew'; readonly q: JointVector }
  | { readonly type: 'pen'; readonly pen: PenState };

/** How a stream's setpoints map to the time of the move shown in the trajectory panel (s). */
export interface JobTiming {
  /** Plan time of the first setpoint, s. */
  readonly fromT: number;
  /** Playback speed factor: setpoint k is at plan time fromT + k * periodS * speed. */
  readonly speed: number;
  /** The plan's duration, s. */
  readonly duration: number;
}

export interface JobSpec {
  readonly kind: JobKind;
  /** What it is, in the page's words ("Move to (12, 10, 90°)", "Writing “42”"). */
  readonly label: string;
  readonly action: JobAction;
  /** For a move the trajectory panel shows: its time line, so the playback cursor follows. */
  readonly timing?: JobTiming;
  /** After an abort, lift the pen where the arm holds (writing: so the pen does not bleed). */
  readonly liftOnAbort?: boolean;
  /** Start a new ink trace (writing); otherwise the ink of earlier jobs stays. */
  readonly freshInk?: boolean;
}

export type JobPhase = 'running' | 'held' | 'aborting' | 'done' | 'aborted' | 'failed' | 'stopped';

export interface JobStatus {
  /** Increases with every job the App starts. */
  readonly id: number;
  readonly kind: JobKind;
  readonly label: string;
  readonly phase: JobPhase;
  /** Setpoints acknowledged by the device, and executed, of total (a slew or pen job counts 1). */
  readonly sent: number;
  readonly done: number;
  readonly total: number;
  /** A stream's setpoint period (s; planned time = (total - 1) * periodS), null for a slew or pen job. */
  readonly periodS: number | null;
  /** Why it did not finish (failed, stopped, refused, aborted), in the page's words; else null. */
  readonly message: string | null;
}

export type JobEvent =
  | { readonly type: 'progress'; readonly sent: number; readonly done: number }
  | { readonly type: 'hold' }
  | { readonly type: 'resume' }
  /** The user's abort, or another job replacing this one (`reason`, in plain words). */
  | { readonly type: 'abort'; readonly reason?: string }
  | { readonly type: 'estop' }
  | { readonly type: 'end'; readonly completed: boolean; readonly reason: string | null };

const FINAL: ReadonlySet<JobPhase> = new Set(['done', 'aborted', 'failed', 'stopped']);

export const isFinal = (phase: JobPhase): boolean => FINAL.has(phase);
/** Running or held: the arm is (or may be) in the middle of it. */
export const isActive = (phase: JobPhase): boolean => !FINAL.has(phase);

/** The number of steps a job's progress counts. */
export function jobTotal(action: JobAction): number {
  return action.type === 'stream' ? action.plan.setpoints.length : 1;
}

export function newJobStatus(id: number, spec: JobSpec): JobStatus {
  return {
    id,
    kind: spec.kind,
    label: spec.label,
    phase: 'running',
    sent: 0,
    done: 0,
    total: jobTotal(spec.action),
    periodS: spec.action.type === 'stream' ? spec.action.plan.periodS : null,
    message: null,
  };
}

/** A job that never started: the reason is its message. */
export function refusedJobStatus(id: number, spec: JobSpec, message: string): JobStatus {
  return { ...newJobStatus(id, spec), phase: 'failed', message };
}

const NOUN: Record<JobKind, string> = {
  move: 'The move',
  via: 'The move through the via points',
  writing: 'The writing',
  example: 'The example',
  joints: 'The joint move',
  home: 'The move home',
  pen: 'The pen',
  wait: 'The wait',
};

/** The page's words for a job that ended without finishing. */
export function failureMessage(kind: JobKind, reason: string | null): string {
  const why = (reason ?? 'it was not completed').replace(/\.$/, '');
  return `${NOUN[kind]} did not finish: ${why}.`;
}

/** The page's words for a job that was aborted (by the user, or replaced by another). */
export function abortMessage(kind: JobKind, reason: string | null): string {
  return `${NOUN[kind]} was aborted${reason ? `: ${reason.replace(/\.$/, '')}` : ''}.`;
}

/** The message shown while an e-stop stops a job: the links' own (src/connection/types.ts). */
export { ESTOP_MESSAGE };

/**
 * Why a job cannot start on a link in this state, in the page's words (null when it can). A link
 * that is moving or holding can: the App first ends the job running there.
 */
export function startRefusal(state: LinkState | null): string | null {
  switch (state) {
    case null:
    case 'disconnected':
      return 'No arm connected: choose a connection at the top of the page.';
    case 'connecting':
      return 'The arm is still connecting: wait until it shows idle, then try again.';
    case 'stopped':
      return 'E-STOP is on: press “Clear e-stop” at the top of the page first, then try again.';
    case 'fault':
      return 'The board reports a fault and holds still: press “Clear e-stop” at the top of the page first, then try again.';
    default:
      return null;
  }
}

/** The next status after an event (the same object when the event changes nothing). */
export function jobStep(s: JobStatus, e: JobEvent): JobStatus {
  if (isFinal(s.phase)) return s;
  switch (e.type) {
    case 'progress': {
      const sent = Math.max(s.sent, Math.min(s.total, e.sent));
      const done = Math.max(s.done, Math.min(sent, e.done));
      return sent === s.sent && done === s.done ? s : { ...s, sent, done };
    }
    case 'hold':
      return s.phase === 'running' ? { ...s, phase: 'held' } : s;
    case 'resume':
      return s.phase === 'held' ? { ...s, phase: 'running' } : s;
    case 'abort':
      return s.phase === 'aborting'
        ? s
        : { ...s, phase: 'aborting', message: abortMessage(s.kind, e.reason ?? null) };
    case 'estop':
      return { ...s, phase: 'stopped', message: ESTOP_MESSAGE };
    case 'end':
      if (e.completed) return { ...s, phase: 'done', sent: s.total, done: s.total, message: null };
      if (s.phase === 'aborting') return { ...s, phase: 'aborted' };
      return { ...s, phase: 'failed', message: failureMessage(s.kind, e.reason) };
  }
}

/**
 * The plan time (s) the trajectory panel shows for a stream that has executed `done` setpoints:
 * setpoint k is at fromT + k * periodS * speed, clamped to the duration.
 */
export function timeAt(timing: JobTiming, periodS: number, done: number): number {
  const k = Math.max(0, done - 1);
  return Math.min(timing.duration, timing.fromT + k * periodS * timing.speed);
}

/** The fraction done, 0..1. */
export function fractionDone(s: JobStatus): number {
  return s.total > 0 ? s.done / s.total : 0;
}
