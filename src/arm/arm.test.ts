import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import {
  PAPER,
  PAPER_PEN_HOLDER,
  PRESETS,
  angleDiff,
  armById,
  assertArm,
  deg,
  ensureArm,
  toDeg,
  validateArm,
  validateChain,
  wrapAngle,
  MAX_JOINT_LIMIT_RAD,
  MG995_JERK_RAD_S3,
  armJerk,
} from './index';
import { InputError } from '../errors';
import type { ArmModel } from './model';

describe('presets', () => {
  it('PAPER is Table 1 with joint 2 reversed', () => {
    expect(PAPER.links).toEqual([10.5, 9.8, 1]);
    expect(PAPER.limits.map((r) => r.map((v) => +toDeg(v).toFixed(9)))).toEqual([
      [0, 180],
      [-120, 0],
      [0, 150],
    ]);
    expect(PAPER.limits[0][1]).toBe(Math.PI);
    expect(PAPER.home).toEqual([0, 0, 0]);
  });
  it('every preset validates and is listed, default first', () => {
    expect(PRESETS[0]).toBe(PAPER);
    expect(PRESETS).toContain(PAPER_PEN_HOLDER);
    for (const p of PRESETS) expect(validateArm(p).ok).toBe(true);
    expect(armById('paper')).toBe(PAPER);
    expect(armById('Paper, 10 cm pen holder')).toBe(PAPER_PEN_HOLDER);
    expect(armById('nope')).toBeUndefined();
  });
});

describe('validateArm', () => {
  const bad = (patch: Record<string, unknown>) => {
    const v = validateArm({ ...PAPER, ...patch });
    expect(v.ok).toBe(false);
    return v.ok ? [] : v.errors;
  };
  it('names the field, the value and what is allowed', () => {
    expect(bad({ links: [10.5, 9.8, -1] })).toEqual([
      'links[2] must be a positive finite length in cm, got -1',
    ]);
    expect(bad({ links: [NaN, 9.8, 1] })).toEqual([
      'links[0] must be a positive finite length in cm, got NaN',
    ]);
    expect(bad({ links: [10, Infinity, 1] })).toEqual([
      'links[1] must be a positive finite length in cm, got Infinity',
    ]);
    expect(bad({ links: [10, 9.8] })).toEqual(['links must have exactly 3 entries (one per joint), got 2']);
    expect(bad({ maxSpeed: [1, 0, 1] })[0]).toMatch(
      /^maxSpeed\[1\] must be a positive finite speed in rad\/s, got 0/,
    );
    expect(bad({ name: '' })[0]).toMatch(/^name must be a non-empty string/);
  });
  it('checks min < max and home within limits', () => {
    const e = bad({ limits: [PAPER.limits[0], [0, 0], PAPER.limits[2]] });
    expect(e[0]).toMatch(/^limits\[1\] min must be less than max, got min = 0 rad/);
    expect(bad({ limits: [PAPER.limits[0], PAPER.limits[1]] })[0]).toMatch(/limits must have exactly 3/);
    expect(bad({ home: [deg(-10), 0, 0] })[0]).toMatch(/^home\[0\] must lie within limits\[0\]/);
  });
  it('rejects non-objects and reports every problem at once', () => {
    expect(validateArm(null)).toEqual({ ok: false, errors: ['arm model must be an object, got null'] });
    expect(bad({ links: [0, 0, 0], maxAccel: 'fast' })).toHaveLength(4);
  });
  it('assertArm throws an InputError carrying every message', () => {
    try {
      assertArm({ ...PAPER, links: [1, 2, -3] });
      expect.unreachable();
    } catch (e) {
      expect(e).toBeInstanceOf(InputError);
      expect((e as InputError).message).toContain('links[2]');
      expect((e as InputError).field).toBe('arm');
    }
  });
});

describe('units', () => {
  it('converts and wraps', () => {
    expect(deg(180)).toBe(Math.PI);
    expect(toDeg(Math.PI / 2)).toBe(90);
    expect(wrapAngle(Math.PI)).toBe(Math.PI);
    expect(wrapAngle(-Math.PI)).toBe(Math.PI);
    expect(wrapAngle(3 * Math.PI)).toBeCloseTo(Math.PI, 14);
    expect(wrapAngle(deg(190))).toBeCloseTo(deg(-170), 14);
    expect(wrapAngle(1)).toBe(1);
  });
});

describe('validateArm: properties', () => {
  const badNumber = fc.constantFrom(
    NaN,
    Infinity,
    -Infinity,
    -1,
    0,
    '3' as unknown as number,
    null as unknown as number,
  );
  it('any non-positive or non-finite length, speed or acceleration is reported by field and value', () => {
    fc.assert(
      fc.property(
        fc.constantFrom('links', 'maxSpeed', 'maxAccel'),
        fc.integer({ min: 0, max: 2 }),
        badNumber,
        (field, i, v) => {
          const arr = [...PAPER[field]] as unknown[];
          arr[i] = v;
          const r = validateArm({ ...PAPER, [field]: arr });
          return (
            !r.ok &&
            r.errors.length === 1 &&
            r.errors[0]!.startsWith(`${field}[${i}] must be a positive finite`)
          );
        },
      ),
    );
  });
  it('any limits pair with min >= max or a non-finite end is reported', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 0, max: 2 }),
        fc.double({ min: -10, max: 10, noNaN: true }),
        fc.double({ min: 0, max: 10, noNaN: true }),
        (i, hi, gap) => {
          const limits = [...PAPER.limits] as [number, number][];
          limits[i] = [hi + gap, hi];
          const r = validateArm({ ...PAPER, limits, home: [NaN, 0, 0] });
          return !r.ok && r.errors.some((e) => e.startsWith(`limits[${i}] min must be less than max`));
        },
      ),
    );
    const r = validateArm({ ...PAPER, limits: [[0, NaN], PAPER.limits[1], PAPER.limits[2]] });
    expect(r.ok ? [] : r.errors).toEqual(['limits[0][1] (max) must be a finite angle in radians, got NaN']);
  });
  it('a limit more than 10 turns from zero is refused, naming the field, the value and the range', () => {
    // 1e308 and 1e9 rad were accepted; past about 1e9 rad rounding put plans' ends centimetres off.
    const range = 'must be from -62.8319 to 62.8319 rad (10 turns either way, ±3600 deg), got';
    for (const [lo, hi, errors] of [
      [-1e308, 1e308, [`limits[0][0] (min) ${range} -1e+308 rad`, `limits[0][1] (max) ${range} 1e+308 rad`]],
      [0, 1e9, [`limits[0][1] (max) ${range} 1000000000 rad`]],
      [-20 * Math.PI - 1e-9, 0, [`limits[0][0] (min) ${range} -62.8319 rad`]],
      [0, 63, [`limits[0][1] (max) ${range} 63 rad`]],
    ] as const) {
      const limits = [[lo, hi], PAPER.limits[1], PAPER.limits[2]];
      const r = validateArm({ ...PAPER, limits });
      expect(r.ok ? [] : r.errors).toEqual(errors);
      const c = validateChain({ links: PAPER.links, limits });
      expect(c.ok ? [] : c.errors).toEqual(errors);
    }
    const wide = validateArm({
      ...PAPER,
      limits: [[-MAX_JOINT_LIMIT_RAD, MAX_JOINT_LIMIT_RAD], ...PAPER.limits.slice(1)],
    });
    expect(wide.ok).toBe(true);
    expect(MAX_JOINT_LIMIT_RAD).toBe(20 * Math.PI);
  });
  it('wrong array lengths and types are reported', () => {
    const r = validateArm({
      ...PAPER,
      home: [0, 0, 0, 0],
      maxAccel: 5,
      limits: [
        [0, 1, 2],
        [0, 1],
        [0, 1],
      ],
    });
    expect(r.ok ? [] : r.errors).toEqual([
      'maxAccel must be an array of 3 acceleration in rad/s^2, got 5',
      'home must have exactly 3 entries (one per joint), got 4',
      'limits[0] must be a [min, max] pair in radians, got [0,1,2]',
    ]);
  });
  it('returns a frozen copy that the kinematics accept', () => {
    const v = validateArm(JSON.parse(JSON.stringify(PAPER)));
    expect(v.ok).toBe(true);
    if (v.ok) {
      expect(Object.isFrozen(v.arm) && Object.isFrozen(v.arm.links)).toBe(true);
      expect(v.arm).toEqual(PAPER);
    }
  });
});

describe('wrapAngle and angleDiff: properties', () => {
  it('wraps into (-pi, pi] by whole turns and is idempotent', () => {
    fc.assert(
      fc.property(fc.double({ min: -1e4, max: 1e4, noNaN: true }), (a) => {
        const w = wrapAngle(a);
        const turns = (a - w) / (2 * Math.PI);
        return (
          w > -Math.PI && w <= Math.PI && Math.abs(turns - Math.round(turns)) < 1e-9 && wrapAngle(w) === w
        );
      }),
      { numRuns: 2000 },
    );
  });
  it('angleDiff is the short way round', () => {
    expect(angleDiff(deg(170), deg(-170))).toBeCloseTo(deg(20), 14);
    expect(angleDiff(deg(-170), deg(170))).toBeCloseTo(deg(-20), 14);
    expect(wrapAngle(NaN)).toBeNaN();
  });
});

describe('ensureArm', () => {
  it('refuses null and undefined before any arm was used, and after', () => {
    expect(() => ensureArm(null as unknown as ArmModel)).toThrow(InputError);
    expect(ensureArm(PAPER)).toBe(PAPER);
    expect(() => ensureArm(undefined as unknown as ArmModel)).toThrow(InputError);
    expect(() => ensureArm({ ...PAPER, links: [1, -1, 1] })).toThrow(/links\[1\]/);
  });
});

describe('the jerk limit', () => {
  it('the presets carry the MG995 default; an arm without one gets it; a bad one is refused like the others', () => {
    expect(PAPER.maxJerk).toEqual([MG995_JERK_RAD_S3, MG995_JERK_RAD_S3, MG995_JERK_RAD_S3]);
    const { maxJerk: _, ...old } = PAPER;
    const v = validateArm(old);
    expect(v.ok && armJerk(v.arm)).toEqual(PAPER.maxJerk);
    const bad = validateArm({ ...PAPER, maxJerk: [300, 0, Infinity] });
    expect(bad.ok).toBe(false);
    if (!bad.ok) {
      expect(bad.errors).toContain('maxJerk[1] must be a positive finite jerk in rad/s^3, got 0');
      expect(bad.errors).toContain('maxJerk[2] must be a positive finite jerk in rad/s^3, got Infinity');
    }
    expect(validateArm({ ...PAPER, maxJerk: [1, 2] }).ok).toBe(false);
    const ok = validateArm({ ...PAPER, maxJerk: [100, 200, 300] });
    expect(ok.ok && ok.arm.maxJerk).toEqual([100, 200, 300]);
  });
});
