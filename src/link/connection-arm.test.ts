import { describe, expect, it } from 'vitest';
import { PAPER, deg } from '../arm';
import type { ArmModel } from '../arm';
import { opened as openedBoard } from '../../test-support/link/firmware-connection';

/** A connection to the real firmware in avr8js, planning for `arm`. */
const opened = (arm?: ArmModel) => openedBoard({}, {}, arm ? { arm } : {});

/** The paper's arm with joint 1 narrowed to [0, 90] deg: inside the board's default [0, 180]. */
const NARROW: ArmModel = {
  ...PAPER,
  name: 'Narrow',
  limits: [[0, deg(90)], PAPER.limits[1], PAPER.limits[2]],
};

describe(
  'SerialLinkConnection.setArm: the page’s arm limits apply before anything is sent',
  { timeout: 300_000 },
  () => {
    it('refuses a target outside the arm’s limits that the board would take, naming the joint and arm', async () => {
      const { link, c } = await opened(PAPER);
      c.setArm(NARROW);
      const before = link.writtenLines().length;
      await expect(c.moveTo([deg(120), deg(-30), deg(30)])).rejects.toThrow(
        /target: θ1 = 120° is outside its range on the arm “Narrow”: allowed 0° to 90°/,
      );
      const plan = { periodS: 0.02, setpoints: [{ q: [deg(100), 0, 0] as const, pen: 'up' as const }] };
      const r = await c.run(plan);
      expect(r.completed).toBe(false);
      expect(r.reason).toMatch(/setpoint 0: θ1 = 100° is outside its range on the arm “Narrow”/);
      expect(link.writtenLines().length).toBe(before);
      // Within the arm's limits it is sent as before.
      const sent = c.moveTo([deg(60), deg(-30), deg(30)]);
      await link.run(100);
      await sent;
      expect(
        link
          .writtenLines()
          .slice(before)
          .some((l) => / M 6000 -3000 3000 /.test(l)),
      ).toBe(true);
      await link.settle(c.close(), 1000);
    });
  },
);
