import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, deg, type Pose } from '../arm';
import { InputError } from '../errors';
import { solve } from '../kinematics';
import {
  MAX_SAMPLES,
  checkSetpoints,
  checkTrajectory,
  ctraj,
  cubic,
  durationProblem,
  jtraj,
  lspb,
  minDuration,
  quintic,
  scaledJtraj,
  stretchToFit,
  time,
  timeVector,
  viaPath,
  type TrajectoryN,
} from './index';

const HOME_POSE: Pose = { x: 21.3, y: 0, phi: 0 };
const GOAL: Pose = { x: 12, y: 10, phi: deg(90) };
const goalQ = () => {
  const r = solve(PAPER, GOAL, { current: PAPER.home });
  if (!r.ok) throw new Error(r.message);
  return [...r.q];
};

/** One joint, for hand-made cases: range [-10, 10] rad, 1 rad/s, 10 rad/s^2. */
const ONE = { limits: [[-10, 10] as const], maxSpeed: [1], maxAccel: [10] };
const traj1 = (t: number[], q: number[], qd: number[], qdd: number[]): TrajectoryN => ({
  t,
  q: q.map((x) => [x]),
  qd: qd.map((x) => [x]),
  qdd: qdd.map((x) => [x]),
  source: 'test',
});

describe('checkTrajectory: the issue examples', () => {
  it('a 0.2 s quintic from home to (12, 10, 90°) is refused: joint, peak, limit and the shortest', () => {
    const tr = jtraj(PAPER.home, goalQ(), time(0.2, 0.02));
    const c = checkTrajectory(PAPER, tr);
    expect(c.ok).toBe(false);
    if (c.ok) return;
    // θ3 travels farthest (97.3°): it needs 10 / sqrt(3) D / T^2 = 14,000 °/s² against 1719.
    expect(c.kind).toBe('accel');
    expect(c.name).toBe('θ3');
    expect(deg(1) * 14000).toBeLessThan(c.peak);
    expect(c.limit).toBe(PAPER.maxAccel[2]);
    // Uniform scaling: T sqrt(peak / limit) = 0.571 s, which is what scaledJtraj finds.
    expect(c.shortest).toBeCloseTo(0.2 * Math.sqrt(c.peak / c.limit), 12);
    expect(c.message).toBe(
      '0.2 s is too fast for θ3: it needs 14015 °/s², the servo does 1719 °/s²; 0.58 s is the shortest',
    );
    expect(c.message.length).toBeLessThan(140);
  });

  it('at the duration it names, the same quintic fits', () => {
    const c = checkTrajectory(PAPER, jtraj(PAPER.home, goalQ(), time(0.2, 0.02)));
    const T = Math.ceil(c.shortest! * 100) / 100;
    const ok = checkTrajectory(PAPER, jtraj(PAPER.home, goalQ(), time(T, 0.02)));
    expect(ok.ok).toBe(true);
    if (ok.ok) expect(ok.usage).toBeGreaterThan(0.98);
  });

  it('the 2 s LSPB Cartesian line from home (singular start) is refused: θ2 jumps from rest', () => {
    const r = ctraj(PAPER, HOME_POSE, GOAL, time(2, 0.02), { profile: 'lspb' });
    if (!r.ok) throw new Error(r.reason);
    const c = checkTrajectory(PAPER, r.traj);
    expect(c.ok).toBe(false);
    if (c.ok) return;
    // The issue measured qdd = -4115 °/s² at t = 0 and a jump of 80 °/s in one sample, for θ2.
    expect(c.name).toBe('θ2');
    expect(c.t).toBeLessThanOrEqual(0.02);
    expect(['accel', 'jump']).toContain(c.kind);
    expect(c.message).toMatch(/^2 s is too fast for θ2: /);
    expect(c.message.length).toBeLessThan(140);
  });
});

describe('checkTrajectory: each rule', () => {
  it('passes a plan at the limits, with its usage and the shortest duration', () => {
    const tr = scaledJtraj(PAPER.home, goalQ(), { maxSpeed: PAPER.maxSpeed, maxAccel: PAPER.maxAccel });
    const c = checkTrajectory(PAPER, tr);
    expect(c.ok).toBe(true);
    if (!c.ok) return;
    expect(c.usage).toBeLessThanOrEqual(1);
    expect(c.usage).toBeGreaterThan(0.97);
    expect(c.shortest).toBeLessThanOrEqual(c.duration);
  });

  it('speed: |qd| above the servo speed', () => {
    const c = checkTrajectory(ONE, traj1([0, 1, 2], [0, 0.5, 1], [0, 2, 0], [0, 0, 0]), { rest: false });
    expect(c).toMatchObject({
      ok: false,
      kind: 'speed',
      joint: 0,
      sample: 1,
      peak: 2,
      limit: 1,
      shortest: 4,
    });
  });

  it('accel: |qdd| above the servo acceleration (shortest from the square root)', () => {
    const c = checkTrajectory(ONE, traj1([0, 1, 2], [0, 0.1, 0.2], [0, 0.1, 0], [0, 40, 0]), { rest: false });
    expect(c).toMatchObject({ ok: false, kind: 'accel', peak: 40, limit: 10, shortest: 4 });
  });

  it('step: two samples far apart in position although qd says nothing moves', () => {
    const c = checkTrajectory(ONE, traj1([0, 0.02], [0, 1], [0, 0], [0, 0]));
    expect(c).toMatchObject({ ok: false, kind: 'step', sample: 1, peak: 50, limit: 1 });
    if (!c.ok) expect(c.message).toMatch(/it moves at 2865 °\/s between samples, the servo does 57 °\/s/);
  });

  it('jump: the speed changes by more than the servo can in one interval', () => {
    // From -0.5 to 0.9 rad/s in 0.1 s needs 14 rad/s^2; the servo gains 1 rad/s in that time.
    const tr = traj1([0, 0.1, 0.2, 0.3], [0, -0.025, -0.005, 0.04], [0, -0.5, 0.9, 0], [0, 0, 0, 0]);
    const c = checkTrajectory(ONE, tr);
    expect(c).toMatchObject({ ok: false, kind: 'jump', sample: 2 });
    if (c.ok) return;
    expect(c.peak).toBeCloseTo(1.4, 12);
    expect(c.limit).toBeCloseTo(1, 12);
    expect(c.interval).toBeCloseTo(0.1, 12);
    expect(c.message).toBe(
      '0.3 s is too fast for θ1: its speed jumps by 80 °/s in 100 ms, the servo gains 57 °/s; 0.36 s is the shortest',
    );
  });

  it('rest: a plan that starts at speed needs a jump from rest (default), not when rest is off', () => {
    const tr = traj1([0, 0.01, 0.02], [0, 0.005, 0.01], [0.5, 0.5, 0.5], [0, 0, 0]);
    const c = checkTrajectory(ONE, tr);
    expect(c).toMatchObject({ ok: false, kind: 'jump', limit: 0.1 });
    expect(checkTrajectory(ONE, tr, { rest: false }).ok).toBe(true);
  });

  it('range: no duration fixes a joint out of its range', () => {
    const c = checkTrajectory(ONE, traj1([0, 100], [0, 11], [0, 0], [0, 0]));
    expect(c).toMatchObject({ ok: false, kind: 'range', sample: 1, peak: 11, limit: 10, shortest: null });
    if (!c.ok)
      expect(c.message).toBe('θ1 would reach 630° at 100 s, past its limit 573°; no duration fixes that');
  });

  it('nonfinite: NaN or Infinity anywhere is refused, with the sample', () => {
    for (const bad of [NaN, Infinity, -Infinity]) {
      const c = checkTrajectory(ONE, traj1([0, 1, 2], [0, 0, 0], [0, 0, 0], [0, bad, 0]));
      expect(c).toMatchObject({ ok: false, kind: 'nonfinite', sample: 1, shortest: null });
      if (!c.ok) expect(c.message).toBe('θ1 is not a finite number at 1 s (sample 1): the plan is broken');
    }
  });

  it('time: a broken time vector, one of too many samples, or missing rows, is refused; a long one is checked', () => {
    const z = [0, 0];
    expect(checkTrajectory(ONE, traj1([0, 0], z, z, z))).toMatchObject({ ok: false, kind: 'time' });
    expect(checkTrajectory(ONE, traj1([1, 2], z, z, z))).toMatchObject({ ok: false, kind: 'time' });
    // The check bounds samples, not durations (the page's 300 s per move is the plan layer's).
    expect(checkTrajectory(ONE, traj1([0, 1000], z, z, z))).toMatchObject({ ok: true, duration: 1000 });
    const long = { t: new Array<number>(MAX_SAMPLES + 1), q: [], qd: [], qdd: [] };
    expect(checkTrajectory(ONE, long)).toMatchObject({ ok: false, kind: 'time' });
    expect(checkTrajectory(ONE, { t: [0, 1], q: [[0], [0]], qd: [[0]], qdd: [[0], [0]] }).ok).toBe(false);
  });

  it('names the joints as asked, and refuses limits that are not one range, speed and acceleration per joint', () => {
    const c = checkTrajectory(ONE, traj1([0, 1, 2], [0, 0.5, 1], [0, 2, 0], [0, 0, 0]), { names: ['a1'] });
    if (!c.ok) expect(c.message).toMatch(/too fast for a1/);
    expect(() => checkTrajectory({ ...ONE, maxSpeed: [0] }, traj1([0, 1], [0, 0], [0, 0], [0, 0]))).toThrow(
      InputError,
    );
  });
});

describe('checkSetpoints: positions streamed at a fixed period', () => {
  it('passes a sampled plan at the limits and refuses it played twice as fast', () => {
    const tr = scaledJtraj(PAPER.home, goalQ(), { maxSpeed: PAPER.maxSpeed, maxAccel: PAPER.maxAccel });
    expect(checkSetpoints(PAPER, tr.q, 0.02).ok).toBe(true);
    const fast = checkSetpoints(PAPER, tr.q, 0.01);
    expect(fast.ok).toBe(false);
    if (!fast.ok) expect(fast.shortest).toBeGreaterThan(tr.t[tr.t.length - 1]! / 2);
  });
  it('step and jump: the speed between setpoints and its change at each one, from and to rest', () => {
    const q = [[0], [0.01], [0.02]];
    expect(checkSetpoints(ONE, q, 0.02)).toMatchObject({ ok: false, kind: 'jump', sample: 0 });
    expect(checkSetpoints(ONE, q, 0.02, { rest: false }).ok).toBe(true);
    expect(checkSetpoints(ONE, [[0], [0.1]], 0.02, { rest: false })).toMatchObject({ kind: 'step', peak: 5 });
    expect(checkSetpoints(ONE, [[0], [NaN]], 0.02)).toMatchObject({ kind: 'nonfinite', sample: 1 });
    expect(checkSetpoints(ONE, [[0], [20]], 1000)).toMatchObject({ kind: 'range', sample: 1 });
    expect(checkSetpoints(ONE, [], 0.02)).toMatchObject({ ok: false, kind: 'time' });
  });
});

describe('bounds: every generator refuses durations and sample counts outside the range', () => {
  const q0 = [0, 0, 0],
    q1 = [0.5, -0.5, 0.5];
  const gens: [string, (t: number[]) => unknown][] = [
    ['cubic', (t) => cubic(0, 1, t)],
    ['quintic', (t) => quintic(0, 1, t)],
    ['lspb', (t) => lspb(0, 1, t)],
    ['jtraj', (t) => jtraj(q0, q1, t)],
    ['jtraj lspb', (t) => jtraj(q0, q1, t, { profile: 'lspb' })],
    ['ctraj', (t) => ctraj(PAPER, GOAL, { x: 14, y: 8, phi: deg(90) }, t)],
  ];
  for (const [name, g] of gens) {
    it(`${name}: T = 1e-300 and 0.001 s and NaN are refused with the bound; 1000 s on 3 samples is planned`, () => {
      for (const T of [1e-300, 0.001]) {
        expect(() => g([0, T])).toThrow(/must last at least 0.005 s \(the shortest stream period\), got /);
      }
      // The library bounds samples, not durations: the page's 300 s is the plan layer's bound.
      expect(() => g([0, 500, 1000])).not.toThrow();
      expect(() => g([0, NaN])).toThrow(/must be a finite time in seconds, got NaN/);
      expect(() => g([0, Infinity])).toThrow(/must be a finite time in seconds, got Infinity/);
    });
    it(`${name}: more than ${MAX_SAMPLES} samples are refused before anything is allocated`, () => {
      // A sparse array: the count is checked before any element is read.
      expect(() => g(new Array<number>(MAX_SAMPLES + 1))).toThrow(
        /has 60002 samples; at most 60001 are allowed/,
      );
    });
  }
  it('time and timeVector refuse sample counts above the cap (jtraj at 1e7 samples never allocates)', () => {
    expect(() => time(3600, 0.001)).toThrow(/at most 60000 periods/);
    expect(() => timeVector(1, 1e7)).toThrow(/from 2 to 60001, got 10000000/);
    expect(() => jtraj(q0, q1, new Array<number>(1e7))).toThrow(/has 10000000 samples; at most 60001/);
  });
  it('the time scaling refuses periods outside 5 ms to 1 s', () => {
    const lim = { maxSpeed: [1, 1, 1], maxAccel: [1, 1, 1] };
    expect(() => scaledJtraj(q0, q1, { ...lim, dt: 1e-300 })).toThrow(
      /dt must be a sample period from 0.005 s to 1 s/,
    );
    expect(() => scaledJtraj(q0, q1, { ...lim, dt: NaN })).toThrow(/got NaN/);
    expect(() => viaPath([q0, q1], { qdmax: 1, dt: 5 })).toThrow(/dt must be a sample period/);
  });
  it('a via path of more than MAX_SAMPLES samples is refused before it is sampled; a 1000 s one is planned', () => {
    expect(() => viaPath([q0, q1], { tsegment: [1e6] })).toThrow(
      /^the via path would have 50000001 samples \(1000000 s at 20 ms\); at most 60001 are allowed \(1200 s at 20 ms\)$/,
    );
    expect(() => viaPath([q0, q1], { qdmax: 1e-9 })).toThrow(/at most 60001 are allowed/);
    expect(viaPath([q0, q1], { tsegment: [1000], dt: 0.5 }).t.at(-1)).toBe(1000);
    // More via points than samples can never be planned (each segment lasts a period at least).
    expect(() => viaPath(new Array<number[]>(MAX_SAMPLES + 1).fill(q0), { qdmax: 1 })).toThrow(
      /^vias must be at most 60001 points/,
    );
  });
  it("quintic(1, 2, [0, 500, 1000]): a 1000 s quintic on three samples is planned (the issue's case)", () => {
    const r = quintic(1, 2, [0, 500, 1000]);
    expect(r.q).toEqual([1, 1.5, 2]);
    expect(r.qd[1]).toBeCloseTo(15 / 8 / 1000, 15);
  });
  it('inputs so large that the arithmetic overflows are refused, never returned as NaN or Infinity', () => {
    expect(() => quintic(-1e308, 1e308, [0, 0.5, 1])).toThrow(/quintic overflows/);
    expect(() => lspb(-1e308, 1e308, [0, 0.5, 1])).toThrow(/overflows|V must lie/);
    expect(() => cubic(0, 1, [0, 0.5, 1], { qd0: 1e308 })).toThrow(/cubic overflows/);
    expect(() => jtraj([0], [1], [0, 0.5, 1], { qdd0: [1e308] })).toThrow(/jtraj overflows/);
  });
  it('durationProblem: one sample period to 300 s, in the user’s words', () => {
    expect(durationProblem(0.02, 0.02)).toBeNull();
    expect(durationProblem(300, 0.02)).toBeNull();
    expect(durationProblem(0.001, 0.02, 'T')).toBe(
      'T must be from 0.02 s (one sample period) to 300 s (5 minutes), got 0.001 s',
    );
    expect(durationProblem(3600, 0.02)).toMatch(/to 300 s \(5 minutes\), got 3600 s$/);
    expect(durationProblem(NaN)).toMatch(/from 0.005 s .* got NaN s$/);
    expect(durationProblem('2')).toMatch(/got "2"$/);
  });
});

describe('stretchToFit', () => {
  it('finds the shortest whole number of periods at which a quintic fits', () => {
    const q1 = goalQ();
    const r = stretchToFit((T) => ({ traj: jtraj(PAPER.home, q1, time(T, 0.02)) }), PAPER, 0.2);
    expect(r.ok).toBe(true);
    if (!r.ok) return;
    expect(r.duration).toBeCloseTo(0.58, 12);
    expect(checkTrajectory(PAPER, jtraj(PAPER.home, q1, time(0.56, 0.02))).ok).toBe(false);
  });
  it('shortens a plan with room to spare, and says why when nothing fits', () => {
    const q1 = goalQ();
    const r = stretchToFit((T) => ({ traj: jtraj(PAPER.home, q1, time(T, 0.02)) }), PAPER, 5);
    expect(r.ok && r.duration).toBeCloseTo(0.58, 12);
    const out = stretchToFit((T) => ({ traj: jtraj([0, 0, 0], [0, 0, 4], time(T, 0.02)) }), PAPER, 1);
    expect(out).toMatchObject({ ok: false, violation: { kind: 'range' } });
    const refused = stretchToFit(() => 'cannot plan', PAPER, 1);
    expect(refused).toEqual({ ok: false, reason: 'cannot plan', atLongest: false });
  });
  it('never tries past maxDuration (whole periods), and says when that longest duration failed', () => {
    const tried: number[] = [];
    const slow = stretchToFit(
      (T) => {
        tried.push(T);
        return { traj: jtraj([0, 0, 0], [0, 0, 2], time(T, 0.02)) };
      },
      {
        ...PAPER,
        limits: [
          [-9, 9],
          [-9, 9],
          [-9, 9],
        ],
        maxSpeed: [1e-3, 1e-3, 1e-3],
      },
      1,
      { maxDuration: 300.011, maxTries: 64 },
    );
    expect(slow).toMatchObject({ ok: false, atLongest: true, violation: { kind: 'speed' } });
    expect(Math.max(...tried)).toBeCloseTo(300, 9);
    // Without maxDuration the longest is what the period samples: 60,000 periods (1200 s at 20 ms).
    tried.length = 0;
    stretchToFit(
      (T) => {
        tried.push(T);
        return { traj: jtraj([0, 0, 0], [0, 0, 2], time(T, 0.02)) };
      },
      {
        ...PAPER,
        limits: [
          [-9, 9],
          [-9, 9],
          [-9, 9],
        ],
        maxSpeed: [1e-4, 1e-4, 1e-4],
      },
      1,
      { maxTries: 64 },
    );
    expect(Math.max(...tried)).toBeCloseTo(1200, 9);
    expect(() => stretchToFit(() => 'x', PAPER, 1, { maxDuration: NaN })).toThrow(
      /maxDuration must be a positive/,
    );
  });
  it('a Cartesian line from the singular home pose: the step from rest shrinks as 1 / T, and still fits', () => {
    const r = stretchToFit(
      (T) => {
        const c = ctraj(PAPER, HOME_POSE, GOAL, time(T, 0.02), { profile: 'lspb' });
        return c.ok ? c : c.reason;
      },
      PAPER,
      2,
    );
    expect(r.ok).toBe(true);
    if (!r.ok) return;
    const shorter = ctraj(PAPER, HOME_POSE, GOAL, time(r.duration - 0.02, 0.02), { profile: 'lspb' });
    expect(shorter.ok && checkTrajectory(PAPER, shorter.traj).ok).toBe(false);
  });
});

describe('nothing non-finite is returned: every generator returns finite numbers or throws InputError', () => {
  const any = fc.oneof(
    fc.double({ min: -1e308, max: 1e308, noNaN: true }),
    fc.double({ min: -10, max: 10, noNaN: true }),
  );
  const T = fc.oneof(fc.double({ min: 0.005, max: 300, noNaN: true }), fc.constantFrom(0.005, 300));
  const allFinite = (...xs: readonly (number | readonly number[])[][]) =>
    xs.every((s) => s.every((r) => (typeof r === 'number' ? Number.isFinite(r) : r.every(Number.isFinite))));
  const finiteOrRefused = (f: () => { q: unknown; qd: unknown; qdd: unknown } | number) => {
    let r: { q: unknown; qd: unknown; qdd: unknown } | number;
    try {
      r = f();
    } catch (e) {
      expect(e).toBeInstanceOf(InputError);
      return;
    }
    if (typeof r === 'number') expect(Number.isFinite(r)).toBe(true);
    else expect(allFinite(r.q as number[], r.qd as number[], r.qdd as number[])).toBe(true);
  };
  it('cubic, quintic, lspb, jtraj, viaPath, scaledJtraj, minDuration', () => {
    fc.assert(
      fc.property(any, any, any, any, T, (a, b, v, w, tf) => {
        const t = timeVector(tf, 7);
        finiteOrRefused(() => cubic(a, b, t, { qd0: v, qdf: w }));
        finiteOrRefused(() => quintic(a, b, t, { qd0: v, qdf: w, qdd0: w, qddf: v }));
        finiteOrRefused(() => lspb(a, b, t));
        finiteOrRefused(() => jtraj([a, v], [b, w], t, { qd0: [v, 0], qdd0: [w, 0] }));
        finiteOrRefused(() => jtraj([a, v], [b, w], t, { profile: 'lspb' }));
        finiteOrRefused(() => viaPath([[a], [b], [v]], { qdmax: 1, qddmax: 10 }));
        finiteOrRefused(() => viaPath([[a], [b]], { tsegment: [tf] }));
        const lim = { maxSpeed: [1, 2], maxAccel: [5, 5] };
        finiteOrRefused(() => scaledJtraj([a, v], [b, w], lim));
        finiteOrRefused(() => minDuration([a, v], [b, w], lim));
      }),
      { numRuns: 300 },
    );
  }, 120_000);
});
