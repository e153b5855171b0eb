import { describe, expect, it } from 'vitest';
import { PAPER, deg } from '../arm';
import { forward } from '../kinematics';
import { manualClock } from '../../test-support/clock';
import { SimulatedArm } from '../connection/simulated';
import type { JointVector } from '../arm/model';
import { distToPolyline, type Stroke } from './geometry';
import { HERSHEY_SIMPLEX } from './font';
import { layoutText } from './layout';
import { planWriting, type ToolPathOptions, type WritingPlan } from './toolpath';
import { DEFAULT_AREA, DEFAULT_STYLE } from './index';

const digits = layoutText('0123456789', DEFAULT_AREA, DEFAULT_STYLE).strokes;

function plan(strokes: Stroke[], o: ToolPathOptions = {}): WritingPlan {
  const p = planWriting(PAPER, strokes, o);
  if (!p.ok) throw new Error(p.message);
  return p;
}

const pen = (q: readonly number[]) => forward(PAPER, q as JointVector);
const mid = (a: readonly number[], b: readonly number[]): JointVector => [
  (a[0]! + b[0]!) / 2,
  (a[1]! + b[1]!) / 2,
  (a[2]! + b[2]!) / 2,
];

/**
 * The worst distance of the modelled pen from the ideal stroke over every draw segment, at each
 * setpoint and each midpoint of the joint interpolation between two, and how many were checked.
 */
function penDeviation(p: WritingPlan): { worst: number; checked: number } {
  let worst = 0;
  let checked = 0;
  for (const seg of p.segments.filter((s) => s.kind === 'draw')) {
    const ideal = p.strokes[seg.stroke!]!.points;
    // From the last drop setpoint (the stroke's start) to the end of the draw.
    for (let i = seg.first - 1; i < seg.last; i++) {
      const a = p.plan.setpoints[i]!.q,
        b = p.plan.setpoints[i + 1]!.q;
      for (const q of [a, mid(a, b), b]) {
        const f = pen(q);
        worst = Math.max(worst, distToPolyline(f.x, f.y, ideal));
        checked++;
      }
    }
  }
  return { worst, checked };
}

/** Runs a plan on the simulated arm (servo lag included); the worst distance of the ink from the strokes. */
async function inkDeviation(p: WritingPlan): Promise<{ worst: number; inked: number; completed: boolean }> {
  const clock = manualClock();
  const sim = new SimulatedArm({ arm: PAPER, clock });
  await sim.open();
  let worst = 0;
  let inked = 0;
  sim.subscribe((st) => {
    if (st.pen !== 'down' || !st.measured) return;
    const f = forward(PAPER, st.measured);
    let d = Infinity;
    for (const s of p.strokes) d = Math.min(d, distToPolyline(f.x, f.y, s.points));
    worst = Math.max(worst, d);
    inked++;
  });
  const done = sim.run(p.plan);
  for (let t = 0; t < (p.durationS + 2) * 1000; t += 10) clock.advance(10);
  const r = await done;
  return { worst, inked, completed: r.completed };
}

const blend = plan(digits);
const stop = plan(digits, { corners: 'stop' });

describe('planWriting: the tool path of "0123456789" at the default area', () => {
  it('is sampled at a fixed period and its time is (setpoints - 1) * period', () => {
    for (const p of [blend, stop]) {
      expect(p.plan.periodS).toBe(0.02);
      expect(p.durationS).toBeCloseTo((p.plan.setpoints.length - 1) * 0.02, 9);
      expect(p.strokes).toHaveLength(digits.length);
    }
    expect(blend.durationS).toBeLessThan(stop.durationS);
  });

  for (const [name, p] of [
    ['blended corners', blend],
    ['stopped corners', stop],
  ] as const) {
    it(`keeps the modelled pen within 0.2 mm of the ideal stroke at every sample and interpolation midpoint (${name})`, () => {
      const { worst, checked } = penDeviation(p);
      expect(checked).toBeGreaterThan(500);
      expect(worst).toBeLessThanOrEqual(0.02);
      expect(p.maxDeviationCm).toBeLessThanOrEqual(0.02);
      expect(worst).toBeLessThanOrEqual(p.maxDeviationCm + 1e-9); // the plan's own figure is conservative
    });

    it(`puts the pen down only at a stroke's start and lifts it before every travel move (${name})`, () => {
      const sp = p.plan.setpoints;
      expect(sp[0]!.pen).toBe('up');
      expect(sp.at(-1)!.pen).toBe('up');
      let stroke = 0;
      for (let i = 1; i < sp.length; i++) {
        if (sp[i - 1]!.pen === 'up' && sp[i]!.pen === 'down') {
          // Drop: the arm is still and at the start of the next stroke.
          const f = pen(sp[i]!.q);
          const start = p.strokes[stroke]!.points[0]!;
          expect(Math.hypot(f.x - start[0], f.y - start[1])).toBeLessThan(1e-9);
          expect(sp[i]!.q).toEqual(sp[i - 1]!.q);
        }
        if (sp[i - 1]!.pen === 'down' && sp[i]!.pen === 'up') {
          const f = pen(sp[i]!.q);
          const end = p.strokes[stroke]!.points.at(-1)!;
          expect(Math.hypot(f.x - end[0], f.y - end[1])).toBeLessThan(1e-6);
          expect(sp[i]!.q).toEqual(sp[i - 1]!.q);
          stroke++;
        }
      }
      expect(stroke).toBe(p.strokes.length);
      const kinds = p.segments.map((s) => s.kind);
      for (const seg of p.segments) {
        const pens = sp.slice(seg.first, seg.last + 1).map((s) => s.pen);
        const want = seg.kind === 'drop' || seg.kind === 'draw' ? 'down' : 'up';
        expect(
          pens.every((x) => x === want),
          seg.kind,
        ).toBe(true);
      }
      // Every travel follows a lift (or the start), and every lift and drop lasts the settle time.
      kinds.forEach((k, i) => {
        if (k === 'travel') expect(kinds[i - 1]).toBe('lift');
        if (k === 'drop') expect(kinds[i - 1]).toBe('dwell');
      });
      for (const seg of p.segments.filter((s) => s.kind === 'lift' || s.kind === 'drop')) {
        expect((seg.last - seg.first + 1) * p.plan.periodS).toBeGreaterThanOrEqual(0.25 - 1e-9);
        const q0 = sp[seg.first]!.q;
        for (let i = seg.first; i <= seg.last; i++) expect(sp[i]!.q).toEqual(q0);
      }
    });

    it(`stays within the joint limits, speeds and accelerations between setpoints (${name})`, () => {
      const sp = p.plan.setpoints;
      const dt = p.plan.periodS;
      let outside = 0,
        speed = 0,
        accel = 0;
      for (let i = 0; i < sp.length; i++) {
        for (let j = 0; j < 3; j++) {
          const q = sp[i]!.q[j]!;
          const [lo, hi] = PAPER.limits[j]!;
          outside = Math.max(outside, lo - q, q - hi);
          if (i > 0) speed = Math.max(speed, Math.abs(q - sp[i - 1]!.q[j]!) / dt / PAPER.maxSpeed[j]!);
          if (i > 1)
            accel = Math.max(
              accel,
              Math.abs(q - 2 * sp[i - 1]!.q[j]! + sp[i - 2]!.q[j]!) / (dt * dt) / PAPER.maxAccel[j]!,
            );
        }
      }
      expect(outside).toBeLessThanOrEqual(1e-9);
      expect(speed).toBeLessThanOrEqual(1 + 1e-6);
      expect(accel).toBeLessThanOrEqual(1 + 1e-3);
      expect(speed).toBeGreaterThan(0.3); // the travel moves do use the servos' speed
    });
  }

  it('travels in joint space faster than it draws, and returns to where it started', () => {
    const travel = blend.segments.filter((s) => s.kind === 'travel');
    expect(travel).toHaveLength(blend.strokes.length + 1);
    expect(blend.travelS).toBeLessThan(blend.drawS);
    expect(blend.plan.setpoints.at(-1)!.q).toEqual([...PAPER.home]);
    // The joints move in step along a joint-space line during travel: q - q0 is parallel to qf - q0.
    const seg = travel[3]!;
    const sp = blend.plan.setpoints;
    const q0 = sp[seg.first - 1]!.q,
      qf = sp[seg.last]!.q;
    const D = [0, 1, 2].map((j) => qf[j]! - q0[j]!);
    const n = Math.hypot(...D);
    for (let i = seg.first; i <= seg.last; i++) {
      const d = [0, 1, 2].map((j) => sp[i]!.q[j]! - q0[j]!);
      const s = (d[0]! * D[0]! + d[1]! * D[1]! + d[2]! * D[2]!) / (n * n);
      for (let j = 0; j < 3; j++) expect(d[j]!).toBeCloseTo(s * D[j]!, 9);
    }
  });

  it('takes the settle time and the period as parameters', () => {
    const p = plan(digits.slice(0, 2), { settleS: 0.5, periodS: 0.01, dwellS: 0 });
    expect(p.plan.periodS).toBe(0.01);
    expect(p.segments.some((s) => s.kind === 'dwell')).toBe(false);
    for (const seg of p.segments.filter((s) => s.kind === 'lift' || s.kind === 'drop'))
      expect(seg.last - seg.first + 1).toBe(50);
  });

  it('writes a dot as drop, settle, lift', () => {
    const p = plan([{ points: [[0, 17]] }]);
    expect(p.segments.map((s) => s.kind)).toEqual(['lift', 'travel', 'dwell', 'drop', 'lift', 'travel']);
    expect(p.inkCm).toBe(0);
  });

  it('plans nothing for strokes out of reach, and says which', () => {
    const far = layoutText('0123456789', { ...DEFAULT_AREA, y: 19.5 }, DEFAULT_STYLE).strokes;
    const r = planWriting(PAPER, far);
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.message).toMatch(
      /^the arm cannot reach '0', '1', '8' and '9' \(4 of the 10 characters\) where they are; /,
    );
    expect(r.reach?.badStrokes.length).toBeGreaterThan(0);
    expect(planWriting(PAPER, []).ok).toBe(false);
    expect(() => planWriting(PAPER, digits, { settleS: -1 })).toThrow(
      /settleS must be a pen settle time in s from 0 to 5, got -1/,
    );
    expect(() => planWriting(PAPER, digits, { start: [deg(200), 0, 0] })).toThrow(
      /start: θ1 = 200° is outside its range on the arm .*: allowed 0° to 180°/,
    );
  });

  it('is drawn by the simulated arm (servo lag included) with the ink trail within 0.5 mm of the strokes', async () => {
    const { worst, inked, completed } = await inkDeviation(blend);
    expect(completed).toBe(true);
    expect(inked).toBeGreaterThan(1000);
    expect(worst).toBeLessThanOrEqual(0.05);
  });
});

describe('planWriting: lower case in the Hershey font at 1 cm letters', () => {
  // Lower case, capitals, punctuation and digits: x-height 6.7 mm, dots of 1 mm, descenders.
  const text = 'Hello, world! 42\ngjpqy {@#$%&}';
  const area = { ...DEFAULT_AREA, height: 3 };
  const strokes = layoutText(text, area, { charHeight: 1 }, HERSHEY_SIMPLEX).strokes;
  const p = plan(strokes);

  it('plans every stroke, with the modelled pen within 0.2 mm of the strokes at every sample and midpoint', () => {
    expect(p.strokes).toHaveLength(strokes.length);
    expect(new Set(strokes.map((s) => s.char!.text))).toEqual(new Set([...text.replace(/[\s]/g, '')]));
    const { worst, checked } = penDeviation(p);
    expect(checked).toBeGreaterThan(2000);
    expect(worst).toBeLessThanOrEqual(0.02);
    expect(p.maxDeviationCm).toBeLessThanOrEqual(0.02);
    expect(worst).toBeLessThanOrEqual(p.maxDeviationCm + 1e-9);
  });

  it('is written by the simulated arm with the ink trail within 0.5 mm of the strokes', async () => {
    const { worst, inked, completed } = await inkDeviation(p);
    expect(completed).toBe(true);
    expect(inked).toBeGreaterThan(1000);
    expect(worst).toBeLessThanOrEqual(0.05);
  });
});

describe('writing with the jerk-limited profile', () => {
  it('plans the same strokes with the jerk-limited profile (slower than LSPB), and refuses an unknown profile', () => {
    const text = layoutText('17', DEFAULT_AREA, DEFAULT_STYLE).strokes;
    const lspb = plan(text);
    const jerk = plan(text, { profile: 'jerk' });
    // Jerk-limited corners take longer than LSPB's steps of acceleration.
    expect(jerk.durationS).toBeGreaterThan(lspb.durationS);
    expect(() => planWriting(PAPER, text, { profile: 'septic' as never })).toThrow(
      /profile must be one of cubic, quintic, lspb, jerk/,
    );
  });
});
