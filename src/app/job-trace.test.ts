import { describe, expect, it } from 'vitest';
import { PAPER } from '../arm';
import { forward } from '../kinematics';
import type { MotionPlan, PenState } from '../connection/types';
import { TraceRecorder } from './job-trace';

/** A small loop drawn with the pen down, in 60 setpoints, between two pen-up setpoints. */
function circlePlan(): { plan: MotionPlan } {
  const q = (i: number) => [1.2 + 0.08 * Math.cos(i / 9), -1.4 + 0.1 * Math.sin(i / 9), 1.6] as const;
  const setpoints = [{ q: q(0), pen: 'up' as PenState }];
  for (let i = 0; i < 60; i++) setpoints.push({ q: q(i), pen: 'down' });
  setpoints.push({ q: q(59), pen: 'up' });
  return { plan: { periodS: 0.02, setpoints } };
}

describe('TraceRecorder: the commanded ink comes from the setpoints executed, not the link’s reports', () => {
  it('adds one point per executed pen-down setpoint, at the forward kinematics of its angles', () => {
    const { plan } = circlePlan();
    const r = new TraceRecorder(PAPER);
    r.startJob(plan, { freshInk: true });
    r.progress(31); // setpoint 0 (pen up) and 30 pen-down setpoints
    let ink = r.takeInk()!;
    expect(ink.commanded).toHaveLength(1);
    expect(ink.commanded[0]).toHaveLength(30);
    const p = forward(PAPER, plan.setpoints[30]!.q);
    expect(ink.commanded[0]!.at(-1)!.x).toBeCloseTo(p.x, 12);
    expect(ink.commanded[0]!.at(-1)!.y).toBeCloseTo(p.y, 12);
    expect(r.takeInk()).toBeNull(); // nothing new
    r.progress(plan.setpoints.length);
    ink = r.takeInk()!;
    expect(ink.commanded[0]).toHaveLength(60);
    // A board reporting its position at 5 Hz adds only a few measured points; the commanded ink
    // has every setpoint.
    expect(ink.measured).toHaveLength(0);
  });

  it('a pen-up setpoint ends a run; the next pen-down one starts another', () => {
    const up = { q: [1, -1, 1] as const, pen: 'up' as PenState };
    const down = (a: number) => ({ q: [1 + a, -1, 1] as const, pen: 'down' as PenState });
    const plan = { periodS: 0.02, setpoints: [up, down(0), down(0.01), up, down(0.1), down(0.11), up] };
    const r = new TraceRecorder(PAPER);
    r.startJob(plan);
    r.progress(7);
    expect(r.takeInk()!.commanded.map((run) => run.length)).toEqual([2, 2]);
  });

  it('an aborted job keeps only what was executed; a new writing starts fresh, others add to it', () => {
    const { plan } = circlePlan();
    const r = new TraceRecorder(PAPER);
    r.startJob(plan, { freshInk: true });
    r.progress(11);
    r.endJob();
    r.progress(60); // late progress after the end: ignored
    expect(r.takeInk()!.commanded[0]).toHaveLength(10);
    r.startJob(plan);
    r.progress(3);
    expect(r.takeInk()!.commanded.map((x) => x.length)).toEqual([10, 2]);
    r.startJob(plan, { freshInk: true });
    r.progress(3);
    expect(r.takeInk()!.commanded.map((x) => x.length)).toEqual([2]);
  });

  it('measured: the followed path while moving, the measured ink while the pen is down', () => {
    const r = new TraceRecorder(PAPER);
    r.startJob(null);
    r.sample({ measured: [0, 0, 0], pen: 'up' }, true);
    r.sample({ measured: [0.1, 0, 0], pen: 'down' }, true);
    r.sample({ measured: [0.2, 0, 0], pen: 'down' }, true);
    r.sample({ measured: [0.3, 0, 0], pen: 'up' }, false); // idle, pen up: nothing
    expect(r.takePath()).toHaveLength(3);
    expect(r.takeInk()!.measured.map((x) => x.length)).toEqual([2]);
    r.sample({ measured: [0.4, 0, 0], pen: 'down' }, false);
    expect(r.takeInk()!.measured.map((x) => x.length)).toEqual([2, 1]);
    expect(r.takePath()).toBeNull();
  });

  it('a new arm clears the path and the ink', () => {
    const { plan } = circlePlan();
    const r = new TraceRecorder(PAPER);
    r.startJob(plan);
    r.progress(20);
    r.setArm({ ...PAPER, name: 'other' });
    expect(r.takeInk()).toEqual({ commanded: [], measured: [] });
    expect(r.takePath()).toEqual([]);
  });
});
