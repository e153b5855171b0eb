import { describe, expect, it } from 'vitest';
import { PAPER, PAPER_PEN_HOLDER, deg, toDeg, validateArm } from '../arm';
import { forward, inverse, solve } from '../kinematics';
import { jtraj, time } from '../trajectory';
import { decodeShareFragment, encodeShareFragment, settingsFromJson, settingsToJson } from '../settings';
import { EXAMPLES, PAPER_AS_PRINTED, exampleById, exampleSettings, profileCurves } from './index';
import type { MoveExample, PoseExample, ProfileExample } from './index';

const profile = (id: string) => exampleById(id) as ProfileExample;
const pose = (id: string) => exampleById(id) as PoseExample;
const move = (id: string) => exampleById(id) as MoveExample;
const degs = (q: readonly number[]) => q.map((v) => +toDeg(v).toFixed(1));

describe('the paper examples', () => {
  it('cover Figures 6-11 and 13-15 with unique ids', () => {
    expect(EXAMPLES.map((e) => e.id)).toEqual([
      'fig6',
      'fig7',
      'fig8',
      'fig9',
      'fig10',
      'fig11',
      'fig13',
      'fig14',
      'fig15a',
      'fig15b',
    ]);
  });

  it('Figs 6-9 use the captions’ parameters: tf = 50 s, q0 = 0, qf = 1, in abstract units', () => {
    for (const id of ['fig6', 'fig7', 'fig8', 'fig9']) {
      const e = profile(id);
      expect([e.tf, e.q0, e.qf, e.units]).toEqual([50, 0, 1, 'abstract']);
      for (const c of profileCurves(e)) {
        expect(c.traj.t[0]).toBe(0);
        expect(c.traj.t.at(-1)).toBe(50);
        expect(c.facts.endPosition).toBe(1);
        expect(c.facts.endVelocity).toBeCloseTo(0, 12);
      }
    }
  });

  it('Fig 6: a rest-to-rest quintic peaking at 1.875 / 50 at t = 25 s', () => {
    const [c] = profileCurves(profile('fig6'));
    expect(c!.facts.startVelocity).toBe(0);
    expect(c!.facts.peakVelocity).toBeCloseTo(1.875 / 50, 12);
    expect(c!.facts.peakVelocityAt).toBeCloseTo(25, 9);
    expect(c!.facts.peakAcceleration).toBeCloseTo(10 / Math.sqrt(3) / 2500, 6);
    expect(c!.facts.maxPosition).toBe(1);
    expect(c!.traj.qdd[0]).toBeCloseTo(0, 12);
  });

  it('Fig 7: starts at v0 = 0.5 and overshoots qf before settling at rest', () => {
    const [c] = profileCurves(profile('fig7'));
    expect(c!.facts.startVelocity).toBe(0.5);
    expect(c!.facts.maxPosition).toBeGreaterThan(3);
    expect(c!.traj.qdd[0]).toBeCloseTo(0, 12);
  });

  it('Fig 8: LSPB with the default V = 0.03, blend 50 - 1/0.03 s', () => {
    const [c] = profileCurves(profile('fig8'));
    expect(c!.facts.cruiseVelocity).toBeCloseTo(0.03, 12);
    expect(c!.facts.blendTime).toBeCloseTo(50 - 1 / 0.03, 9);
    expect(c!.facts.peakVelocity).toBeCloseTo(0.03, 12);
    expect(c!.traj.phases?.map((p) => p.name)).toEqual(['accel', 'cruise', 'decel']);
  });

  it('Fig 9: the caption’s V = 0.025 and 0.035, inside [D/tf, 2D/tf] = [0.02, 0.04]', () => {
    const cs = profileCurves(profile('fig9'));
    expect(cs.map((c) => c.label)).toEqual(['V = 0.025', 'V = 0.035']);
    expect(cs.map((c) => c.facts.cruiseVelocity)).toEqual([0.025, 0.035]);
    expect(cs[0]!.facts.blendTime).toBeCloseTo(10, 9);
    expect(cs[1]!.facts.blendTime).toBeCloseTo(50 - 1 / 0.035, 9);
    expect(cs[1]!.facts.peakAcceleration).toBeLessThan(cs[0]!.facts.peakAcceleration); // V^2 / (V tf - D)
  });

  it('Fig 10: all zeros is home, the pen at (21.3, 0, 0) and singular', () => {
    const e = pose('fig10');
    expect(e.arm).toBe(PAPER);
    const p = forward(e.arm, e.q);
    expect([p.x, p.y, p.phi]).toEqual([21.3, 0, 0]);
    expect(inverse(e.arm, p).solutions).toHaveLength(1);
  });

  it('Fig 11: all 60 deg puts the pen at (-0.65, 17.58, 180 deg), within Table 1’s ranges as printed', () => {
    const e = pose('fig11');
    expect(validateArm(e.arm).ok).toBe(true);
    expect(e.arm).toBe(PAPER_AS_PRINTED);
    const p = forward(e.arm, e.q);
    expect(p.x).toBeCloseTo(-0.65, 12);
    expect(p.y).toBeCloseTo(20.3 * Math.sin(deg(60)), 12);
    expect(toDeg(p.phi)).toBeCloseTo(180, 9);
    const within = (arm: typeof PAPER) =>
      e.q.every((v, j) => v >= arm.limits[j]![0] && v <= arm.limits[j]![1]);
    expect(within(PAPER_AS_PRINTED)).toBe(true);
    expect(within(PAPER)).toBe(false); // why the figure needs the as-printed ranges
  });

  it('Fig 13: home with the 10 cm pen holder is (30.3, 0, 0)', () => {
    const e = pose('fig13');
    const p = forward(e.arm, e.q);
    expect(p.x).toBeCloseTo(30.3, 12);
    expect([p.y, p.phi]).toEqual([0, 0]);
  });

  it.each([
    ['fig14', [12, 10, 90], [51.1, -107.6, 146.5]],
    ['fig15a', [16, 10, 45], [76.9, -125.0, 93.1]],
    ['fig15b', [10, 10, 45], [113.9, -156.8, 87.9]],
  ])('%s: home to the goal reaches it on the elbow-up branch within the limits', (id, goal, joints) => {
    const e = move(id);
    expect(e.arm).toBe(PAPER_PEN_HOLDER);
    expect(e.move.start).toEqual([0, 0, 0]);
    expect(forward(e.arm, e.move.start!).x).toBeCloseTo(30.3, 12);
    expect([e.move.target.x, e.move.target.y, toDeg(e.move.target.phi)]).toEqual(goal);
    const ik = solve(e.arm, e.move.target, { current: e.move.start!, prefer: e.move.elbow });
    expect(ik.ok).toBe(true);
    if (!ik.ok) return;
    expect(ik.solution.elbow).toBe('up');
    expect(degs(ik.q)).toEqual(joints);
    // The planned joint move ends exactly at the goal and stays within the limits.
    const tr = jtraj(e.move.start!, ik.q, time(e.move.duration as number, 0.02), { profile: e.move.profile });
    const end = forward(e.arm, tr.q.at(-1) as unknown as typeof ik.q);
    expect(Math.hypot(end.x - goal[0]!, end.y - goal[1]!)).toBeLessThan(1e-9);
    for (const row of tr.q)
      row.forEach((v, j) => {
        expect(v).toBeGreaterThanOrEqual(e.arm.limits[j]![0] - 1e-9);
        expect(v).toBeLessThanOrEqual(e.arm.limits[j]![1] + 1e-9);
      });
  });

  it('pose and move examples load through the share link and the JSON file unchanged', () => {
    for (const e of EXAMPLES) {
      if (e.kind === 'profile') continue;
      const s = exampleSettings(e);
      const viaLink = decodeShareFragment(encodeShareFragment(s));
      expect(viaLink.kind).toBe('ok');
      if (viaLink.kind === 'ok') {
        expect(viaLink.settings.arm.links).toEqual(e.arm.links);
        if (e.kind === 'move') expect(viaLink.settings.move?.target.x).toBe(e.move.target.x);
      }
      const viaFile = settingsFromJson(settingsToJson(s));
      expect(viaFile.ok).toBe(true);
    }
  });
});
