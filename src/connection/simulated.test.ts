import { describe, expect, it } from 'vitest';
import type { ArmModel, JointVector } from '../arm/model';
import { manualClock } from '../../test-support/clock';
import { SimulatedArm } from './simulated';
import type { MotionPlan } from './types';

const d = (x: number) => (x * Math.PI) / 180;
const arm: ArmModel = {
  name: 'test',
  links: [10.5, 9.8, 1],
  limits: [
    [0, Math.PI],
    [d(-120), 0],
    [0, d(150)],
  ],
  maxSpeed: [d(60) / 0.17, d(60) / 0.17, d(60) / 0.17],
  maxAccel: [40, 40, 40],
  home: [0, 0, 0],
};

async function connected() {
  const clock = manualClock();
  const sim = new SimulatedArm({ arm, clock });
  await sim.open();
  return { clock, sim };
}

function linePlan(q0: JointVector, q1: JointVector, n: number, periodS = 0.02): MotionPlan {
  return {
    periodS,
    setpoints: Array.from({ length: n }, (_, i) => {
      const u = i / (n - 1);
      return { q: q0.map((v, j) => v + (q1[j]! - v) * u) as unknown as JointVector, pen: 'up' as const };
    }),
  };
}

describe('SimulatedArm', () => {
  it('is disconnected until opened and refuses moves then', async () => {
    const sim = new SimulatedArm({ arm, clock: manualClock() });
    expect(sim.status().state).toBe('disconnected');
    expect(sim.status().measured).toBeNull();
    await expect(sim.moveTo([0.1, 0, 0])).rejects.toThrow(/not connected/);
    await sim.open();
    expect(sim.status().state).toBe('idle');
    expect(sim.status().measured).toEqual([0, 0, 0]);
  });

  it('follows a step no faster than the servo speed, with a lag, and arrives', async () => {
    const { clock, sim } = await connected();
    await sim.moveTo([d(90), 0, 0]);
    expect(sim.status().commanded![0]).toBeCloseTo(d(90));
    expect(sim.status().measured![0]).toBe(0);
    clock.advance(100);
    const after100 = sim.status().measured![0];
    // 0.1 s at most maxSpeed (6.16 rad/s) and less because of the acceleration limit.
    expect(after100).toBeGreaterThan(0);
    expect(after100).toBeLessThanOrEqual(arm.maxSpeed[0] * 0.1 + 1e-9);
    clock.advance(1000);
    expect(sim.status().measured![0]).toBeCloseTo(d(90), 6);
    expect(sim.status().state).toBe('idle');
  });

  it('never exceeds speed or acceleration limits and does not overshoot', async () => {
    const { clock, sim } = await connected();
    const trace: number[] = [];
    sim.subscribe((s) => trace.push(s.measured![2]));
    await sim.moveTo([0, 0, d(150)]);
    clock.advance(2000);
    for (let i = 1; i < trace.length; i++) {
      const v = (trace[i]! - trace[i - 1]!) / 0.01;
      expect(Math.abs(v)).toBeLessThanOrEqual(arm.maxSpeed[2] + 1e-6);
      expect(trace[i]!).toBeLessThanOrEqual(d(150) + 1e-12);
    }
    expect(trace.at(-1)).toBeCloseTo(d(150), 9);
  });

  it('refuses a target outside the limits, naming the joint and range, and does not move', async () => {
    const { clock, sim } = await connected();
    await expect(sim.moveTo([0, d(30), 0])).rejects.toThrow(
      /target: θ2 = 30° is outside its range on the arm “test”: allowed -120° to 0°/,
    );
    await expect(sim.moveTo([Number.NaN, 0, 0])).rejects.toThrow(/joint 1 must be a finite angle/);
    clock.advance(500);
    expect(sim.status().measured).toEqual([0, 0, 0]);
    expect(sim.status().message).toMatch(/finite/);
  });

  it('runs a plan in real time, reports progress and resolves when arrived', async () => {
    const { clock, sim } = await connected();
    const plan = linePlan([0, 0, 0], [d(40), d(-20), d(30)], 51); // 1 s
    let done = 0;
    const p = sim.run(plan, { onProgress: (pr) => (done = pr.done) });
    let result: unknown = null;
    void p.then((r) => (result = r));
    clock.advance(500);
    await Promise.resolve();
    expect(result).toBeNull();
    expect(done).toBeGreaterThan(20);
    expect(done).toBeLessThan(30);
    // Following with a lag: commanded is ahead of measured while moving.
    const s = sim.status();
    expect(s.state).toBe('moving');
    expect(s.commanded![0]).toBeGreaterThan(s.measured![0]);
    expect(s.commanded![0] - s.measured![0]).toBeLessThan(d(5));
    clock.advance(1000);
    const r = await p;
    expect(r.completed).toBe(true);
    expect(sim.status().measured![0]).toBeCloseTo(d(40), 3);
    expect(sim.status().state).toBe('idle');
  });

  it('refuses a plan with a setpoint beyond the limits and sends nothing', async () => {
    const { sim } = await connected();
    const r = await sim.run(linePlan([0, 0, 0], [d(200), 0, 0], 5));
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(
      /setpoint 4: θ1 = 200° is outside its range on the arm “test”: allowed 0° to 180°/,
    );
    expect(sim.status().commanded).toEqual([0, 0, 0]);
    expect((await sim.run({ periodS: 0, setpoints: [] })).reason).toMatch(/period/);
  });

  it('holds and resumes a plan, freezing its clock', async () => {
    const { clock, sim } = await connected();
    const p = sim.run(linePlan([0, 0, 0], [d(60), 0, 0], 51));
    clock.advance(300);
    sim.hold();
    expect(sim.status().state).toBe('hold');
    const c = sim.status().commanded![0];
    clock.advance(2000);
    expect(sim.status().commanded![0]).toBe(c);
    expect(sim.status().measured![0]).toBeCloseTo(c, 4);
    sim.resume();
    clock.advance(2000);
    expect((await p).completed).toBe(true);
  });

  it('latches an e-stop: the run ends, the arm holds, moves are refused until cleared', async () => {
    const { clock, sim } = await connected();
    const p = sim.run(linePlan([0, 0, 0], [d(90), 0, 0], 51));
    clock.advance(400);
    sim.stop();
    const r = await p;
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(/stop/);
    const held = sim.status().measured![0];
    clock.advance(1000);
    expect(sim.status().measured![0]).toBeCloseTo(held, 9);
    await expect(sim.moveTo([0, 0, 0])).rejects.toThrow(/e-stop/);
    await sim.clearFault();
    await sim.moveTo([0, 0, 0]);
    clock.advance(1000);
    expect(sim.status().measured![0]).toBeCloseTo(0, 6);
  });

  it('cancels a run through its AbortSignal', async () => {
    const { clock, sim } = await connected();
    const ac = new AbortController();
    const p = sim.run(linePlan([0, 0, 0], [d(90), 0, 0], 51), { signal: ac.signal });
    clock.advance(200);
    ac.abort();
    const r = await p;
    expect(r).toMatchObject({ completed: false, reason: 'cancelled' });
    clock.advance(1000);
    expect(sim.status().measured![0]).toBeLessThan(d(90));
  });

  it('close ends a run and is safe twice', async () => {
    const { sim } = await connected();
    const p = sim.run(linePlan([0, 0, 0], [d(10), 0, 0], 11));
    await sim.close();
    await sim.close();
    expect((await p).completed).toBe(false);
    expect(sim.status().state).toBe('disconnected');
  });
});

describe('SimulatedArm: servo power and calibration (the Connection capabilities a board has)', () => {
  it('servos off: the run ends, the joints stay, moves are refused until they are on again', async () => {
    const { clock, sim } = await connected();
    const run = sim.run(linePlan([0, 0, 0], [d(60), d(-60), d(60)], 100));
    clock.advance(500);
    await sim.setServosEnabled(false);
    expect((await run).completed).toBe(false);
    expect(sim.status().servosEnabled).toBe(false);
    const where = sim.status().measured!;
    expect(sim.status().commanded).toEqual(where);
    clock.advance(1000);
    expect(sim.status().measured).toEqual(where);
    await expect(sim.moveTo([0, 0, 0])).rejects.toThrow(/servos are off/);
    expect((await sim.run(linePlan([0, 0, 0], [0, 0, 0], 2))).reason).toMatch(/servos are off/);
    await sim.setServosEnabled(true);
    expect(sim.status().servosEnabled).toBe(true);
    await sim.moveTo([0, 0, 0]);
  });

  it('calibration in memory: write, read, save, restore; unsaved said in the status', async () => {
    const { sim } = await connected();
    expect((await sim.calibration.read())[1]).toEqual({
      joint: 2,
      offset: -9000,
      dir: -1,
      uspd: 1000,
      center: 1500,
    });
    expect(sim.status().calibrationUnsaved).toBe(false);
    await sim.calibration.write(2, { offset: -8900, dir: -1, uspd: 1000, center: 1500 });
    expect((await sim.calibration.read())[1]!.offset).toBe(-8900);
    expect(sim.status().calibrationUnsaved).toBe(true);
    await sim.calibration.save();
    expect(sim.status().calibrationUnsaved).toBe(false);
    await sim.calibration.restore();
    expect((await sim.calibration.read())[1]!.offset).toBe(-9000);
    expect(sim.status().calibrationUnsaved).toBe(true);
    await expect(sim.calibration.write(1, { offset: 0, dir: 1, uspd: 100, center: 1500 })).rejects.toThrow(
      /uspd \(0\.01 us\/deg\) must be an integer in 500\.\.2000, got 100/,
    );
  });
});
