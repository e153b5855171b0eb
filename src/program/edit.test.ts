/**
 * Editing and teaching as the Program panel does: edits return new programs and leave the old one
 * alone, stay within MAX_STEPS, and a taught step replays to the pose (and elbow) it was taught at.
 */
import { describe, expect, it } from 'vitest';
import { deg, type JointVector } from '../arm';
import { PAPER } from '../arm/presets';
import { forward } from '../kinematics';
import { checkProgram } from './check';
import { deleteStep, duplicateStep, insertStep, moveStep, replaceStep } from './edit';
import { elbowOf, pagePoseOf, teachStep } from './teach';
import type { Program, Step } from './types';
import { MAX_STEPS, emptyProgram } from './validate';

const wait = (seconds: number): Step => ({ kind: 'wait', seconds });
const withSteps = (steps: Step[]): Program => ({ ...emptyProgram('t'), steps });
const secondsOf = (p: Program) => p.steps.map((s) => (s.kind === 'wait' ? s.seconds : NaN));

describe('program edits', () => {
  const p = withSteps([wait(1), wait(2), wait(3)]);

  it('insert, replace, move, duplicate and delete, leaving the program given unchanged', () => {
    const ins = insertStep(p, wait(9), 1);
    expect(ins.ok && secondsOf(ins.program)).toEqual([1, 9, 2, 3]);
    const end = insertStep(p, wait(9));
    expect(end.ok && secondsOf(end.program)).toEqual([1, 2, 3, 9]);
    expect(secondsOf(replaceStep(p, 2, wait(7)))).toEqual([1, 2, 7]);
    expect(secondsOf(moveStep(p, 0, 1))).toEqual([2, 1, 3]);
    expect(secondsOf(moveStep(p, 2, -1))).toEqual([1, 3, 2]);
    const dup = duplicateStep(p, 1);
    expect(dup.ok && secondsOf(dup.program)).toEqual([1, 2, 2, 3]);
    expect(secondsOf(deleteStep(p, 0))).toEqual([2, 3]);
    expect(secondsOf(p)).toEqual([1, 2, 3]);
  });

  it('does nothing out of range', () => {
    expect(moveStep(p, 0, -1)).toBe(p);
    expect(moveStep(p, 2, 1)).toBe(p);
    expect(replaceStep(p, 3, wait(5))).toBe(p);
    expect(deleteStep(p, -1)).toBe(p);
  });

  it('refuses to grow a full program past MAX_STEPS, saying why', () => {
    const full = withSteps(Array.from({ length: MAX_STEPS }, () => wait(1)));
    const r = insertStep(full, wait(2));
    expect(r.ok).toBe(false);
    expect(!r.ok && r.message).toMatch(new RegExp(`${MAX_STEPS} steps, the most it can hold`));
    expect(duplicateStep(full, 0).ok).toBe(false);
  });
});

describe('teach', () => {
  const q: JointVector = [deg(30), deg(-50), deg(40)];

  it('records the pen pose in page units, rounded to 0.01, with the elbow the arm had', () => {
    const s = teachStep(PAPER, q, 'move');
    const p = forward(PAPER, q);
    expect(s.kind).toBe('move');
    if (s.kind !== 'move') return;
    expect(s.pose.x).toBeCloseTo(p.x, 2);
    expect(s.pose.y).toBeCloseTo(p.y, 2);
    expect(s.pose.phi).toBeCloseTo(20, 6);
    expect(s.elbow).toBe('up');
    expect(elbowOf([0, deg(40), 0])).toBe('down');
    expect(elbowOf([0, 0, 0])).toBe('nearest');
    expect(pagePoseOf(PAPER, [0, 0, 0])).toEqual({ x: 21.3, y: 0, phi: 0 });
  });

  it('a joint step keeps the angles in degrees', () => {
    expect(teachStep(PAPER, q, 'joints')).toEqual({ kind: 'joints', q: [30, -50, 40] });
  });

  it('a taught move replays to where it was taught, on the same elbow', () => {
    const taught = teachStep(PAPER, q, 'move');
    const c = checkProgram(PAPER, withSteps([taught]), { start: PAPER.home, pen: 'up' });
    expect(c.ok).toBe(true);
    if (!c.ok) return;
    const end = c.steps[0]!.endQ;
    end.forEach((v, j) => expect(v).toBeCloseTo(q[j]!, 3));
  });
});
