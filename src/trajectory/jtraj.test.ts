import { describe, expect, it } from 'vitest';
import { cubic, jtraj, lspb, quintic, timeVector } from './index';

const t = timeVector(2, 41);
const Q0 = [0, -0.5, 1];
const QF = [1.2, -1.5, 1];

describe('jtraj', () => {
  it('every joint follows the single-joint profile over the same times (rows = samples)', () => {
    for (const profile of ['cubic', 'quintic', 'lspb'] as const) {
      const tr = jtraj(Q0, QF, t, { profile });
      expect(tr.q).toHaveLength(41);
      expect(tr.q[0]).toEqual(Q0);
      expect(tr.q[40]).toEqual(QF);
      const one = profile === 'cubic' ? cubic : profile === 'quintic' ? quintic : lspb;
      for (let j = 0; j < 3; j++) {
        const s = one(Q0[j]!, QF[j]!, t);
        tr.q.forEach((row, k) => expect(row[j]).toBeCloseTo(s.q[k]!, 14));
        tr.qd.forEach((row, k) => expect(row[j]).toBeCloseTo(s.qd[k]!, 14));
        tr.qdd.forEach((row, k) => expect(row[j]).toBeCloseTo(s.qdd[k]!, 13));
      }
    }
  });

  it('lspb: per-joint V and per-joint phases; the motionless joint has none', () => {
    const tr = jtraj(Q0, QF, t, { profile: 'lspb', V: [0.8, -0.9, 0] });
    expect(tr.phases!.filter((p) => p.joint === 0).map((p) => p.name)).toEqual(['accel', 'cruise', 'decel']);
    expect(tr.phases!.some((p) => p.joint === 2)).toBe(false);
    expect(Math.max(...tr.qd.map((r) => Math.abs(r[1]!)))).toBeCloseTo(0.9, 14);
  });

  it('boundary velocities and accelerations', () => {
    const tr = jtraj(Q0, QF, t, { qd0: [0.1, 0, 0], qdf: [0, 0.2, 0], qdd0: [1, 0, 0], qddf: [0, 0, -1] });
    expect(tr.qd[0]).toEqual([0.1, 0, 0]);
    expect(tr.qd[40]).toEqual([0, 0.2, 0]);
    expect(tr.qdd[0]).toEqual([1, 0, 0]);
    expect(tr.qdd[40]).toEqual([0, 0, -1]);
  });

  it('validates, saying what is allowed', () => {
    expect(() => jtraj(Q0, [1, 2], t)).toThrow(/qf must have 3 elements \(one per joint\), got 2/);
    expect(() => jtraj([], [], t)).toThrow(/q0 must not be empty/);
    expect(() => jtraj(Q0, QF, t, { qd0: [0, 0] })).toThrow(/qd0 must have 3 elements/);
    expect(() => jtraj(Q0, QF, t, { profile: 'lspb', qd0: [0, 0, 0] })).toThrow(
      /qd0 applies to the cubic and quintic profiles only, not 'lspb'/,
    );
    expect(() => jtraj(Q0, QF, t, { profile: 'cubic', qdd0: [0, 0, 0] })).toThrow(
      /qdd0 applies to the quintic profile only/,
    );
    expect(() => jtraj(Q0, QF, t, { V: [1, 1, 1] })).toThrow(
      /V applies to the lspb profile only, not 'quintic'/,
    );
    expect(() => jtraj(Q0, QF, t, { profile: 'lspb', V: [0.1, 1, 1] })).toThrow(
      /joint 0: V must lie in \[0.6, 1.2\] per second/,
    );
    expect(() => jtraj(Q0, QF, [0, 1, 1])).toThrow(/strictly increasing/);
    expect(() => jtraj(Q0, QF, t, { profile: 'trapezoid' as never })).toThrow(
      /profile must be one of cubic, quintic, lspb/,
    );
  });
});
