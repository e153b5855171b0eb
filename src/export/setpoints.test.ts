import { describe, expect, it } from 'vitest';
import { PAPER, deg } from '../arm';
import type { MotionPlan } from '../connection/types';
import { setpointsCsv } from './index';

const plan: MotionPlan = {
  periodS: 0.02,
  setpoints: [
    { q: [0, 0, 0], pen: 'up' },
    { q: [deg(90), deg(-90), deg(90)], pen: 'down' },
  ],
};

describe('setpointsCsv', () => {
  it('one row per setpoint: t, the joints, the pen, the pen’s position and phi (eq 12, unwrapped)', () => {
    expect(setpointsCsv(PAPER, plan)).toBe(
      't_s,q1_deg,q2_deg,q3_deg,pen,x_cm,y_cm,phi_deg\n0,0,0,0,up,21.3,0,0\n0.02,90,-90,90,down,9.8,11.5,90\n',
    );
    const rad = setpointsCsv(PAPER, plan, { units: 'rad', digits: 4 }).split('\n');
    expect(rad[0]).toBe('t_s,q1_rad,q2_rad,q3_rad,pen,x_cm,y_cm,phi_rad');
    expect(rad[2]).toBe('0.02,1.571,-1.571,1.571,down,9.8,11.5,1.571');
  });

  it('refuses an empty plan, a bad period and non-finite joints, saying which', () => {
    expect(() => setpointsCsv(PAPER, { periodS: 0.02, setpoints: [] })).toThrow(/the plan has no setpoints/);
    expect(() => setpointsCsv(PAPER, { ...plan, periodS: 0 })).toThrow(/periodS must be a positive number/);
    const nan: MotionPlan = { periodS: 0.02, setpoints: [{ q: [NaN, 0, 0], pen: 'up' }] };
    expect(() => setpointsCsv(PAPER, nan)).toThrow(/setpoint 0 must be finite joint angles/);
    expect(() => setpointsCsv(PAPER, plan, { digits: 0 })).toThrow(
      /digits must be a whole number from 1 to 17/,
    );
  });
});
