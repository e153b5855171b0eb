import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER } from '../arm/presets';
import { withinRange } from '../arm/limits';
import { forward } from '../kinematics';
import { FONTS } from '../writing/font';
import {
  checkProgram,
  emptyProgram,
  MAX_STEPS,
  PAPER_WRITING_DEMO,
  parseProgram,
  parseStep,
  programToJson,
  type Program,
  type Step,
} from './index';
import { PROGRAM_FONTS } from './types';
import { compileStep, type CheckedStep, type CompiledStep } from './check';
import { DEFAULT_MOVE } from '../app/plan';

const prog = (steps: unknown[], extra: Record<string, unknown> = {}) => ({
  arm3r: 'program',
  version: 1,
  name: 'test',
  steps,
  ...extra,
});

const refused = (input: unknown) => {
  const r = parseProgram(input);
  if (r.ok) throw new Error('expected a refusal');
  return r;
};

describe('parseProgram', () => {
  it('reads back what programToJson wrote, and the example program', () => {
    const text = programToJson(PAPER_WRITING_DEMO);
    const r = parseProgram(text);
    expect(r).toEqual({ ok: true, program: PAPER_WRITING_DEMO });
    expect(parseProgram(JSON.parse(text))).toEqual(r);
  });

  it('offers the writing fonts there are, by id', () => {
    expect([...PROGRAM_FONTS].sort()).toEqual(Object.keys(FONTS).sort());
    expect(refused(prog([{ kind: 'write', text: 'a', font: 'comic' }])).message).toMatch(
      /font must be one of arm3r, hershey, got "comic"/,
    );
  });

  it('says what a file is not', () => {
    expect(refused('{"steps": [').message).toMatch(/not JSON/);
    expect(refused({ steps: [] }).message).toMatch(/not an Arm3R program/);
    expect(refused(prog([], { version: 2 })).message).toMatch(
      /version 2, saved by a newer Arm3R; this page reads version 1/,
    );
    expect(refused(prog([], { version: '1' })).message).toMatch(/version must be 1, got "1"/);
    expect(refused(prog([], { colour: 'red' })).message).toMatch(
      /unknown field "colour"; allowed: arm3r, version, name, steps/,
    );
  });

  it('names the step, the field as the page shows it, the value and what is allowed', () => {
    const move = (pose: unknown) => prog([{ kind: 'home' }, { kind: 'move', pose }]);
    let r = refused(move({ x: '12cm', y: 10, phi: 90 }));
    expect(r.step).toBe(2);
    expect(r.message).toBe('step 2 (move): x must be a number of cm from -1000 to 1000, got "12cm"');
    r = refused(move({ x: 12, y: 10, phi: NaN }));
    expect(r.message).toMatch(/^step 2 \(move\): φ must be a number of ° from -720 to 720, got NaN/);
    r = refused(move({ x: 12, y: 10 }));
    expect(r.message).toMatch(/φ must be .* got nothing/);
    r = refused(prog([{ kind: 'joints', q: [0, -200000, 0] }]));
    expect(r.message).toMatch(/^step 1 \(joints\): θ2 must be a number of ° from -720 to 720, got -200000/);
    r = refused(prog([{ kind: 'move', pose: { x: 1, y: 1, phi: 0 }, duration: 1e-300 }]));
    expect(r.message).toMatch(/duration must be a number of s \(or "auto"\) from 0.005 to 300, got 1e-300/);
    r = refused(prog([{ kind: 'dance' }]));
    expect(r.message).toMatch(
      /kind must be one of move, joints, line, via, pen, wait, write, home, got "dance"/,
    );
    r = refused(prog([{ kind: 'pen', pen: 'sideways' }]));
    expect(r.message).toMatch(/pen must be one of up, down/);
    r = refused(prog([{ kind: 'wait', seconds: 3600 }]));
    expect(r.message).toMatch(/seconds must be a number of s from 0 to 300, got 3600/);
    r = refused(prog([{ kind: 'write', text: '   ' }]));
    expect(r.message).toMatch(/text is empty/);
    r = refused(prog([{ kind: 'write', text: '4'.repeat(201) }]));
    expect(r.message).toMatch(/text is 201 characters long; at most 200/);
    r = refused(prog([{ kind: 'home', speed: 3 }]));
    expect(r.message).toMatch(/a home step has an unknown field "speed"; allowed: kind, profile, duration/);
  });

  it('is bounded: size, steps and via points are refused past their limits, in linear time', () => {
    expect(refused('x'.repeat(300_000)).message).toMatch(/300000 characters long; at most 256000/);
    const many = Array.from({ length: MAX_STEPS + 1 }, () => ({ kind: 'home' }));
    expect(refused(prog(many)).message).toMatch(/501 steps; at most 500/);
    const pts = Array.from({ length: 51 }, () => ({ x: 1, y: 1, phi: 0 }));
    expect(refused(prog([{ kind: 'via', points: pts }])).message).toMatch(
      /points must be a list of 1 to 50 poses, got a list of 51/,
    );
    // A deeply nested value where a number belongs is refused at the first level it is read.
    let deep: unknown = 1;
    for (let i = 0; i < 10_000; i++) deep = { x: deep };
    expect(refused(prog([{ kind: 'move', pose: { x: deep, y: 0, phi: 0 } }])).message).toMatch(
      /x must be a number/,
    );
  });
});

describe('parseProgram on hostile input', () => {
  const markup = '<img src=x onerror=alert(1)>';
  /** No refusal may carry markup or a long piece of the input. */
  const safe = (message: string) => {
    expect(message).not.toMatch(/[<>&`\\]/);
    expect(message).not.toMatch(/onerror|\[object Object\]|call stack/i);
  };

  it('a step kind, a field name or a value of markup is described, never quoted', () => {
    for (const input of [
      prog([{ kind: markup }]),
      prog([{ kind: 'home', [markup]: 1 }]),
      prog([{ kind: 'pen', pen: markup }]),
      prog([{ kind: 'move', pose: { x: markup, y: 0, phi: 0 } }]),
      prog([], { version: markup }),
      prog([], { [markup]: 1 }),
    ]) {
      const r = refused(input);
      safe(r.message);
      if (r.field !== undefined) safe(r.field);
    }
    expect(refused(prog([{ kind: markup }])).message).toBe(
      'step 1: kind must be one of move, joints, line, via, pen, wait, write, home, got a string containing U+003C (less-than sign)',
    );
    expect(refused(prog([{ kind: markup.repeat(2) }])).message).toMatch(
      /^step 1: kind must be .*, got a 56-character string$/,
    );
  });

  it('100,000 nested lists, as text or as an object, are refused in the page’s words', () => {
    const text = `{"arm3r":"program","version":1,"steps":[${'['.repeat(100_000)}${']'.repeat(100_000)}]}`;
    for (const input of [text, JSON.parse(text) as unknown]) {
      const r = refused(input);
      safe(r.message);
      expect(r.message).toMatch(/^step 1: the step must be an object with a kind .*, got a list of 1$/);
    }
    let deep: unknown[] = [];
    for (let i = 0; i < 100_000; i++) deep = [deep];
    const r = refused(prog([{ kind: 'joints', q: deep }]));
    expect(r.message).toBe(
      'step 1 (joints): q must be three joint angles [θ1, θ2, θ3] in degrees, got a list of 1',
    );
  });

  it('a deep or cyclic object is named as an object, not “[object Object]”', () => {
    const cyclic: Record<string, unknown> = { x: 1 };
    cyclic.self = cyclic;
    let deep: unknown = 1;
    for (let i = 0; i < 100_000; i++) deep = { x: deep };
    for (const v of [cyclic, deep]) {
      const r = refused(prog([{ kind: 'move', pose: { x: v, y: 0, phi: 0 } }]));
      safe(r.message);
      expect(r.message).toBe('step 1 (move): x must be a number of cm from -1000 to 1000, got an object');
    }
    const r = refused(prog([cyclic]));
    expect(r.message).toMatch(/^step 1: kind must be one of .*, got nothing$/);
  });

  it('never throws on getters that throw, Proxies and revoked Proxies: they are refused as not plain data', () => {
    const boom = () => {
      throw new Error(markup);
    };
    const getter = (key: string, base: Record<string, unknown>) =>
      Object.defineProperty({ ...base }, key, { get: boom, enumerable: true });
    const trapAll = new Proxy({}, { get: boom, ownKeys: boom, getOwnPropertyDescriptor: boom, has: boom });
    const revoked = Proxy.revocable({}, {});
    revoked.revoke();
    const inputs: unknown[] = [
      getter('version', { arm3r: 'program' }),
      getter('steps', { arm3r: 'program', version: 1 }),
      prog([getter('kind', {})]),
      prog([getter('pose', { kind: 'move' })]),
      prog([{ kind: 'joints', q: new Proxy([1, 2, 3], { get: boom }) }]),
      prog([trapAll]),
      trapAll,
      revoked.proxy,
      prog([revoked.proxy]),
      prog([{ kind: 'move', pose: revoked.proxy }]),
      {
        arm3r: 'program',
        version: 1,
        steps: new Proxy([], { get: (_t, k) => (k === 'length' ? 1e9 : undefined) }),
      },
    ];
    for (const input of inputs) {
      let r: ReturnType<typeof parseProgram> | undefined;
      expect(() => (r = parseProgram(input))).not.toThrow();
      expect(r!.ok).toBe(false);
      if (r!.ok) continue;
      safe(r!.message);
    }
    expect(refused(prog([getter('kind', {})])).message).toBe(
      'step 1: a field of it cannot be read (a getter or a Proxy that throws); a program is plain data, as a JSON file holds it',
    );
    expect(refused(trapAll).message).toMatch(/^this is not a program: a field of it cannot be read/);
    expect(parseStep(revoked.proxy)).toMatchObject({
      ok: false,
      message: expect.stringMatching(/cannot be read/),
    });
  });
});

const demoFromHome = () => checkProgram(PAPER, PAPER_WRITING_DEMO, { start: PAPER.home });

/** The jobs of checked steps, as a run makes them (compileStep). */
const jobs = (steps: readonly CheckedStep[]): CompiledStep[] =>
  steps.map((s) => {
    const c = compileStep(PAPER, s);
    if (!c.ok) throw new Error(c.message);
    return c.step;
  });

describe('checkProgram', () => {
  it('plans the paper’s writing demo from home: every step a job, ending home', () => {
    const r = demoFromHome();
    if (!r.ok) throw new Error(r.message);
    const compiled = jobs(r.steps);
    expect(compiled.map((s) => s.job.kind)).toEqual(['home', 'move', 'writing', 'wait', 'home']);
    expect(r.steps.map((s) => s.label)).toEqual([
      'Home',
      'Move to (12, 10, 90°)',
      'Write “42”',
      'Wait 1 s',
      'Home',
    ]);
    const move = r.steps[1]!;
    const p = forward(PAPER, move.endQ);
    expect(p.x).toBeCloseTo(12, 6);
    expect(p.y).toBeCloseTo(10, 6);
    expect(move.durationS).toBe(2);
    // The wait holds where the writing ended, for a second.
    const wait = compiled[3]!;
    expect(wait.endQ).toEqual(r.steps[2]!.endQ);
    expect(wait.samples).toBe(11);
    if (wait.job.action.type !== 'stream') throw new Error('a wait streams a held pose');
    expect((wait.job.action.plan.setpoints.length - 1) * wait.job.action.plan.periodS).toBeCloseTo(1, 9);
    expect(r.endQ.every((v, j) => Math.abs(v - PAPER.home[j]!) < 1e-9)).toBe(true);
    expect(Number.isFinite(r.durationS) && r.durationS > 5).toBe(true);
  });

  const check = (steps: Step[]) =>
    checkProgram(PAPER, { ...emptyProgram('t'), steps } as Program, { start: PAPER.home });

  it('refuses the whole program at the first step the arm cannot do, saying which and why', () => {
    const far = check([
      { kind: 'move', pose: { x: 12, y: 10, phi: 90 } },
      { kind: 'line', pose: { x: 40, y: 0, phi: 0 } },
      { kind: 'home' },
    ]);
    expect(far.ok).toBe(false);
    if (far.ok) return;
    expect(far.step).toBe(2);
    expect(far.message).toMatch(/^step 2 \(Line to \(40, 0, 0°\)\): .*reach/);
    expect(far.steps).toHaveLength(1);

    const fast = check([{ kind: 'move', pose: { x: 12, y: 10, phi: 90 }, duration: 0.1 }]);
    expect(fast.ok).toBe(false);
    if (!fast.ok)
      expect(fast.message).toMatch(
        /^step 1 \(Move to \(12, 10, 90°\)\): 0.1 s is too fast for θ\d.*shortest/,
      );

    const limits = check([{ kind: 'joints', q: [90, 30, 0] }]);
    expect(limits.ok).toBe(false);
    if (!limits.ok) expect(limits.message).toMatch(/^step 1 \(Joints to \(90°, 30°, 0°\)\): .*θ2/);

    const empty = check([]);
    expect(empty).toMatchObject({ ok: false, step: 0, message: expect.stringMatching(/no steps/) });
  });

  it('carries the pen through the steps: moves after pen down stream with the pen down', () => {
    const r = check([
      { kind: 'move', pose: { x: 12, y: 10, phi: 90 } },
      { kind: 'pen', pen: 'down' },
      { kind: 'line', pose: { x: 12, y: 14, phi: 90 } },
      { kind: 'pen', pen: 'up' },
      { kind: 'home' },
    ]);
    if (!r.ok) throw new Error(r.message);
    const pens = jobs(r.steps).map((s) =>
      s.job.action.type === 'stream'
        ? [...new Set(s.job.action.plan.setpoints.map((p) => p.pen))].join()
        : s.job.action.type,
    );
    expect(pens).toEqual(['up', 'pen', 'down', 'pen', 'up']);
  });

  it('every program it passes streams only finite joint angles within the joint limits (random moves)', () => {
    const poseArb = fc.record({
      x: fc.double({ min: -25, max: 25, noNaN: true }),
      y: fc.double({ min: -5, max: 25, noNaN: true }),
      phi: fc.double({ min: -180, max: 180, noNaN: true }),
    });
    const stepArb: fc.Arbitrary<Step> = fc.oneof(
      poseArb.map((pose) => ({ kind: 'move' as const, pose })),
      poseArb.map((pose) => ({ kind: 'line' as const, pose, duration: 4 })),
      fc
        .tuple(fc.double({ min: -10, max: 190, noNaN: true }), fc.double({ min: -130, max: 10, noNaN: true }))
        .map(([a, b]) => ({ kind: 'joints' as const, q: [a, b, 30] as [number, number, number] })),
      fc.constant({ kind: 'home' as const }),
    );
    fc.assert(
      fc.property(fc.array(stepArb, { minLength: 1, maxLength: 4 }), (steps) => {
        const r = check(steps);
        if (!r.ok) {
          expect(r.message).toMatch(/^step \d+ \(.+\): \S/);
          return;
        }
        for (const s of jobs(r.steps)) {
          if (s.job.action.type !== 'stream') continue;
          for (const sp of s.job.action.plan.setpoints)
            sp.q.forEach((v, j) => {
              expect(Number.isFinite(v)).toBe(true);
              // The one joint-limit check (src/arm/limits.ts), which every door to the arm applies.
              expect(withinRange(v, PAPER.limits[j]![0], PAPER.limits[j]![1])).toBe(true);
            });
        }
      }),
      { numRuns: 40, seed: 12 },
    );
  });

  it('plans from a later step (stepping after the arm was moved), keeping the program’s step numbers', () => {
    const steps: Step[] = [
      { kind: 'move', pose: { x: 12, y: 10, phi: 90 } },
      { kind: 'move', pose: { x: 0, y: 17, phi: 90 } },
      { kind: 'line', pose: { x: 40, y: 0, phi: 0 } },
    ];
    const p = { ...emptyProgram('t'), steps } as Program;
    const start = [0.5, -1, 1] as const;
    const r = checkProgram(PAPER, p, { start, from: 1 });
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.step).toBe(3);
    expect(r.message).toMatch(/^step 3 \(Line to \(40, 0, 0°\)\): /);
    expect(r.steps.map((s) => s.index)).toEqual([1]);
    const first = jobs(r.steps)[0]!.job.action;
    if (first.type !== 'stream') throw new Error('a move streams');
    expect(first.plan.setpoints[0]!.q).toEqual(start);
    const past = checkProgram(PAPER, p, { start, from: 3 });
    expect(past).toMatchObject({ ok: false, step: 0, message: expect.stringMatching(/no step 4/) });
  });

  it('a write step places the text where it says and lifts the pen at the end', () => {
    const r = check([{ kind: 'write', text: '7', x: 0, y: 17, height: 2 }]);
    if (!r.ok) throw new Error(r.message);
    const w = jobs(r.steps)[0]!;
    expect(w.endPen).toBe('up');
    if (w.job.action.type !== 'stream') throw new Error('writing streams');
    const sps = w.job.action.plan.setpoints;
    expect(sps.some((p) => p.pen === 'down')).toBe(true);
    expect(sps.at(-1)!.pen).toBe('up');
    const down = sps.filter((p) => p.pen === 'down').map((p) => forward(PAPER, p.q));
    for (const p of down) {
      expect(Math.abs(p.x)).toBeLessThan(2);
      expect(Math.abs(p.y - 17)).toBeLessThan(2);
    }
  });

  describe('a whole program is bounded: an hour, 200,000 setpoints', () => {
    const joints300 = (i: number): Step => ({
      kind: 'joints',
      q: i % 2 ? [0, 0, 0] : [30, -30, 30],
      duration: 300,
    });

    it('500 joint moves or 500 waits of 300 s are refused as they are read, at the 13th', () => {
      for (const make of [joints300, (): Step => ({ kind: 'wait', seconds: 300 })]) {
        const steps = Array.from({ length: 500 }, (_, i) => make(i));
        const r = refused(prog(steps));
        expect(r).toMatchObject({ step: 13, field: 'steps' });
        expect(r.message).toBe(
          `step 13 (${steps[0]!.kind}): the program's waits and durations add up to 3900 s by this step; ` +
            'a whole program lasts at most 3600 s (one hour: a lesson is under an hour); split it into shorter programs or shorten its waits and moves',
        );
      }
      // An hour exactly is a lesson.
      expect(parseProgram(prog(Array.from({ length: 12 }, () => ({ kind: 'wait', seconds: 300 })))).ok).toBe(
        true,
      );
    });

    it('the checker bounds the planned total too (moves without a duration, writing), one step at a time', () => {
      const start = [0.5, -1, 1] as const;
      const waits: Step[] = Array.from({ length: 12 }, () => ({ kind: 'wait', seconds: 300 }));
      const r = checkProgram(PAPER, { ...emptyProgram('t'), steps: [...waits, { kind: 'home' }] }, { start });
      expect(r).toMatchObject({ ok: false, step: 13 });
      if (r.ok) return;
      expect(r.message).toMatch(
        /^step 13 \(Home\): the program lasts 360\d s by the end of this step; a whole program lasts at most 3600 s \(one hour/,
      );
      expect(r.steps).toHaveLength(12);
      // Unvalidated, a 13th long wait is refused before it is planned.
      const more = checkProgram(PAPER, { ...emptyProgram('t'), steps: [...waits, ...waits] }, { start });
      expect(more).toMatchObject({ ok: false, step: 13, reason: expect.stringMatching(/lasts 3900 s/) });
    });

    it('and the setpoints streamed: at the firmware’s fastest period, 1000 s', { timeout: 60_000 }, () => {
      const steps = Array.from({ length: 4 }, (_, i) => ({ ...joints300(i), duration: 250 }));
      const r = checkProgram(PAPER, { ...emptyProgram('t'), steps } as Program, {
        start: PAPER.home,
        settings: { ...DEFAULT_MOVE, periodS: 0.005 },
      });
      expect(r).toMatchObject({ ok: false, step: 4 });
      if (!r.ok)
        expect(r.reason).toBe(
          "the program streams 200004 setpoints by the end of this step; a whole program streams at most 200000 (an hour at the page's 20 ms period)",
        );
    });

    it('keeps no plan: a check of three 5-minute moves is a few numbers per step', () => {
      const steps = [joints300(0), joints300(1), joints300(2)];
      const r = checkProgram(PAPER, { ...emptyProgram('t'), steps } as Program, { start: PAPER.home });
      if (!r.ok) throw new Error(r.message);
      expect(r.samples).toBe(3 * 15_001);
      expect(r.durationS).toBe(900);
      // Each step's start, end, duration and count; 45,003 setpoints would be megabytes of JSON.
      expect(JSON.stringify(r).length).toBeLessThan(2000);
      // Compiling a checked step plans it again from the same start: the same job the check measured.
      const c = compileStep(PAPER, r.steps[1]!);
      if (!c.ok) throw new Error(c.message);
      if (c.step.job.action.type !== 'stream') throw new Error('a move streams');
      expect(c.step.job.action.plan.setpoints).toHaveLength(15_001);
      expect(c.step.job.action.plan.setpoints[0]!.q).toEqual(r.steps[0]!.endQ);
      expect(c.step.move?.duration).toBe(300);
    });
  });
});
