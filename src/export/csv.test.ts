import { describe, expect, it } from 'vitest';
import { PAPER, deg } from '../arm';
import { InputError } from '../errors';
import { forward, solve } from '../kinematics';
import { jtraj, time } from '../trajectory';
import { csvFileName, csvHeader, trajectoryCsv } from './index';

const ik = solve(PAPER, { x: 12, y: 10, phi: deg(90) });
if (!ik.ok) throw new Error(ik.message);
const goal = ik.q;
const traj = jtraj([0, 0, 0], goal, time(2, 0.02), { profile: 'quintic' });

function parse(text: string): { header: string[]; rows: number[][] } {
  const [head, ...body] = text.trimEnd().split('\n');
  return { header: head!.split(','), rows: body.map((l) => l.split(',').map(Number)) };
}

describe('trajectoryCsv', () => {
  it('names every column with its unit, degrees by default', () => {
    const { header } = parse(trajectoryCsv(PAPER, traj));
    expect(header).toEqual([
      't_s',
      'q1_deg',
      'q2_deg',
      'q3_deg',
      'qd1_deg_per_s',
      'qd2_deg_per_s',
      'qd3_deg_per_s',
      'qdd1_deg_per_s2',
      'qdd2_deg_per_s2',
      'qdd3_deg_per_s2',
      'x_cm',
      'y_cm',
      'phi_deg',
    ]);
    expect(csvHeader('rad')).toContain('qdd2_rad_per_s2');
    expect(csvHeader('rad').at(-1)).toBe('phi_rad');
  });

  it('has one row per sample with t, q, qd, qdd and the pen pose from forward kinematics', () => {
    const { rows } = parse(trajectoryCsv(PAPER, traj));
    expect(rows).toHaveLength(traj.t.length);
    rows.forEach((r, k) => {
      expect(r).toHaveLength(13);
      expect(r.every(Number.isFinite)).toBe(true);
      expect(r[0]).toBeCloseTo(traj.t[k]!, 9);
      for (let j = 0; j < 3; j++) {
        expect(deg(r[1 + j]!)).toBeCloseTo(traj.q[k]![j]!, 8);
        expect(deg(r[4 + j]!)).toBeCloseTo(traj.qd[k]![j]!, 8);
        expect(deg(r[7 + j]!)).toBeCloseTo(traj.qdd[k]![j]!, 7);
      }
      const p = forward(PAPER, traj.q[k] as unknown as [number, number, number]);
      expect(r[10]).toBeCloseTo(p.x, 8);
      expect(r[11]).toBeCloseTo(p.y, 8);
    });
    const last = rows.at(-1)!;
    expect(last[0]).toBe(2);
    expect(last[10]).toBeCloseTo(12, 8); // the paper's goal (12, 10, 90 deg)
    expect(last[11]).toBeCloseTo(10, 8);
    expect(last[12]).toBeCloseTo(90, 9);
  });

  it('gives the same numbers in radians', () => {
    const d = parse(trajectoryCsv(PAPER, traj)).rows;
    const r = parse(trajectoryCsv(PAPER, traj, { units: 'rad' })).rows;
    d.forEach((row, k) => {
      for (const c of [1, 5, 9, 12]) expect(deg(row[c]!)).toBeCloseTo(r[k]![c]!, 7);
      expect(row[10]).toBe(r[k]![10]); // x_cm does not change
    });
  });

  it('keeps phi continuous through 180 deg (phi = theta1 + theta2 + theta3, eq 12)', () => {
    const t = jtraj([deg(60), deg(60), deg(50)], [deg(60), deg(60), deg(70)], time(1, 0.1));
    const phi = parse(trajectoryCsv(PAPER, t)).rows.map((r) => r[12]!);
    expect(phi[0]).toBeCloseTo(170, 9);
    expect(phi.at(-1)).toBeCloseTo(190, 9);
    for (let k = 1; k < phi.length; k++) expect(phi[k]!).toBeGreaterThanOrEqual(phi[k - 1]!);
  });

  it('writes no exponent garbage for zeros and no negative zero', () => {
    const text = trajectoryCsv(PAPER, jtraj([0, 0, 0], [0, 0, 0], time(0.1, 0.05)));
    expect(text).not.toMatch(/-0[,\n]/);
    expect(text.split('\n')[1]).toBe('0,0,0,0,0,0,0,0,0,0,21.3,0,0');
  });

  it('refuses a trajectory whose arrays disagree, with a message', () => {
    const bad = { ...traj, qd: traj.qd.slice(1) };
    expect(() => trajectoryCsv(PAPER, bad)).toThrow(InputError);
    expect(() => trajectoryCsv(PAPER, bad)).toThrow(
      /traj\.qd must have one row per time sample \(101\), got 100/,
    );
    expect(() => trajectoryCsv(PAPER, { ...traj, t: [], q: [], qd: [], qdd: [] })).toThrow(
      /no samples; plan a move first/,
    );
    const nan = { ...traj, q: traj.q.map((r, k) => (k === 3 ? [NaN, 0, 0] : r)) };
    expect(() => trajectoryCsv(PAPER, nan)).toThrow(/traj\.q\[3\] must be finite numbers/);
    expect(() => trajectoryCsv(PAPER, traj, { digits: 40 })).toThrow(
      /digits must be a whole number from 1 to 17/,
    );
  });
});

describe('csvFileName', () => {
  it('is safe and says what the move was', () => {
    expect(csvFileName('quintic', 'joint', 3)).toBe('arm3r-quintic-joint-3s.csv');
    expect(csvFileName('lspb', 'cartesian', 1.2345)).toBe('arm3r-lspb-cartesian-1.23s.csv');
    expect(csvFileName('<b>', '../..', NaN)).toBe('arm3r-b-move.csv');
  });
});
