import { describe, expect, it } from 'vitest';
import { PAPER } from '../arm/presets';
import { checkProgram, compileStep } from './check';
import { PAPER_WRITING_DEMO } from './examples';
import { packStep, unpackStep } from './pack';
import { rowsOf, toColumns } from '../app/move-columns';
import { serveProgramPlanner, type FromProgramPlanner, type ToProgramPlanner } from './planner-service';

describe('a compiled step packed for the page', () => {
  const check = checkProgram(PAPER, PAPER_WRITING_DEMO, { start: PAPER.home });
  if (!check.ok) throw new Error(check.message);
  const compiled = check.steps.map((s) => {
    const c = compileStep(PAPER, s);
    if (!c.ok) throw new Error(c.message);
    return c.step;
  });

  it('comes back as it was, through a structured clone with its buffers transferred', () => {
    for (const c of compiled) {
      const { packed, transfer } = packStep(c);
      const copy = structuredClone(packed, { transfer });
      // The same step, its move in columns (the page reads those; rowsOf gives the rows back).
      const back = unpackStep(copy);
      expect(back).toEqual({ ...c, move: c.move ? toColumns(c.move) : null });
      if (c.move) expect(rowsOf(back.move!.traj)).toEqual(c.move.traj);
      // Transferred, not copied: the worker's buffers are handed over.
      for (const b of transfer) expect(b.byteLength).toBe(0);
    }
  });

  it('the worker’s side answers a check with progress and a compile with the packed step', () => {
    const sent: FromProgramPlanner[] = [];
    let listener: ((ev: { data: ToProgramPlanner }) => void) | null = null;
    serveProgramPlanner({
      postMessage: (m) => sent.push(m),
      addEventListener: (_t, l) => (listener = l),
    });
    listener!({
      data: { type: 'check', id: 1, arm: PAPER, program: PAPER_WRITING_DEMO, options: { start: PAPER.home } },
    });
    expect(sent.map((m) => m.type)).toEqual([
      'progress',
      'progress',
      'progress',
      'progress',
      'progress',
      'checked',
    ]);
    expect(sent.at(-1)).toEqual({ type: 'checked', id: 1, check });
    listener!({ data: { type: 'compile', id: 2, arm: PAPER, step: check.steps[2]! } });
    const m = sent.at(-1)!;
    const c = compiled[2]!;
    expect(m.type === 'compiled' && m.result.ok && unpackStep(m.result.step)).toEqual({
      ...c,
      move: c.move ? toColumns(c.move) : null,
    });
  });
});
