import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { PAPER, deg } from '../arm';
import type { ArmModel } from '../arm';
import { fakeLink } from '../../test-support/link/fake-link';
import { SerialLinkConnection } from './connection';

const clock = {
  now: () => Date.now(),
  setTimeout: (f: () => void, ms: number) => setTimeout(f, ms),
  clearTimeout: (h: unknown) => clearTimeout(h as never),
};

beforeEach(() => {
  vi.useFakeTimers({ now: 1_000_000 });
});
afterEach(() => {
  vi.useRealTimers();
});

async function opened(arm?: ArmModel) {
  const link = fakeLink();
  const c = new SerialLinkConnection({
    kind: 'virtual-arduino',
    label: 'Test board',
    openTransport: async () => link.transport,
    session: { clock },
    now: () => Date.now(),
    ...(arm ? { arm } : {}),
  });
  const p = c.open();
  await vi.advanceTimersByTimeAsync(400);
  await p;
  return { link, c };
}

/** The paper's arm with joint 1 narrowed to [0, 90] deg: inside the board's default [0, 180]. */
const NARROW: ArmModel = {
  ...PAPER,
  name: 'Narrow',
  limits: [[0, deg(90)], PAPER.limits[1], PAPER.limits[2]],
};

describe('SerialLinkConnection.setArm: the page’s arm limits apply before anything is sent', () => {
  it('refuses a target outside the arm’s limits that the board would take, naming the joint and arm', async () => {
    const { link, c } = await opened(PAPER);
    c.setArm(NARROW);
    const before = link.writtenLines().length;
    await expect(c.moveTo([deg(120), deg(-30), deg(30)])).rejects.toThrow(
      /target: joint 1 = 120\.0 deg is outside the limits of the arm “Narrow” \[0\.0, 90\.0\] deg/,
    );
    const plan = { periodS: 0.02, setpoints: [{ q: [deg(100), 0, 0] as const, pen: 'up' as const }] };
    const r = await c.run(plan);
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(/setpoint 0: joint 1 = 100\.0 deg is outside the limits of the arm “Narrow”/);
    expect(link.writtenLines().length).toBe(before);
    // Within the arm's limits it is sent as before.
    const sent = c.moveTo([deg(60), deg(-30), deg(30)]);
    await vi.advanceTimersByTimeAsync(100);
    await sent;
    expect(
      link
        .writtenLines()
        .slice(before)
        .some((l) => / M 6000 -3000 3000 /.test(l)),
    ).toBe(true);
    await c.close();
  });
});
