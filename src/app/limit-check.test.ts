/**
 * The joint-limit check is one function (src/arm/limits.ts) with one tolerance and one message:
 * every door the same joint angle comes through says the same words and draws the line at the
 * same place.
 */
import { describe, expect, it } from 'vitest';
import { LIMIT_TOL_RAD, PAPER, deg, toDeg, type JointVector } from '../arm';
import { startOutsideRanges } from '../arm/start';
import { SimulatedArm } from '../connection/simulated';
import { manualClock } from '../../test-support/clock';
import { planWriting } from '../writing/toolpath';
import { layoutText, DEFAULT_AREA, DEFAULT_STYLE } from '../writing';
import { DEFAULT_MOVE } from './move';
import { planJointMove } from './plan';

const strokes = layoutText('1', DEFAULT_AREA, DEFAULT_STYLE).strokes;

/** What each door says of joints q (rad), with `field` as the name it gives them; null: accepted. */
async function doors(q: JointVector): Promise<Record<string, string | null>> {
  const r = planJointMove(PAPER, PAPER.home, q, DEFAULT_MOVE);
  const planner = r.ok ? null : r.field === 'target' ? r.message : `not a limit: ${r.message}`;
  const start = startOutsideRanges(PAPER, q.map(toDeg), 'target');
  let writing: string | null = null;
  try {
    const w = planWriting(PAPER, strokes, { start: q });
    if (!w.ok && /outside/.test(w.message)) writing = w.message;
  } catch (e) {
    writing = (e as Error).message.replace(/^start/, 'target');
  }
  const sim = new SimulatedArm({ arm: PAPER, clock: manualClock() });
  await sim.open();
  let simulated: string | null = null;
  await sim.moveTo(q).catch((e: Error) => (simulated = e.message));
  return { planner, start, writing, simulated };
}

describe('one joint-limit check', () => {
  it('every door refuses θ2 = 10° on the paper arm in the same words', async () => {
    const said = 'target: θ2 = 10° is outside its range on the arm “Paper (Table 1)”: allowed -120° to 0°';
    expect(await doors([deg(90), deg(10), deg(45)])).toEqual({
      planner: said,
      start: said,
      writing: said,
      simulated: said,
    });
  });

  it('every door takes a joint within the one tolerance past a limit, and none takes one beyond', async () => {
    // θ2's max is 0: half the tolerance past it is rounding (IK counts it as within the range).
    const within = await doors([deg(90), LIMIT_TOL_RAD / 2, deg(45)]);
    expect(within).toEqual({ planner: null, start: null, writing: null, simulated: null });
    const beyond = await doors([deg(90), 2 * LIMIT_TOL_RAD, deg(45)]);
    for (const [door, message] of Object.entries(beyond))
      expect(message, door).toMatch(/^target: θ2 = 0° is outside its range/);
  });
});
