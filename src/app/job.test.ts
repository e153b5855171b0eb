import { describe, expect, it } from 'vitest';
import {
  ESTOP_MESSAGE,
  fractionDone,
  isActive,
  jobStep,
  newJobStatus,
  startRefusal,
  timeAt,
  type JobEvent,
  type JobSpec,
  type JobStatus,
} from './job';

const plan = (n: number) => ({
  periodS: 0.02,
  setpoints: Array.from({ length: n }, () => ({ q: [0, 0, 0] as const, pen: 'up' as const })),
});
const writing: JobSpec = {
  kind: 'writing',
  label: 'Writing “42”',
  action: { type: 'stream', plan: plan(100) },
};
const run = (s: JobStatus, ...events: JobEvent[]) => events.reduce(jobStep, s);

describe('the job state machine', () => {
  it('starts running with nothing done; a slew or pen job counts one step', () => {
    const s = newJobStatus(7, writing);
    expect(s).toEqual({
      id: 7,
      kind: 'writing',
      label: 'Writing “42”',
      phase: 'running',
      sent: 0,
      done: 0,
      total: 100,
      periodS: 0.02,
      message: null,
    });
    expect(
      newJobStatus(1, { kind: 'home', label: 'Home', action: { type: 'slew', q: [0, 0, 0] } }).total,
    ).toBe(1);
    expect(newJobStatus(1, { kind: 'pen', label: 'Pen up', action: { type: 'pen', pen: 'up' } }).total).toBe(
      1,
    );
  });

  it('progress only grows, done never passes sent, neither passes the total', () => {
    let s = run(newJobStatus(1, writing), { type: 'progress', sent: 40, done: 10 });
    expect([s.sent, s.done]).toEqual([40, 10]);
    s = run(s, { type: 'progress', sent: 30, done: 5 });
    expect([s.sent, s.done]).toEqual([40, 10]);
    s = run(s, { type: 'progress', sent: 500, done: 600 });
    expect([s.sent, s.done]).toEqual([100, 100]);
    expect(fractionDone(run(newJobStatus(1, writing), { type: 'progress', sent: 50, done: 25 }))).toBe(0.25);
    const same = newJobStatus(1, writing);
    expect(jobStep(same, { type: 'progress', sent: 0, done: 0 })).toBe(same);
  });

  it('hold and resume: only running holds, only held resumes', () => {
    const s = newJobStatus(1, writing);
    const held = jobStep(s, { type: 'hold' });
    expect(held.phase).toBe('held');
    expect(jobStep(held, { type: 'hold' })).toBe(held);
    expect(jobStep(s, { type: 'resume' })).toBe(s);
    expect(jobStep(held, { type: 'resume' }).phase).toBe('running');
  });

  it('completed: done, with every step counted and no message', () => {
    const s = run(
      newJobStatus(1, writing),
      { type: 'hold' },
      { type: 'resume' },
      {
        type: 'end',
        completed: true,
        reason: null,
      },
    );
    expect(s).toMatchObject({ phase: 'done', sent: 100, done: 100, message: null });
    expect(isActive(s.phase)).toBe(false);
  });

  it('aborted (from running or held): aborting until the link has ended it, with why', () => {
    for (const first of [[], [{ type: 'hold' }]] as JobEvent[][]) {
      const aborting = run(newJobStatus(1, writing), ...first, { type: 'abort' });
      expect(aborting.phase).toBe('aborting');
      expect(isActive(aborting.phase)).toBe(true);
      expect(jobStep(aborting, { type: 'hold' })).toBe(aborting);
      expect(run(aborting, { type: 'end', completed: false, reason: 'cancelled' })).toMatchObject({
        phase: 'aborted',
        message: 'The writing was aborted.',
      });
    }
    const replaced = run(
      newJobStatus(1, { ...writing, kind: 'move' }),
      { type: 'abort', reason: 'replaced by a new move' },
      { type: 'end', completed: false, reason: 'cancelled' },
    );
    expect(replaced.message).toBe('The move was aborted: replaced by a new move.');
  });

  it('failed: the link’s reason in the page’s words', () => {
    const s = run(newJobStatus(1, writing), {
      type: 'end',
      completed: false,
      reason: 'the link closed: unplugged',
    });
    expect(s).toMatchObject({
      phase: 'failed',
      message: 'The writing did not finish: the link closed: unplugged.',
    });
  });

  it('e-stop: stopped at once, whatever the link says after', () => {
    const s = run(newJobStatus(1, writing), { type: 'progress', sent: 20, done: 10 }, { type: 'estop' });
    expect(s).toMatchObject({ phase: 'stopped', message: ESTOP_MESSAGE, done: 10 });
    expect(run(s, { type: 'end', completed: false, reason: 'stopped (e-stop)' })).toBe(s);
    expect(run(s, { type: 'resume' }, { type: 'progress', sent: 99, done: 99 })).toBe(s);
  });

  it('final phases are final', () => {
    const done = run(newJobStatus(1, writing), { type: 'end', completed: true, reason: null });
    for (const e of [{ type: 'abort' }, { type: 'estop' }, { type: 'hold' }] as JobEvent[])
      expect(jobStep(done, e)).toBe(done);
  });
});

describe('starting a job', () => {
  it('an e-stop says to clear it first; a link that is not ready says what to do', () => {
    expect(startRefusal('stopped')).toBe(
      'E-STOP is on: press “Clear e-stop” at the top of the page first, then try again.',
    );
    expect(startRefusal('fault')).toMatch(/fault .*“Clear e-stop”/);
    expect(startRefusal('disconnected')).toMatch(/No arm connected: choose a connection/);
    expect(startRefusal(null)).toMatch(/No arm connected/);
    expect(startRefusal('connecting')).toMatch(/still connecting/);
    for (const ok of ['idle', 'moving', 'hold'] as const) expect(startRefusal(ok)).toBeNull();
  });
});

describe('timeAt: the plan time of the setpoints executed', () => {
  it('setpoint k is at fromT + k * period * speed, clamped to the duration', () => {
    const timing = { fromT: 0.5, speed: 2, duration: 2 };
    expect(timeAt(timing, 0.02, 0)).toBe(0.5);
    expect(timeAt(timing, 0.02, 1)).toBe(0.5);
    expect(timeAt(timing, 0.02, 11)).toBeCloseTo(0.9, 12);
    expect(timeAt(timing, 0.02, 1000)).toBe(2);
  });
});
