import { InputError } from '../errors';
import { evalLspb, lspbPhases, lspbProfile, type LspbProfile } from './lspb';
import { PROFILE_TABLE, checkProfile, type BoundaryName } from './profiles';
import { quinticCoefficients } from './quintic';
import { UNIT_SCURVE, evalScurve } from './scurve';
import type { Phase, Profile, TrajectoryN } from './types';
import { finiteOutput, timeVector, vector } from './validate';
import { jointRows, scaledRows } from './rows';

export interface JtrajOptions {
  /** The time profile every joint follows (default 'quintic', as the toolbox's jtraj). */
  readonly profile?: Profile;
  /** Initial joint velocities, per second (cubic, quintic; default zeros). */
  readonly qd0?: readonly number[];
  /** Final joint velocities, per second (cubic, quintic; default zeros). */
  readonly qdf?: readonly number[];
  /** Initial joint accelerations, per second squared (quintic only; default zeros). */
  readonly qdd0?: readonly number[];
  /** Final joint accelerations, per second squared (quintic only; default zeros). */
  readonly qddf?: readonly number[];
  /**
   * Cruise velocity of each joint (lspb only), each used as |V_j| sign(qf_j - q0_j) and each within
   * [|D_j| / tf, 2 |D_j| / tf]; default 1.5 D_j / tf for every joint.
   */
  readonly V?: readonly number[];
}

/**
 * Joint-space trajectory: every joint from q0[j] to qf[j] with the same profile over the same sample
 * times `t` (seconds from 0, tf = last sample), so all joints start and arrive together. Rows of the
 * result are samples, columns joints (radians, rad/s, rad/s^2 for an arm).
 *
 * - 'quintic' (default): {@link quintic} per joint; with zero boundary accelerations this is the
 *   Robotics Toolbox's `jtraj(q0, qf, t, qd0, qd1)` and matches it to 1e-12 (fixture test).
 * - 'cubic': {@link cubic} per joint (boundary velocities only).
 * - 'lspb': {@link lspb} per joint with its own V; each joint's phases carry `joint`.
 *
 * For velocity and acceleration limits use {@link scaledJtraj}, which picks the duration.
 *
 * @throws InputError for mismatched lengths, non-finite values, a bad time vector, options that do
 *   not apply to the profile, or a V out of range.
 */
export function jtraj(
  q0: readonly number[],
  qf: readonly number[],
  t: readonly number[],
  options: JtrajOptions = {},
): TrajectoryN {
  const a = vector(q0, 'q0');
  const nj = a.length;
  const b = vector(qf, 'qf', nj);
  const tf = timeVector(t);
  const prof = checkProfile(options.profile, 'profile', 'quintic');
  const zeros = new Array<number>(nj).fill(0);
  // The options the profile takes come from its table entry; any other is refused.
  const accepts: readonly BoundaryName[] = PROFILE_TABLE[prof].accepts;
  const opt = (name: BoundaryName) => {
    const v = options[name];
    if (v === undefined) return undefined;
    if (!accepts.includes(name)) {
      const takers = (Object.keys(PROFILE_TABLE) as Profile[]).filter((p) =>
        (PROFILE_TABLE[p].accepts as readonly BoundaryName[]).includes(name),
      );
      throw new InputError(
        `${name} applies to the ${takers.join(' and ')} profile${takers.length > 1 ? 's' : ''} only, not '${prof}'`,
        name,
      );
    }
    return vector(v, name, nj);
  };
  const qd0 = opt('qd0') ?? zeros;
  const qdf = opt('qdf') ?? zeros;
  const qdd0 = opt('qdd0') ?? zeros;
  const qddf = opt('qddf') ?? zeros;
  const V = opt('V');

  const n = t.length;
  const q: number[][] = new Array(n);
  const qd: number[][] = new Array(n);
  const qdd: number[][] = new Array(n);
  let phases: Phase[] | undefined;

  switch (prof) {
    case 'lspb':
      phases = lspbJoints(a, b, t, tf, V, q, qd, qdd);
      break;
    case 'jerk':
      jerkJoints(a, b, t, tf, q, qd, qdd);
      break;
    case 'cubic':
    case 'quintic':
      polynomialJoints(prof, a, b, t, tf, qd0, qdf, qdd0, qddf, q, qd, qdd);
      break;
    default: {
      const never: never = prof;
      throw new InputError(`unknown profile ${String(never)}`, 'profile');
    }
  }
  finiteOutput('jtraj', q, qd, qdd);
  const result: TrajectoryN = { t: [...t], q, qd, qdd, source: 'jtraj' };
  return phases ? { ...result, phases } : result;
}

/** LSPB per joint, each with its own V (the rows of q, qd, qdd filled in place); its phases. */
function lspbJoints(
  a: readonly number[],
  b: readonly number[],
  t: readonly number[],
  tf: number,
  V: readonly number[] | undefined,
  q: number[][],
  qd: number[][],
  qdd: number[][],
): Phase[] {
  const nj = a.length;
  const n = t.length;
  const profiles: LspbProfile[] = [];
  const phases: Phase[] = [];
  for (let j = 0; j < nj; j++) {
    let p: LspbProfile;
    try {
      p = lspbProfile(a[j]!, b[j]!, tf, V?.[j]);
    } catch (e) {
      if (e instanceof InputError) throw new InputError(`joint ${j}: ${e.message}`, `V[${j}]`);
      throw e;
    }
    profiles.push(p);
    phases.push(...lspbPhases(p, j));
  }
  jointRows(n, nj, (k, j, out) => evalLspb(profiles[j]!, t[k]!, out), q, qd, qdd);
  return phases;
}

/**
 * The jerk-limited shape over the duration for every joint: q_j = a_j + D_j s(t / tf), so the
 * shape is evaluated once per sample for all joints (rest to rest; the shape of UNIT_SCURVE).
 */
function jerkJoints(
  a: readonly number[],
  b: readonly number[],
  t: readonly number[],
  tf: number,
  q: number[][],
  qd: number[][],
  qdd: number[][],
): void {
  const u = UNIT_SCURVE.tf;
  const n = t.length;
  scaledRows(
    a,
    b,
    n,
    (k, s) => {
      // The unit shape runs over UNIT_SCURVE.tf: its rates scale by u / tf per derivative.
      evalScurve(UNIT_SCURVE, (t[k]! / tf) * u, s);
      s[1] = s[1]! / tf;
      s[2] = s[2]! / (tf * tf);
    },
    q,
    qd,
    qdd,
  );
  q[n - 1] = [...b];
}

/** Cubic or quintic per joint, with the boundary conditions. */
function polynomialJoints(
  prof: 'cubic' | 'quintic',
  a: readonly number[],
  b: readonly number[],
  t: readonly number[],
  tf: number,
  qd0: readonly number[],
  qdf: readonly number[],
  qdd0: readonly number[],
  qddf: readonly number[],
  q: number[][],
  qd: number[][],
  qdd: number[][],
): void {
  const n = t.length;
  const nj = a.length;
  const still = (v: readonly number[]) => v.every((x) => x === 0);
  if (still(qd0) && still(qdf) && still(qdd0) && still(qddf)) {
    // Rest to rest every joint is q_j = a_j + D_j s(tau) with the same normalised s: evaluate s and
    // its rates once per sample for all joints (the toolbox's jtraj case, and the page's usual one).
    const tf2 = tf * tf;
    const quin = prof === 'quintic';
    scaledRows(
      a,
      b,
      n,
      (k, s) => {
        const u = t[k]! / tf;
        // cubic 3u^2 - 2u^3; quintic 10u^3 - 15u^4 + 6u^5 (and their derivatives in u).
        s[0] = quin ? u * u * u * (10 + u * (-15 + 6 * u)) : u * u * (3 - 2 * u);
        s[1] = (quin ? u * u * (30 + u * (-60 + 30 * u)) : 6 * u * (1 - u)) / tf;
        s[2] = (quin ? u * (60 + u * (-180 + 120 * u)) : 6 - 12 * u) / tf2;
      },
      q,
      qd,
      qdd,
    );
    q[0] = [...a];
    q[n - 1] = [...b];
    return;
  }
  // A cubic is a quintic whose tau^4 and tau^5 terms vanish: same evaluation, other coefficients.
  const coeffs = a.map((_, j) => {
    const D = b[j]! - a[j]!;
    const v0 = qd0[j]! * tf;
    const vf = qdf[j]! * tf;
    return prof === 'cubic'
      ? [a[j]!, v0, 3 * D - 2 * v0 - vf, -2 * D + v0 + vf, 0, 0]
      : quinticCoefficients(a[j]!, b[j]!, tf, qd0[j]!, qdf[j]!, qdd0[j]!, qddf[j]!);
  });
  const tf2 = tf * tf;
  const c = coeffs.flat();
  for (let k = 0; k < n; k++) {
    const s = t[k]! / tf;
    const rq = new Array<number>(nj);
    const rqd = new Array<number>(nj);
    const rqdd = new Array<number>(nj);
    for (let j = 0, o = 0; j < nj; j++, o += 6) {
      const c0 = c[o]!,
        c1 = c[o + 1]!,
        c2 = c[o + 2]!,
        c3 = c[o + 3]!,
        c4 = c[o + 4]!,
        c5 = c[o + 5]!;
      rq[j] = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
      rqd[j] = (c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))) / tf;
      rqdd[j] = (2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))) / tf2;
    }
    q[k] = rq;
    qd[k] = rqd;
    qdd[k] = rqdd;
  }
  // Boundary values exactly.
  q[0] = [...a];
  qd[0] = [...qd0];
  q[n - 1] = [...b];
  qd[n - 1] = [...qdf];
  if (prof === 'quintic') {
    qdd[0] = [...qdd0];
    qdd[n - 1] = [...qddf];
  }
}
