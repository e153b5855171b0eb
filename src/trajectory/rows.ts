/**
 * Writing a multi-joint trajectory's rows (q, qd, qdd: one array of joints per sample), the two
 * ways the profiles are evaluated:
 *
 * - `scaledRows`: every joint follows one normalised shape, q_j(t) = a_j + D_j s(t) with
 *   D_j = b_j - a_j, so s and its time rates are evaluated once per sample for all joints (rest to
 *   rest cubic, quintic and jerk-limited moves: the toolbox's `jtraj` case);
 * - `jointRows`: each joint has its own profile, evaluated per joint and sample (LSPB with a
 *   cruise speed per joint, synchronised jerk-limited joints).
 */

/**
 * Fills rows 0..n-1 with a_j + D_j s, D_j s', D_j s''; `shape(k, out)` writes [s, s', s''] at
 * sample k, the rates per second.
 */
export function scaledRows(
  a: readonly number[],
  b: readonly number[],
  n: number,
  shape: (k: number, out: number[]) => void,
  q: number[][],
  qd: number[][],
  qdd: number[][],
): void {
  const nj = a.length;
  const D = a.map((x, j) => b[j]! - x);
  const s = [0, 0, 0, 0];
  for (let k = 0; k < n; k++) {
    shape(k, s);
    const rq = new Array<number>(nj),
      rqd = new Array<number>(nj),
      rqdd = new Array<number>(nj);
    for (let j = 0; j < nj; j++) {
      rq[j] = a[j]! + D[j]! * s[0]!;
      rqd[j] = D[j]! * s[1]!;
      rqdd[j] = D[j]! * s[2]!;
    }
    q[k] = rq;
    qd[k] = rqd;
    qdd[k] = rqdd;
  }
}

/** Fills rows 0..n-1 of nj joints; `at(k, j, out)` writes joint j's [q, qd, qdd] at sample k. */
export function jointRows(
  n: number,
  nj: number,
  at: (k: number, j: number, out: number[]) => void,
  q: number[][],
  qd: number[][],
  qdd: number[][],
): void {
  const out = [0, 0, 0, 0];
  for (let k = 0; k < n; k++) {
    const rq = new Array<number>(nj),
      rqd = new Array<number>(nj),
      rqdd = new Array<number>(nj);
    for (let j = 0; j < nj; j++) {
      at(k, j, out);
      rq[j] = out[0]!;
      rqd[j] = out[1]!;
      rqdd[j] = out[2]!;
    }
    q[k] = rq;
    qd[k] = rqd;
    qdd[k] = rqdd;
  }
}
