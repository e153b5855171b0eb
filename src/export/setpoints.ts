/**
 * A motion plan (the setpoints the arm is streamed: a writing job, a program step) as CSV, in the
 * same conventions as trajectoryCsv (csv.ts): a header naming each column with its unit, then one
 * row per setpoint.
 * ```
 * t_s,q1_deg,q2_deg,q3_deg,pen,x_cm,y_cm,phi_deg
 * 0,0,0,0,up,21.3,0,0
 * ```
 * t = k * periodS; pen is `up` or `down`; x, y the pen from forward kinematics (eq 8); phi =
 * theta1 + theta2 + theta3 (eq 12), not wrapped. A plan carries no velocities (the setpoints are
 * what is sent), so there are no qd or qdd columns.
 */
import type { ArmModel } from '../arm';
import { InputError } from '../errors';
import { forward } from '../kinematics';
import type { MotionPlan } from '../connection/types';
import { csvCells, type CsvOptions } from './csv';

export function setpointsHeader(units: 'deg' | 'rad' = 'deg'): string[] {
  return ['t_s', `q1_${units}`, `q2_${units}`, `q3_${units}`, 'pen', 'x_cm', 'y_cm', `phi_${units}`];
}

/** @throws InputError when the plan is empty, its period is not positive or a setpoint not finite. */
export function setpointsCsv(arm: ArmModel, plan: MotionPlan, options: CsvOptions = {}): string {
  const { units, num: f, angle } = csvCells(options);
  if (!(plan.periodS > 0) || !Number.isFinite(plan.periodS))
    throw new InputError(`plan.periodS must be a positive number of seconds, got ${plan.periodS}`, 'periodS');
  if (plan.setpoints.length === 0) throw new InputError('the plan has no setpoints', 'setpoints');
  const lines = [setpointsHeader(units).join(',')];
  plan.setpoints.forEach((s, k) => {
    if (!s.q.every(Number.isFinite))
      throw new InputError(`setpoint ${k} must be finite joint angles`, 'setpoints');
    const p = forward(arm, s.q);
    const q = s.q.map(angle);
    lines.push([f(k * plan.periodS), ...q, s.pen, f(p.x), f(p.y), angle(s.q[0] + s.q[1] + s.q[2])].join(','));
  });
  return lines.join('\n') + '\n';
}
