/**
 * The jerk-limited ("S-curve", 7-phase) profile: piecewise-constant jerk, so the acceleration is
 * piecewise linear (trapezoids instead of LSPB's steps) and the velocity is smooth.
 *
 * One axis moves a signed distance D from velocity v0 to velocity vf, both with zero acceleration,
 * within |v| <= V, |a| <= A, |j| <= J. Every profile built here has the form
 *
 *     v0 --(velocity change)--> vp --(cruise at vp for c seconds)--> vp --(velocity change)--> vf
 *
 * where a velocity change by dv with a = 0 at both ends is the fastest one the limits allow: jerk
 * +-J for tj, zero jerk at +-A for ta, -+J for tj, with
 *
 *     |dv| >= A^2 / J:  tj = A / J, ta = |dv| / A - A / J      (A is reached)
 *     |dv| <  A^2 / J:  tj = sqrt(|dv| / J), ta = 0             (A is not reached)
 *
 * Its velocity is point-symmetric about the middle of the change, so it covers (va + vb) / 2 times
 * its duration. The distance d(vp) of the two changes (no cruise) rises monotonically with vp for
 * vp >= max(v0, vf) and for vp <= min(v0, vf), from d(v0) = d(vf) = the direct change v0 -> vf
 * (see {@link scurveOptimal}), which gives the time-optimal profile:
 *
 * - D >= d(V): vp = V and cruise for (D - d(V)) / V (the seven phases, V reached);
 * - d(vf) <= D < d(V): vp in [max(v0, vf), V) with d(vp) = D, no cruise (V never reached);
 * - D < d(vf): the same below, vp in [-V, min(v0, vf)] (slow down, or overshoot and come back).
 *
 * That is the structure of the time-optimal third-order profile with zero boundary accelerations
 * (bang-bang jerk, Pontryagin; the UDDU profiles of Berscheid & Kroeger, "Jerk-limited real-time
 * trajectory generation with arbitrary target states", RSS 2021, the Ruckig library); the unit test
 * compares the durations with Ruckig's to 1e-6 s on the cases of test-support/trajectory/ruckig.json.
 *
 * A longer duration T (to arrive with slower joints) lowers vp and cruises longer:
 * d(vp) + vp (T - Tc(vp)) = D, with Tc the time of the two changes ({@link scurveFixed}).
 *
 * Against Ruckig (scripts/ruckig/make_reference.py, test-support/trajectory/ruckig.json): every
 * one-axis case and every synchronised three-axis rest-to-rest case agrees to 1e-14 s or better
 * (the test asks 1e-6 s). Where we differ, by design:
 * - boundary accelerations: Ruckig takes them, we do not (the page starts and ends moves with a = 0);
 * - a synchronised move with start or end velocities: Ruckig may find that some durations after
 *   the slowest axis's shortest are impossible for another axis ("blocked intervals") and pick a
 *   later common time; we re-solve the other axes at the slowest axis's time within the family
 *   above and refuse the move, naming the joint, when one cannot take it (rest to rest this never
 *   happens: lowering vp reaches any longer time).
 * - Ruckig's time synchronisation re-solves the other axes with its own profile choice; ours keep
 *   the fastest velocity changes and lower the cruise speed, so the other axes' shapes differ while
 *   the common duration is the same.
 */
import { InputError } from '../errors';

/** One constant-jerk phase: `dt` seconds at jerk `j`. */
export interface JerkPhase {
  readonly dt: number;
  readonly j: number;
}

/** A solved jerk-limited profile: start state, phases, and the state at each phase start. */
export interface ScurveProfile {
  readonly p0: number;
  readonly v0: number;
  /** Duration, s (sum of the phases). */
  readonly tf: number;
  /** The final position p0 + D exactly (the last sample is snapped to it). */
  readonly pf: number;
  readonly vf: number;
  /** The peak (cruise) velocity vp. */
  readonly vp: number;
  readonly phases: readonly JerkPhase[];
  /** Start time, position, velocity, acceleration of each phase (4 numbers per phase). */
  readonly starts: Float64Array;
}

/** Limits of one axis, positive and finite. */
export interface JerkLimits {
  readonly V: number;
  readonly A: number;
  readonly J: number;
}

/** The duration of the fastest velocity change by |dv| (a = 0 at both ends). */
function changeTime(dv: number, A: number, J: number): number {
  const d = Math.abs(dv);
  return d >= (A * A) / J ? d / A + A / J : 2 * Math.sqrt(d / J);
}

/** Distance and time of v0 -> vp -> vf with no cruise. */
function twoChanges(v0: number, vp: number, vf: number, A: number, J: number): { d: number; t: number } {
  const t1 = changeTime(vp - v0, A, J);
  const t2 = changeTime(vf - vp, A, J);
  return { d: ((v0 + vp) / 2) * t1 + ((vp + vf) / 2) * t2, t: t1 + t2 };
}

function pushChange(out: JerkPhase[], va: number, vb: number, A: number, J: number): void {
  const dv = vb - va;
  if (dv === 0) return;
  const s = Math.sign(dv);
  const d = Math.abs(dv);
  let tj: number, ta: number;
  if (d >= (A * A) / J) {
    tj = A / J;
    ta = d / A - A / J;
  } else {
    tj = Math.sqrt(d / J);
    ta = 0;
  }
  out.push({ dt: tj, j: s * J });
  if (ta > 0) out.push({ dt: ta, j: 0 });
  out.push({ dt: tj, j: -s * J });
}

/** Builds the profile v0 -> vp, cruise c, vp -> vf from p0. */
function build(p0: number, D: number, v0: number, vp: number, c: number, vf: number, A: number, J: number) {
  const phases: JerkPhase[] = [];
  pushChange(phases, v0, vp, A, J);
  if (c > 0) phases.push({ dt: c, j: 0 });
  pushChange(phases, vp, vf, A, J);
  return fromPhases(p0, v0, phases, p0 + D, vf, vp);
}

/** A profile from its phases (integrated exactly: each phase is a cubic in time). @internal */
export function fromPhases(
  p0: number,
  v0: number,
  phases: readonly JerkPhase[],
  pf: number,
  vf: number,
  vp: number,
): ScurveProfile {
  const starts = new Float64Array(4 * phases.length);
  let t = 0,
    p = p0,
    v = v0,
    a = 0;
  phases.forEach((ph, i) => {
    starts[4 * i] = t;
    starts[4 * i + 1] = p;
    starts[4 * i + 2] = v;
    starts[4 * i + 3] = a;
    const h = ph.dt;
    p += h * (v + h * (a / 2 + (h * ph.j) / 6));
    v += h * (a + (h * ph.j) / 2);
    a += h * ph.j;
    t += h;
  });
  return { p0, v0, tf: t, pf, vf, vp, phases, starts };
}

function checkLimits(l: JerkLimits, v0: number, vf: number, D: number): void {
  for (const [k, x] of [
    ['V', l.V],
    ['A', l.A],
    ['J', l.J],
  ] as const) {
    if (!(Number.isFinite(x) && x > 0))
      throw new InputError(
        `the ${k} limit of a jerk-limited profile must be positive and finite, got ${x}`,
        k,
      );
  }
  for (const [k, x] of [
    ['v0', v0],
    ['vf', vf],
    ['D', D],
  ] as const) {
    if (!Number.isFinite(x)) throw new InputError(`${k} must be a finite number, got ${x}`, k);
  }
  if (Math.abs(v0) > l.V * (1 + 1e-12) || Math.abs(vf) > l.V * (1 + 1e-12))
    throw new InputError(
      `the start and end speeds (${Math.abs(v0)}, ${Math.abs(vf)}) must lie within the speed limit ${l.V}`,
      Math.abs(v0) > l.V ? 'qd0' : 'qdf',
    );
}

/**
 * The vp in [from, to] (from on the side of the direct change) with f(vp) = target, f monotone
 * rising away from `from`. Bisection on w = sqrt(|vp - from|): near the direct change the duration
 * grows as sqrt(|vp - from|), so w is where the duration is smooth (and exact to the last bits).
 */
function solveVp(from: number, to: number, f: (vp: number) => number, target: number): number {
  const sign = Math.sign(to - from);
  let lo = 0,
    hi = Math.sqrt(Math.abs(to - from));
  for (let k = 0; k < 200 && hi - lo > 0; k++) {
    const mid = (lo + hi) / 2;
    if (mid === lo || mid === hi) break;
    const vp = from + sign * mid * mid;
    if (f(vp) < target) lo = mid;
    else hi = mid;
  }
  const w = (lo + hi) / 2;
  return from + sign * w * w;
}

/**
 * The time-optimal jerk-limited profile of one axis from p0 by the signed distance D, from velocity
 * v0 to vf (a = 0 at both ends; |v0|, |vf| <= V), within V, A, J (see the file comment).
 * @throws InputError for limits that are not positive and finite or boundary speeds above V.
 */
export function scurveOptimal(p0: number, D: number, v0: number, vf: number, l: JerkLimits): ScurveProfile {
  checkLimits(l, v0, vf, D);
  const v0c = Math.max(-l.V, Math.min(l.V, v0));
  const vfc = Math.max(-l.V, Math.min(l.V, vf));
  const { A, J, V } = l;
  if (D === 0 && v0c === 0 && vfc === 0) return fromPhases(p0, 0, [], p0, 0, 0);
  const dist = (vp: number) => twoChanges(v0c, vp, vfc, A, J).d;
  const direct = dist(vfc);
  if (D >= direct) {
    const dV = dist(V);
    if (D >= dV) return build(p0, D, v0c, V, (D - dV) / V, vfc, A, J);
    return build(p0, D, v0c, solveVp(Math.max(v0c, vfc), V, dist, D), 0, vfc, A, J);
  }
  const dV = dist(-V);
  if (D <= dV) return build(p0, D, v0c, -V, (D - dV) / -V, vfc, A, J);
  // d falls as vp goes down: solve -d(vp) = -D.
  return build(
    p0,
    D,
    v0c,
    solveVp(Math.min(v0c, vfc), -V, (vp) => -dist(vp), -D),
    0,
    vfc,
    A,
    J,
  );
}

/**
 * A jerk-limited profile of one axis that takes exactly T seconds (T at least the axis's own
 * shortest, {@link scurveOptimal}): the velocity changes stay the fastest ones, vp is lowered and
 * the cruise lengthened until d(vp) + vp (T - Tc(vp)) = D. The root is bracketed by a scan of vp
 * from the optimum's peak towards the other side (the map is not monotone in general), then
 * bisected. Returns null when no profile of this family takes T (possible only with boundary
 * velocities: e.g. arriving at speed, a much longer time may need a stop and a reversal).
 */
export function scurveFixed(
  p0: number,
  D: number,
  v0: number,
  vf: number,
  l: JerkLimits,
  T: number,
): ScurveProfile | null {
  const opt = scurveOptimal(p0, D, v0, vf, l);
  // A joint that stays at rest stays there for any T.
  if (T <= opt.tf || opt.phases.length === 0) return opt;
  const { A, J, V } = l;
  const v0c = Math.max(-V, Math.min(V, v0));
  const vfc = Math.max(-V, Math.min(V, vf));
  // g(vp) = distance covered in T with peak vp, minus D; defined where the changes fit in T.
  const g = (vp: number): number => {
    const c = twoChanges(v0c, vp, vfc, A, J);
    return c.t > T ? NaN : c.d + vp * (T - c.t) - D;
  };
  const N = 2048;
  // Scan from the optimal peak down to -V (or up to V when the optimum goes backwards).
  const dir = opt.vp >= 0 ? -1 : 1;
  const end = dir < 0 ? -V : V;
  let prevV = opt.vp,
    prevG = g(opt.vp);
  for (let i = 1; i <= N; i++) {
    // Dense near the optimum, where the root usually is: quadratic spacing.
    const u = (i / N) ** 2;
    const vp = opt.vp + (end - opt.vp) * u;
    const gv = g(vp);
    if (Number.isFinite(prevG) && Number.isFinite(gv) && (gv === 0 || Math.sign(gv) !== Math.sign(prevG))) {
      let lo = prevV,
        hi = vp,
        glo = prevG;
      for (let k = 0; k < 200; k++) {
        const mid = (lo + hi) / 2;
        if (mid === lo || mid === hi) break;
        const gm = g(mid);
        if (Math.sign(gm) === Math.sign(glo)) {
          lo = mid;
          glo = gm;
        } else hi = mid;
      }
      const vpr = (lo + hi) / 2;
      const c = twoChanges(v0c, vpr, vfc, A, J);
      return build(p0, D, v0c, vpr, Math.max(0, T - c.t), vfc, A, J);
    }
    prevV = vp;
    prevG = gv;
  }
  return null;
}

/**
 * Evaluates a profile at time t into out[offset..offset+3] = (p, v, a, jerk); before 0 the start,
 * at and after tf the end state (p = pf exactly).
 */
export function evalScurve(pr: ScurveProfile, t: number, out: Float64Array | number[], offset = 0): void {
  const n = pr.phases.length;
  if (n === 0 || t <= 0) {
    out[offset] = pr.p0;
    out[offset + 1] = pr.v0;
    out[offset + 2] = 0;
    out[offset + 3] = 0;
    return;
  }
  if (t >= pr.tf) {
    out[offset] = pr.pf;
    out[offset + 1] = pr.vf;
    out[offset + 2] = 0;
    out[offset + 3] = 0;
    return;
  }
  // Phases are few (at most 7): a linear search from the end.
  let i = n - 1;
  while (i > 0 && pr.starts[4 * i]! > t) i--;
  const s = pr.starts;
  const h = t - s[4 * i]!,
    p = s[4 * i + 1]!,
    v = s[4 * i + 2]!,
    a = s[4 * i + 3]!,
    j = pr.phases[i]!.j;
  out[offset] = p + h * (v + h * (a / 2 + (h * j) / 6));
  out[offset + 1] = v + h * (a + (h * j) / 2);
  out[offset + 2] = a + h * j;
  out[offset + 3] = j;
}

/**
 * The normalised jerk-limited shape s: 0 -> 1 in tf = 1, rest to rest, used where a duration is
 * given and no limits are (jtraj, ctraj's path parameter): each blend takes a third of the
 * duration (as LSPB's default V = 1.5 D / tf) and is split into three equal parts, jerk, constant
 * acceleration, jerk. With h = 1/9 the blend ends at speed 2 J h^2 and the move covers 12 J h^3,
 * so J = 1 / (12 h^3) = 60.75, A = J h = 6.75, peak speed 1.5.
 */
export const UNIT_SCURVE: ScurveProfile = (() => {
  const h = 1 / 9,
    J = 1 / (12 * h * h * h);
  return fromPhases(
    0,
    0,
    [
      { dt: h, j: J },
      { dt: h, j: 0 },
      { dt: h, j: -J },
      { dt: 3 * h, j: 0 },
      { dt: h, j: -J },
      { dt: h, j: 0 },
      { dt: h, j: J },
    ],
    1,
    0,
    1.5,
  );
})();
