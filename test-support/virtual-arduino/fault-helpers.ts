/**
 * What the two fault-injection suites (link.fault.test.ts, noise.fault.test.ts) share: opening the
 * link against the real firmware on the simulated rig, the plan they stream, reading joint angles
 * back from the servo pulses, and printing each test's figures.
 */
import { expect } from 'vitest';
import type { MotionPlan } from '../../src/connection/types';
import { harness, type Harness } from './fault-harness';
import { DEFAULT_CAL } from './firmware-session';

const D = Math.PI / 180;

/**
 * Joint angle (0.01 deg) from a measured pulse width, by the default calibration (docs/protocol.md
 * 5.4), after snapping the width to the timer's 0.5 us grid (an edge is late by up to an
 * instruction).
 */
export const angleOf = (j: number, widthUs: number) => {
  const c = DEFAULT_CAL[j]!;
  const us = Math.round(widthUs * 2) / 2;
  return Math.round(c.offset + (c.dir * (us - c.center) * 10000) / c.uspd);
};

export async function opened(
  hex: string,
  seed = 1,
  options: Parameters<typeof harness>[1] = {},
): Promise<Harness> {
  const h = harness(hex, { seed, ...options });
  await h.settle(h.link.open(), 4000);
  return h;
}

/** A straight line in joint space, (90, -90, 90) -> (130, -50, 60) deg, cosine-eased. */
export function linePlan(n: number): MotionPlan {
  return {
    periodS: 0.02,
    setpoints: Array.from({ length: n }, (_, i) => {
      const s = (1 - Math.cos((Math.PI * i) / (n - 1))) / 2;
      return { q: [(90 + 40 * s) * D, (-90 + 40 * s) * D, (90 - 30 * s) * D] as const, pen: 'up' as const };
    }),
  };
}

/** The servos hold still from now on for `ms` of board time: every joint's pulses within 0.5 us. */
export async function expectServosHold(h: Harness, ms = 500): Promise<void> {
  h.clearPulses();
  await h.run(ms);
  for (let j = 0; j < 3; j++) {
    const ws = h.pulses(j).map((p) => p.widthUs);
    expect(ws.length).toBeGreaterThan(ms / 25);
    expect(Math.max(...ws) - Math.min(...ws)).toBeLessThanOrEqual(0.5);
  }
}

export const figures = (
  name: string,
  r: { linesSent: number; rejected: number; resent: number },
  lost: number,
  extra = '',
) =>
  console.log(
    `[fault] ${name}: lines sent ${r.linesSent}, rejected ${r.rejected}, resent ${r.resent}, lost ${lost}${extra ? `; ${extra}` : ''}`,
  );
