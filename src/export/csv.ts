/**
 * A planned trajectory as CSV, for students who analyse it in MATLAB (`readtable`) or a spreadsheet.
 *
 * One header row naming each column with its unit, then one row per sample:
 * ```
 * t_s,q1_deg,q2_deg,q3_deg,qd1_deg_per_s,qd2_deg_per_s,qd3_deg_per_s,qdd1_deg_per_s2,qdd2_deg_per_s2,qdd3_deg_per_s2,x_cm,y_cm,phi_deg
 * 0,0,0,0,0,0,0,0,0,0,21.3,0,0
 * ```
 * With `units: 'rad'` the angle columns are `_rad`, `_rad_per_s`, `_rad_per_s2`. x and y are the pen
 * position from forward kinematics (eq 8); phi = theta1 + theta2 + theta3 (eq 12), not wrapped, so
 * it stays continuous through +-180 deg. Comma-separated, '.' decimals, LF line ends, no quoting
 * needed (no text fields); numbers to 10 significant digits.
 */
import type { ArmModel, JointVector } from '../arm';
import { toDeg } from '../arm';
import { InputError } from '../errors';
import { forward } from '../kinematics';
import type { TrajectoryN } from '../trajectory';

export type AngleUnit = 'deg' | 'rad';

export interface CsvOptions {
  /** Angle unit of the joint and phi columns (default 'deg', as the page shows them). */
  readonly units?: AngleUnit;
  /** Significant digits (default 10, 1..17). */
  readonly digits?: number;
}

/** The header names, in column order. */
export function csvHeader(units: AngleUnit = 'deg'): string[] {
  const u = units;
  const cols = ['t_s'];
  for (const [name, suffix] of [
    ['q', ''],
    ['qd', '_per_s'],
    ['qdd', '_per_s2'],
  ] as const)
    for (let j = 1; j <= 3; j++) cols.push(`${name}${j}_${u}${suffix}`);
  cols.push('x_cm', 'y_cm', `phi_${u}`);
  return cols;
}

function formatter(digits: number): (x: number) => string {
  return (x) => {
    if (x === 0) return '0'; // also -0
    const s = String(Number(x.toPrecision(digits)));
    return s === '-0' ? '0' : s;
  };
}

/**
 * The options checked, as what writes the cells: the unit, a number to `digits` significant
 * digits (shortest form, never `-0`) and an angle in the unit. @internal (setpoints.ts)
 */
export function csvCells(options: CsvOptions): {
  units: AngleUnit;
  num: (x: number) => string;
  angle: (rad: number) => string;
} {
  const units = options.units ?? 'deg';
  if (units !== 'deg' && units !== 'rad')
    throw new InputError(`units must be 'deg' or 'rad', got ${String(units)}`, 'units');
  const digits = options.digits ?? 10;
  if (!Number.isInteger(digits) || digits < 1 || digits > 17)
    throw new InputError(`digits must be a whole number from 1 to 17, got ${digits}`, 'digits');
  const num = formatter(digits);
  return { units, num, angle: units === 'deg' ? (r) => num(toDeg(r)) : num };
}

function checkRows(rows: unknown, name: string, n: number): void {
  if (!Array.isArray(rows) || rows.length !== n)
    throw new InputError(
      `traj.${name} must have one row per time sample (${n}), got ${Array.isArray(rows) ? rows.length : typeof rows}`,
      `traj.${name}`,
    );
  rows.forEach((r: unknown, k) => {
    if (!Array.isArray(r) || r.length !== 3)
      throw new InputError(`traj.${name}[${k}] must be 3 joint values`, `traj.${name}`);
    for (const v of r)
      if (typeof v !== 'number' || !Number.isFinite(v))
        throw new InputError(`traj.${name}[${k}] must be finite numbers, got ${String(v)}`, `traj.${name}`);
  });
}

/**
 * The trajectory of a 3-joint arm as CSV text (header row plus one row per sample).
 * @throws InputError when the trajectory is empty, its arrays disagree in length, a row is not 3
 *   finite numbers, or the options are out of range.
 */
export function trajectoryCsv(arm: ArmModel, traj: TrajectoryN, options: CsvOptions = {}): string {
  const { units, num: f, angle } = csvCells(options);
  const n = traj.t.length;
  if (n === 0) throw new InputError('the trajectory has no samples; plan a move first', 'traj.t');
  for (const v of traj.t)
    if (!Number.isFinite(v)) throw new InputError(`traj.t must be finite times in seconds`, 'traj.t');
  checkRows(traj.q, 'q', n);
  checkRows(traj.qd, 'qd', n);
  checkRows(traj.qdd, 'qdd', n);
  const lines = [csvHeader(units).join(',')];
  for (let k = 0; k < n; k++) {
    const q = traj.q[k]!;
    const p = forward(arm, q as unknown as JointVector);
    const cells = [f(traj.t[k]!)];
    for (const row of [q, traj.qd[k]!, traj.qdd[k]!]) for (let j = 0; j < 3; j++) cells.push(angle(row[j]!));
    cells.push(f(p.x), f(p.y), angle(q[0]! + q[1]! + q[2]!));
    lines.push(cells.join(','));
  }
  return lines.join('\n') + '\n';
}

/** A file name for the download: "arm3r-quintic-joint-3s.csv". */
export function csvFileName(profile: string, space: string, durationS: number): string {
  const safe = (s: string) =>
    s
      .toLowerCase()
      .replace(/[^a-z0-9]+/g, '-')
      .replace(/^-|-$/g, '') || 'move';
  const dur = Number.isFinite(durationS) ? `-${+durationS.toFixed(2)}s` : '';
  return `arm3r-${safe(profile)}-${safe(space)}${dur}.csv`;
}
