import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { MAX_JOINT_LIMIT_RAD, PAPER, armJerk, assertArm, deg, type JointVector } from '../arm';
import { forward, solve } from '../kinematics';
import {
  DEFAULT_MOVE,
  maxDeviationFromLine,
  planJointMove,
  planMove,
  sampleAt,
  sampleIndex,
  toMotionPlan,
  type MoveRequest,
} from './plan';
import { checkTrajectory, minDuration } from '../trajectory';
import { planViaMove } from './via';

const home: JointVector = [0, 0, 0];
const goal = { x: 12, y: 10, phi: deg(90) };
const settings = (p: Partial<MoveRequest> = {}): MoveRequest => ({ ...DEFAULT_MOVE, ...p });

describe('planMove', () => {
  it('joint space: ends exactly on the IK solution of the goal, starts at the current pose', () => {
    for (const profile of ['cubic', 'quintic', 'lspb'] as const) {
      const r = planMove(PAPER, home, goal, 'nearest', settings({ profile }));
      expect(r.ok).toBe(true);
      if (!r.ok) continue;
      const ik = solve(PAPER, goal, { current: home });
      expect(ik.ok).toBe(true);
      if (!ik.ok) continue;
      const m = r.move;
      expect(m.traj.q[0]).toEqual([0, 0, 0]);
      m.traj.q.at(-1)!.forEach((v, j) => expect(v).toBeCloseTo(ik.q[j]!, 9));
      expect(m.pen.at(-1)!.x).toBeCloseTo(12, 9);
      expect(m.pen.at(-1)!.y).toBeCloseTo(10, 9);
      expect(m.duration).toBe(2);
      expect(m.traj.t).toHaveLength(101);
      if (profile === 'lspb') {
        expect(m.phases.map((p) => p.name)).toContain('accel');
        expect(m.speedRange?.unit).toBe('rad/s');
      }
    }
  });

  it('refuses an unreachable pose with the reason and plans nothing', () => {
    const r = planMove(PAPER, home, { x: 30, y: 0, phi: 0 }, 'nearest', settings());
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.message).toMatch(/beyond reach/);
  });

  it('refuses an LSPB cruise speed outside its range, giving the range in °/s', () => {
    const r = planMove(PAPER, home, goal, 'nearest', settings({ profile: 'lspb', lspbV: deg(500) }));
    expect(r.ok).toBe(false);
    if (!r.ok)
      expect(r.message).toMatch(
        /V = 500 °\/s is out of range for this move: allowed [\d.]+ to [\d.]+ °\/s \(θ3 moves/,
      );
    const ok = planMove(PAPER, home, goal, 'nearest', settings({ profile: 'lspb', lspbV: deg(60) }));
    expect(ok.ok).toBe(true);
  });

  it('a Cartesian line takes its LSPB cruise speed in cm/s along the line, refused outside L / T to 2 L / T', () => {
    const from = solve(PAPER, { x: 16, y: 10, phi: deg(45) }, { current: home });
    expect(from.ok).toBe(true);
    if (!from.ok) return;
    const to = { x: 10, y: 10, phi: deg(45) }; // 6 cm in 2 s: V in [3, 6] cm/s
    const cart = (lspbV: number | null) =>
      planMove(PAPER, from.q, to, 'nearest', settings({ profile: 'lspb', space: 'cartesian', lspbV }));
    const r = cart(4);
    expect(r.ok).toBe(true);
    if (!r.ok) return;
    expect(r.move.speedRange).toMatchObject({ unit: 'cm/s', used: 4 });
    expect(r.move.speedRange!.min).toBeCloseTo(3, 12);
    expect(r.move.speedRange!.max).toBeCloseTo(6, 12);
    // The cruise: the pen moves 4 cm/s; the blends last T - L / V = 2 - 6 / 4 s.
    const i = r.move.traj.t.findIndex((v) => Math.abs(v - 1) < 1e-9);
    const [p0, p1] = [r.move.pen[i - 1]!, r.move.pen[i + 1]!];
    expect(Math.hypot(p1.x - p0.x, p1.y - p0.y) / 0.04).toBeCloseTo(4, 9);
    expect(r.move.phases[0]!.t1).toBeCloseTo(2 - 6 / 4, 12);
    const d = cart(null); // the default 1.5 L / T
    expect(d.ok && d.move.speedRange?.used).toBeCloseTo(4.5, 12);
    const bad = cart(7);
    expect(bad.ok).toBe(false);
    if (!bad.ok) {
      expect(bad.message).toMatch(/V = 7 cm\/s is out of range for this line: allowed 3 to 6 cm\/s/);
      expect(bad.field).toBe('V');
    }
    const still = planMove(
      PAPER,
      from.q,
      { x: 16, y: 10, phi: deg(60) },
      'nearest',
      settings({ profile: 'lspb', space: 'cartesian', lspbV: 2 }),
    );
    expect(still.ok).toBe(false);
    if (!still.ok) expect(still.message).toMatch(/only φ turns/);
  });

  it('"as fast as the servos allow" stays within every joint speed and acceleration limit', () => {
    for (const profile of ['cubic', 'quintic', 'lspb'] as const) {
      const r = planMove(PAPER, home, goal, 'nearest', settings({ profile, duration: 'auto' }));
      expect(r.ok).toBe(true);
      if (!r.ok) continue;
      for (const row of r.move.traj.qd)
        row.forEach((v, j) => expect(Math.abs(v)).toBeLessThanOrEqual(PAPER.maxSpeed[j]! * (1 + 1e-9)));
      for (const row of r.move.traj.qdd)
        row.forEach((v, j) => expect(Math.abs(v)).toBeLessThanOrEqual(PAPER.maxAccel[j]! * (1 + 1e-6)));
      expect(r.move.duration).toBeLessThan(2);
    }
  });

  it('Cartesian: the pen path is a straight line to the goal', () => {
    const start = solve(PAPER, { x: 16, y: 10, phi: deg(45) }, {});
    expect(start.ok).toBe(true);
    if (!start.ok) return;
    for (const profile of ['cubic', 'quintic', 'lspb'] as const) {
      const r = planMove(
        PAPER,
        start.q,
        { x: 10, y: 10, phi: deg(45) },
        'nearest',
        settings({ profile, space: 'cartesian' }),
      );
      expect(r.ok).toBe(true);
      if (!r.ok) continue;
      expect(maxDeviationFromLine(r.move.pen)).toBeLessThan(1e-9);
      const end = forward(PAPER, r.move.to);
      expect(end.x).toBeCloseTo(10, 9);
      expect(r.move.space).toBe('cartesian');
    }
  });

  it('Cartesian: a line that leaves the workspace is refused with the sample and reason', () => {
    const r = planMove(
      PAPER,
      home,
      { x: -8, y: 12, phi: deg(120) },
      'nearest',
      settings({ space: 'cartesian' }),
    );
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.message).toMatch(/straight line cannot be followed: sample \d+ of \d+/);
  });
});

describe('planMove: a plan the servos cannot follow is never ok', () => {
  const at = (duration: number | 'auto', p: Partial<MoveRequest> = {}) =>
    planMove(PAPER, home, goal, 'nearest', settings({ duration, ...p }));

  it('a 0.2 s quintic is refused on the duration, with the joint, the peak, the limit and the shortest', () => {
    const r = at(0.2);
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.field).toBe('duration');
    expect(r.message).toBe(
      '0.2 s is too fast for θ3: it needs 14015 °/s², the servo does 1719 °/s²; 0.58 s is the shortest',
    );
    expect(r.violation).toMatchObject({ kind: 'accel', joint: 2 });
    expect(r.shortest).toBe(0.58);
    // Stretch to fit: the same move at the shortest duration is ok, and one period less is not.
    const ok = at(r.shortest!);
    expect(ok.ok).toBe(true);
    if (ok.ok) expect(ok.move.check.usage).toBeLessThanOrEqual(1);
    expect(at(0.56).ok).toBe(false);
  });

  it('a 0.3 s Cartesian line from home is refused, and fits at the duration it names', () => {
    const r = at(0.3, { space: 'cartesian' });
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.message).toMatch(/^0.3 s is too fast for θ\d: .*; [\d.]+ s is the shortest$/);
    expect(r.message.length).toBeLessThan(140);
    const ok = at(r.shortest!, { space: 'cartesian' });
    expect(ok.ok).toBe(true);
  });

  it('the 2 s LSPB Cartesian line from home (singular start): refused, θ2 leaves full stretch too fast', () => {
    const r = at(2, { space: 'cartesian', profile: 'lspb' });
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.violation?.name).toBe('θ2');
    expect(r.violation?.t).toBeLessThanOrEqual(0.02);
    expect(r.message).toMatch(/^2 s is too fast for θ2: /);
    expect(at(r.shortest!, { space: 'cartesian', profile: 'lspb' }).ok).toBe(true);
  });

  it('as fast as the servos allow: every profile and space is ok and passes the check', () => {
    for (const space of ['joint', 'cartesian'] as const)
      for (const profile of ['cubic', 'quintic', 'lspb'] as const) {
        const r = at('auto', { space, profile });
        expect(r.ok).toBe(true);
        if (r.ok) expect(checkTrajectory(PAPER, r.move.traj).ok).toBe(true);
      }
  });

  it('durations outside one period to 300 s are refused with the range, before anything is planned', () => {
    for (const T of [1e-300, 0.001, 0.019, 301, 3600, NaN, Infinity, -1]) {
      for (const space of ['joint', 'cartesian'] as const) {
        const r = at(T, { space, profile: 'lspb' });
        expect(r.ok).toBe(false);
        if (!r.ok) {
          expect(r.field).toBe('duration');
          expect(r.message).toMatch(
            /^duration must be from 0.02 s \(one sample period\) to 300 s \(5 minutes\), got /,
          );
        }
      }
    }
    expect(at(0.02).ok).toBe(false); // in range, but too fast: refused by the check instead
  });

  it('a boundary velocity the arm cannot reach from rest is refused, and no duration fixes it', () => {
    const r = at(2, { qd0: [deg(300), 0, 0] });
    expect(r.ok).toBe(false);
    if (!r.ok)
      expect(r.message).toMatch(
        /too fast for θ1: its speed jumps by 300 °\/s in 20 ms.*; no longer duration was found that fits$/,
      );
  });

  it('a via path refuses a fixed duration the servos cannot keep, with the shortest', () => {
    const vias = [{ x: 16, y: 10, phi: deg(45) }, goal];
    const cart = (duration: number) => settings({ space: 'cartesian', duration });
    const r = planViaMove(PAPER, home, vias, 'nearest', cart(0.3));
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.message).toMatch(/^0.3 s is too fast for θ\d/);
    expect(planViaMove(PAPER, home, vias, 'nearest', cart(r.shortest!)).ok).toBe(true);
    expect(planViaMove(PAPER, home, vias, 'nearest', settings({ duration: 1e-300 })).ok).toBe(false);
  });

  it('playback faster than real time is refused when the servos cannot keep up', () => {
    const r = at('auto');
    if (!r.ok) throw new Error(r.message);
    expect(() => toMotionPlan(r.move, { speed: 2 })).toThrow(
      /^at 2× the move is too fast for θ\d's servo; it plays at up to 1(\.\d+)?×/,
    );
    expect(toMotionPlan(r.move, { speed: 0.5 }).setpoints.length).toBeGreaterThan(r.move.traj.t.length);
  });
});

describe('playback helpers', () => {
  const r = planMove(PAPER, home, goal, 'nearest', settings());
  if (!r.ok) throw new Error(r.message);
  const m = r.move;

  it('sampleAt interpolates and clamps', () => {
    expect(sampleAt(m.traj, -1)).toEqual(m.traj.q[0]);
    expect(sampleAt(m.traj, 99)).toEqual(m.traj.q.at(-1));
    const mid = sampleAt(m.traj, 0.01);
    mid.forEach((v, j) => expect(v).toBeCloseTo((m.traj.q[0]![j]! + m.traj.q[1]![j]!) / 2, 12));
    expect(sampleIndex(m.traj, 1)).toBe(50);
  });

  it('toMotionPlan resamples for the playback speed and ends on the goal', () => {
    const p1 = toMotionPlan(m);
    expect(p1.periodS).toBe(0.02);
    expect(p1.setpoints).toHaveLength(101);
    const p2 = toMotionPlan(m, { speed: 2 });
    expect(p2.setpoints).toHaveLength(51);
    expect(p2.setpoints.at(-1)!.q).toEqual(m.traj.q.at(-1));
    const half = toMotionPlan(m, { fromT: 1 });
    expect(half.setpoints).toHaveLength(51);
    expect(half.setpoints[0]!.q).toEqual(m.traj.q[50]);
    expect(() => toMotionPlan(m, { speed: 0 })).toThrow(/speed/);
  });

  it('maxDeviationFromLine measures the worst distance from the chord', () => {
    expect(
      maxDeviationFromLine([
        { x: 0, y: 0 },
        { x: 1, y: 1 },
        { x: 2, y: 0 },
      ]),
    ).toBeCloseTo(1, 12);
  });
});

describe('planViaMove', () => {
  const vias = [
    { x: 16, y: 10, phi: deg(45) },
    { x: 12, y: 10, phi: deg(90) },
  ];
  it('joint space: passes through to the last via point', () => {
    for (const duration of [3, 'auto'] as const) {
      const r = planViaMove(PAPER, home, vias, 'nearest', settings({ duration }));
      expect(r.ok).toBe(true);
      if (!r.ok) continue;
      expect(r.move.pen.at(-1)!.x).toBeCloseTo(12, 6);
      expect(r.move.pen.at(-1)!.y).toBeCloseTo(10, 6);
      if (duration === 3) expect(r.move.duration).toBeGreaterThanOrEqual(3 - 1e-9);
    }
  });
  it('Cartesian: straight segments, ends on the last point', () => {
    const r = planViaMove(PAPER, home, vias, 'nearest', settings({ space: 'cartesian', duration: 'auto' }));
    expect(r.ok).toBe(true);
    if (r.ok) expect(r.move.pen.at(-1)!.x).toBeCloseTo(12, 6);
  });
  it('Cartesian from home in 2 s: refused (θ2 leaves full stretch too fast), with the duration that fits', () => {
    const r = planViaMove(PAPER, home, vias, 'nearest', settings({ space: 'cartesian', duration: 2 }));
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.field).toBe('duration');
    expect(r.message).toMatch(/^2 s is too fast for θ2: .*; [\d.]+ s is the shortest$/);
    const ok = planViaMove(
      PAPER,
      home,
      vias,
      'nearest',
      settings({ space: 'cartesian', duration: r.shortest! }),
    );
    expect(ok.ok).toBe(true);
  });
  it('names the via point that cannot be reached, and refuses an empty list', () => {
    const r = planViaMove(PAPER, home, [vias[0]!, { x: 40, y: 0, phi: 0 }], 'nearest', settings());
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.message).toMatch(/^via point 2 \(40, 0 cm, 0 deg\): beyond reach/);
    expect(planViaMove(PAPER, home, [], 'nearest', settings()).ok).toBe(false);
  });
});

describe('planJointMove', () => {
  it('refuses a goal outside a joint’s range as the goal’s fault, naming the joint and its range', () => {
    const r = planJointMove(PAPER, home, [0, deg(10), 0], settings());
    expect(r).toEqual({
      ok: false,
      field: 'target',
      message: 'target: θ2 = 10° is outside its range on the arm “Paper (Table 1)”: allowed -120° to 0°',
    });
    expect(planJointMove(PAPER, home, [deg(45), deg(-45), deg(45)], settings()).ok).toBe(true);
  });
});

describe('joints at the widest limits (10 turns either way)', () => {
  // Past about 1e9 rad rounding put plan ends 1.4 cm off and accelerations 5x over; the limits are
  // now at most 20 pi, and there a plan is as exact as at home.
  const turns = MAX_JOINT_LIMIT_RAD;
  const wide = assertArm({
    ...PAPER,
    name: 'ten turns',
    limits: [
      [-turns, turns],
      [-turns, turns],
      [-turns, turns],
    ],
  });
  const from: JointVector = [turns - 4, -turns + 4, turns - 4];

  it('every profile and space ends on the goal and keeps the servo limits by finite differences', () => {
    for (const space of ['joint', 'cartesian'] as const)
      for (const profile of ['cubic', 'quintic', 'lspb'] as const)
        for (const duration of [2, 'auto'] as const) {
          const r = planMove(wide, from, goal, 'nearest', settings({ space, profile, duration }));
          if (!r.ok) throw new Error(`${space} ${profile} ${duration}: ${r.message}`);
          const { t, q } = r.move.traj;
          const end = forward(wide, q.at(-1)! as unknown as JointVector);
          expect(Math.hypot(end.x - goal.x, end.y - goal.y)).toBeLessThan(1e-9);
          expect(q[0]).toEqual(from);
          // Second differences of the positions: the acceleration the servos really see.
          for (let k = 1; k + 1 < t.length; k++) {
            const h = t[k]! - t[k - 1]!;
            if (Math.abs(t[k + 1]! - t[k]! - h) > 1e-9) continue;
            for (let j = 0; j < 3; j++) {
              const a = (q[k + 1]![j]! - 2 * q[k]![j]! + q[k - 1]![j]!) / (h * h);
              expect(Math.abs(a)).toBeLessThanOrEqual(wide.maxAccel[j]! * 1.05);
            }
          }
        }
  });
});

describe('durations: the page bounds a move to 300 s, and its refusals say true things about it', () => {
  // An arm whose servos are so slow that the move from home to the goal needs more than 300 s.
  const slow = assertArm({ ...PAPER, name: 'slow', maxSpeed: [0.005, 0.005, 0.005] });

  it('a fixed duration that no duration up to 300 s fits says 300 s is the longest a move may last', () => {
    for (const space of ['joint', 'cartesian'] as const) {
      const r = planMove(slow, home, goal, 'nearest', settings({ space, duration: 2 }));
      expect(r.ok).toBe(false);
      if (r.ok) continue;
      expect(r.shortest).toBeUndefined();
      expect(r.message).toMatch(
        /^2 s is too fast for θ\d: .*; not even 300 s fits \(the longest a move may last\)$/,
      );
    }
  });

  it('as fast as the servos allow, a move longer than 300 s is refused in the page’s words', () => {
    const r = planMove(slow, home, goal, 'nearest', settings({ duration: 'auto' }));
    expect(r).toMatchObject({ ok: false, field: 'duration' });
    if (!r.ok)
      expect(r.message).toMatch(
        /^as fast as the servos allow, this move takes \d+(\.\d+)? s, and a move may last at most 300 s \(5 minutes\): choose a nearer target$/,
      );
    const v = planViaMove(
      slow,
      home,
      [{ x: 16, y: 10, phi: deg(45) }, goal],
      'nearest',
      settings({ duration: 'auto' }),
    );
    expect(v).toMatchObject({ ok: false, field: 'duration' });
    if (!v.ok) {
      expect(v.message).toMatch(
        /^the path through the via points would last \d+(\.\d+)? s, and a move may last at most 300 s \(5 minutes\): use fewer or nearer via points$/,
      );
      expect(v.message).not.toMatch(/qdmax|tsegment/);
    }
  });

  it('a via path at 5 ms that the library would sample past its bound is refused in the page’s words', () => {
    const v = planViaMove(PAPER, home, [{ x: 16, y: 10, phi: deg(45) }, goal], 'nearest', {
      ...settings({ duration: 300 }),
      periodS: 0.005,
    });
    expect(v.ok).toBe(false);
    if (!v.ok) {
      expect(v.message).toBe(
        'the path through the via points would last more than 300 s, and a move may last at most 300 s (5 minutes): choose a shorter duration',
      );
      expect(v.message).not.toMatch(/qdmax|tsegment/);
    }
  });

  it('an LSPB line at a fixed cruise speed that no longer duration can keep says so, and what to change', () => {
    // The line from home is 8.8 cm: at V = 20 cm/s it can last at most 2 L / V = 0.88 s; the
    // message said "no duration up to 300 s fits" though 4.66 s with the default V does.
    const line = (lspbV: number | null) =>
      planMove(PAPER, home, { x: 12.5, y: -1, phi: 0 }, 'nearest', {
        ...settings({ space: 'cartesian', profile: 'lspb', duration: 0.5 }),
        lspbV,
      });
    const r = line(20);
    expect(r.ok).toBe(false);
    if (!r.ok) {
      expect(r.message).toMatch(
        /^0.5 s is too fast for θ2: .*; not even 0.88 s fits \(the longest V = 20 cm\/s allows: lower V or leave it empty\)$/,
      );
      expect(r.message).not.toMatch(/300 s/);
    }
    const free = line(null);
    expect(free.ok).toBe(false);
    if (!free.ok) {
      expect(free.message).toMatch(/; 4.66 s is the shortest$/);
      expect(line(null).ok).toBe(false);
    }
    const joint = planMove(
      PAPER,
      home,
      goal,
      'nearest',
      settings({ profile: 'lspb', duration: 0.3, lspbV: deg(500) }),
    );
    expect(joint.ok).toBe(false);
    if (!joint.ok)
      expect(joint.message).toMatch(
        /; not even 0.38 s fits \(the longest V = 500 °\/s allows: lower V or leave it empty\)$/,
      );
  });
});

describe('planViaMove never throws: bad arguments get planMove’s failure shape', () => {
  const good = [{ x: 16, y: 10, phi: deg(45) }, goal];
  const badVias: unknown[] = [
    null,
    undefined,
    5,
    'abc',
    {},
    [null],
    [{ x: 1 }],
    [{ x: NaN, y: 1, phi: 0 }],
    [{}],
    [[1, 2, 3]],
    new Array(3),
  ];
  const badFrom: unknown[] = [null, undefined, [], [0, 0], [NaN, 0, 0], 'x', [Infinity, 0, 0]];
  const badSettings: unknown[] = [
    null,
    undefined,
    {},
    { ...DEFAULT_MOVE, periodS: 0 },
    { ...DEFAULT_MOVE, duration: -1 },
    { ...DEFAULT_MOVE, duration: 'x' },
    { ...DEFAULT_MOVE, space: 'sideways' },
  ];

  it('returns { ok: false, message } for every bad input, as planMove does', () => {
    const cases: [unknown, unknown, unknown][] = [
      ...badVias.map((v) => [home, v, DEFAULT_MOVE] as [unknown, unknown, unknown]),
      ...badFrom.map((f) => [f, good, DEFAULT_MOVE] as [unknown, unknown, unknown]),
      ...badSettings.map((s) => [home, good, s] as [unknown, unknown, unknown]),
    ];
    for (const [from, vias, s] of cases) {
      let r: ReturnType<typeof planViaMove> | undefined;
      expect(() => {
        r = planViaMove(PAPER, from as JointVector, vias as never, 'nearest', s as MoveRequest);
      }).not.toThrow();
      expect(r).toMatchObject({ ok: false, message: expect.any(String) });
      expect(
        Object.keys(r!).every((k) => ['ok', 'message', 'field', 'violation', 'shortest'].includes(k)),
      ).toBe(true);
      expect(r!.ok === false && r!.message.length).toBeGreaterThan(0);
    }
  });

  it('fuzzed arguments never throw and never plan anything that is not ok', () => {
    fc.assert(
      fc.property(fc.anything(), fc.anything(), fc.anything(), (from, vias, s) => {
        const r = planViaMove(PAPER, from as JointVector, vias as never, 'nearest', s as MoveRequest);
        return r.ok === false ? typeof r.message === 'string' : r.move.check.ok;
      }),
      { numRuns: 300 },
    );
  });
});

describe('the jerk-limited profile through the planner', () => {
  const from: JointVector = [0, 0, 0];
  const to: JointVector = [deg(90), deg(-60), deg(30)];
  it("'auto' takes the arm's jerk limit: the shortest whole-period duration, every joint together", () => {
    const r = planJointMove(PAPER, from, to, { ...DEFAULT_MOVE, profile: 'jerk', duration: 'auto' });
    if (!r.ok) throw new Error(r.message);
    const tmin = minDuration(from, to, {
      maxSpeed: PAPER.maxSpeed,
      maxAccel: PAPER.maxAccel,
      maxJerk: armJerk(PAPER),
      profile: 'jerk',
    });
    expect(r.move.duration).toBeCloseTo(Math.ceil(tmin / 0.02 - 1e-9) * 0.02, 12);
    expect(r.move.traj.q[r.move.traj.q.length - 1]).toEqual(to);
    // A stiffer arm (a larger jerk limit) is faster: the limit is read from the arm.
    const stiff = planJointMove({ ...PAPER, maxJerk: [3000, 3000, 3000] }, from, to, {
      ...DEFAULT_MOVE,
      profile: 'jerk',
      duration: 'auto',
    });
    expect(stiff.ok && stiff.move.duration).toBeLessThan(r.move.duration);
  });
  it('a set duration plans the normalised S-curve, and a Cartesian line takes it too', () => {
    const r = planJointMove(PAPER, from, to, { ...DEFAULT_MOVE, profile: 'jerk', duration: 2 });
    expect(r.ok && r.move.duration).toBe(2);
    const line = planMove(PAPER, PAPER.home, { x: 16, y: 10, phi: deg(45) }, 'nearest', {
      ...DEFAULT_MOVE,
      profile: 'jerk',
      space: 'cartesian',
      duration: 'auto',
    });
    expect(line.ok).toBe(true);
  });
});
