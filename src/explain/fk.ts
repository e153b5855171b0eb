/**
 * "How it was computed", forward half: the DH table (Table 1) and the transforms of eqs (3)-(8)
 * for the current joint angles, as plain row-major 4x4 numbers a panel prints.
 *
 * The paper writes the chain with the link lengths in the next matrix (eqs 3-6: 0T1 is a pure
 * rotation, 1T2 carries l1, 2T3 carries l2, 3Ttool carries l3); the standard DH link transform of
 * eq (2), A_i = Rot(z, theta_i) Trans(x, a_i), gives the same 0Ttool (eq 8). Both are listed so a
 * student can check either by hand.
 */
import type { ArmModel, JointVector, Pose } from '../arm';
import { dhTransform, forward, forwardFrames, multiply } from '../kinematics';
import type { Mat4 } from '../kinematics';

/** 4 rows of 4 numbers: rows[r][c] is row r, column c (row-major, as printed in the paper). */
export type Rows = readonly (readonly number[])[];

export interface DhRow {
  readonly link: 1 | 2 | 3;
  /** Link twist alpha (rad), length a (cm), offset d (cm), joint angle theta (rad). */
  readonly alpha: number;
  readonly a: number;
  readonly d: number;
  readonly theta: number;
}

export interface NamedMatrix {
  /** Display name: "⁰T₁", "³T_tool". */
  readonly name: string;
  /** The paper's equation number. */
  readonly eq: string;
  /** What it is, in words. */
  readonly label: string;
  readonly rows: Rows;
}

export interface FkExplanation {
  readonly q: JointVector;
  readonly dh: readonly DhRow[];
  /** The paper's chain: eqs 3, 4, 5, 6, then the products 0T3 (eq 7) and 0Ttool (eq 8). */
  readonly chain: readonly NamedMatrix[];
  /** The standard DH link transforms A_i of eq (2), one per row of the DH table. */
  readonly links: readonly NamedMatrix[];
  /** The pen pose read from 0Ttool (eqs 10-12): x, y in cm, phi in rad. */
  readonly pose: Pose;
}

/** Column-major Mat4 to row-major rows, with -0 shown as 0. */
export function toRows(m: Mat4): Rows {
  const rows: number[][] = [];
  for (let r = 0; r < 4; r++) {
    const row: number[] = [];
    for (let c = 0; c < 4; c++) {
      const v = m[c * 4 + r]!;
      row.push(v === 0 ? 0 : v);
    }
    rows.push(row);
  }
  return rows;
}

/** Planar transform Trans(x, a) Rot(z, theta), column-major. */
function transRot(a: number, theta: number): Float64Array {
  const m = dhTransform(0, 0, 0, theta);
  m[12] = a;
  return m;
}

/** The DH table and matrices for joint angles q (rad) on `arm`. Throws InputError like `forward`. */
export function explainForward(arm: ArmModel, q: JointVector): FkExplanation {
  const pose = forward(arm, q); // validates arm and q
  const [a1, a2, a3] = arm.links;
  const t01 = transRot(0, q[0]);
  const t12 = transRot(a1, q[1]);
  const t23 = transRot(a2, q[2]);
  const t3tool = transRot(a3, 0);
  const t03 = multiply(multiply(t01, t12), t23);
  const frames = forwardFrames(arm, q);
  const t0tool = frames[4]!;
  const dh: DhRow[] = [0, 1, 2].map((i) => ({
    link: (i + 1) as 1 | 2 | 3,
    alpha: 0,
    a: arm.links[i]!,
    d: 0,
    theta: q[i]!,
  }));
  return {
    q,
    dh,
    chain: [
      { name: '⁰T₁', eq: '3', label: 'base to joint 2 frame: rotation θ1', rows: toRows(t01) },
      { name: '¹T₂', eq: '4', label: 'along link 1 (l1), rotation θ2', rows: toRows(t12) },
      { name: '²T₃', eq: '5', label: 'along link 2 (l2), rotation θ3', rows: toRows(t23) },
      { name: '³T_tool', eq: '6', label: 'along link 3 (l3) to the pen', rows: toRows(t3tool) },
      { name: '⁰T₃', eq: '7', label: '⁰T₁·¹T₂·²T₃: the wrist frame', rows: toRows(t03) },
      { name: '⁰T_tool', eq: '8', label: '⁰T₃·³T_tool: the pen frame', rows: toRows(t0tool) },
    ],
    links: dh.map((row) => ({
      name: `A${row.link}`,
      eq: '2',
      label: `link ${row.link}: Rot(z, θ${row.link})·Trans(x, a${row.link}) with a${row.link} = ${row.a} cm`,
      rows: toRows(dhTransform(row.a, row.alpha, row.d, row.theta)),
    })),
    pose,
  };
}
