/**
 * The tool path: strokes into a MotionPlan the firmware executes (setpoints at a fixed period).
 *
 * - Pen-down strokes are Cartesian paths: straight lines between the stroke's vertices, with each
 *   corner either stopped at (the pen comes to rest on the vertex) or blended by a circular arc
 *   tangent to both lines whose distance from the vertex is at most `blendToleranceCm`. Corners
 *   turning by more than `maxBlendTurn` are always stopped at. Each run between stops is timed by
 *   the trajectory library's LSPB time scaling (scaledJtraj) of the path length s(t), rest to rest,
 *   with the cruise speed and acceleration along the path chosen so every joint stays within its
 *   speed and acceleration limits (see {@link sectionLimits}), and the joints come from the
 *   closed-form IK at every sample (the branch nearest the previous sample).
 * - Pen-up travel is a joint-space LSPB move at the servos' limits (scaledJtraj), faster than
 *   following a Cartesian line.
 * - Pen lift and drop hold the arm still for `settleS` while the pen servo moves; before a drop
 *   the arm also waits `dwellS` with the pen up so the servos' lag settles on the stroke's start.
 * - The plan starts by lifting the pen where the arm is (`start`, default home) and, by default,
 *   returns there at the end.
 *
 * Accuracy: the firmware interpolates linearly in joint space between setpoints, so between two
 * samples the pen leaves the ideal line a little. The plan is checked against the ideal stroke
 * (the original polyline) at every pen-down sample and at the midpoint of every pen-down interval;
 * a run whose error exceeds `toleranceCm` is slowed down and re-timed.
 */
import type { ArmModel, JointVector } from '../arm/model';
import { ensureArm } from '../arm/validate';
import { outsideLimits } from '../arm/limits';
import { deg, toDeg } from '../arm/units';
import { InputError, describeValue } from '../errors';
import { ArmSolver, inverse } from '../kinematics';
import {
  MAX_DURATION_S,
  checkProfile,
  checkSetpoints,
  minDuration,
  scaledJtraj,
  type Profile,
} from '../trajectory';
import { armJerk } from '../arm/presets';
import type { MotionPlan, PenState, Setpoint } from '../connection/types';
import { dedupe, distToPolyline, type Point, type Stroke } from './geometry';
import { WRITING_MAX_DURATION_S, checkDrawing } from './limits';
import { checkReach, checkStrokes, type ReachReport } from './reach';
import { simplifyPolyline } from './simplify';

export interface ToolPathOptions {
  /** Pen orientation: fixed (rad) or 'auto' (default): the phi keeping the joints farthest from their limits. */
  readonly phi?: number | 'auto';
  /** Setpoint period, s (default 0.02: the firmware's servo frame). */
  readonly periodS?: number;
  /** Time a pen lift or drop takes, s (default 0.25). */
  readonly settleS?: number;
  /** Wait with the pen up at a stroke's start before dropping, s (default 0.1). */
  readonly dwellS?: number;
  /** 'blend' (default): round corners within blendToleranceCm; 'stop': come to rest at every vertex. */
  readonly corners?: 'stop' | 'blend';
  /** Largest distance of a blend arc from its corner, cm (default 0.01 = 0.1 mm). */
  readonly blendToleranceCm?: number;
  /** Corners turning more than this (rad, default 60 deg) are stopped at even when blending. */
  readonly maxBlendTurn?: number;
  /** Pen speed cap while drawing, cm/s (default 4); the servo limits may make it slower. */
  readonly penSpeed?: number;
  /** Pen acceleration cap while drawing, cm/s^2 (default 40). */
  readonly penAccel?: number;
  /** Largest allowed distance of the pen from the ideal stroke in the model, cm (default 0.02 = 0.2 mm). */
  readonly toleranceCm?: number;
  /** Where the arm is when the plan starts (default arm.home). */
  readonly start?: JointVector;
  /** Return to `start` at the end (default true). */
  readonly returnToStart?: boolean;
  /** Joint speed / acceleration limits (default arm.maxSpeed / arm.maxAccel). */
  readonly maxSpeed?: readonly number[];
  readonly maxAccel?: readonly number[];
  /**
   * The time profile of the pen-up travels and of the pen along each run (default 'lspb'; 'jerk'
   * for the jerk-limited one: the joints' jerk limit is armJerk(arm), the pen's along a run its
   * acceleration cap / 0.1 s, the MG995 preset's ratio). Any name of the profile table.
   */
  readonly profile?: Profile;
  /** Called after each stroke is planned (strokes done, of all), for a progress bar. */
  readonly onProgress?: (strokesDone: number, strokes: number) => void;
}

export type SegmentKind = 'lift' | 'travel' | 'dwell' | 'drop' | 'draw';

/** A stretch of the plan: setpoints first..last (inclusive) doing one thing. */
export interface PlanSegment {
  readonly kind: SegmentKind;
  /** The stroke it belongs to (null for the first lift and the return travel). */
  readonly stroke: number | null;
  readonly first: number;
  readonly last: number;
}

export interface WritingPlan {
  readonly ok: true;
  readonly plan: MotionPlan;
  readonly segments: PlanSegment[];
  /** The pen orientation used, rad. */
  readonly phi: number;
  /** The smallest joint margin over the strokes, rad. */
  readonly marginRad: number;
  /** Total time, s (= (setpoints - 1) * period). */
  readonly durationS: number;
  /** Time with the pen down and moving, s; time travelling with the pen up, s. */
  readonly drawS: number;
  readonly travelS: number;
  /** The ideal strokes as given (deduplicated), cm. */
  readonly strokes: Stroke[];
  /** Ink length, cm. */
  readonly inkCm: number;
  /**
   * The largest distance of the modelled pen from the ideal stroke over every pen-down sample and
   * every midpoint of joint-linear interpolation between them, cm.
   */
  readonly maxDeviationCm: number;
}

export interface WritingFailure {
  readonly ok: false;
  readonly message: string;
  /** The reach check, when that is what failed (which strokes, which points). */
  readonly reach?: ReachReport;
}

interface Opts {
  profile: Profile;
  jmax: readonly number[];
  phi: number | 'auto';
  dt: number;
  settle: number;
  dwell: number;
  corners: 'stop' | 'blend';
  blendTol: number;
  maxTurn: number;
  penSpeed: number;
  penAccel: number;
  tol: number;
  start: JointVector;
  ret: boolean;
  vmax: number[];
  amax: number[];
  /** This job's IK solver for the arm (its scratch record is this job's alone). */
  ik: ArmSolver;
}

function num(v: unknown, field: string, what: string, lo: number, hi: number, fallback: number): number {
  if (v === undefined) return fallback;
  if (typeof v !== 'number' || !Number.isFinite(v) || v < lo || v > hi)
    throw new InputError(`${field} must be ${what} from ${lo} to ${hi}, got ${describeValue(v)}`, field);
  return v;
}

function options(arm: ArmModel, o: ToolPathOptions): Opts {
  const lim = (v: readonly number[] | undefined, def: readonly number[], field: string, unit: string) => {
    const a = v ?? def;
    if (!Array.isArray(a) || a.length !== 3 || !a.every((x) => Number.isFinite(x) && x > 0))
      throw new InputError(`${field} must be 3 positive numbers in ${unit}, got ${describeValue(a)}`, field);
    return [...a];
  };
  if (o.corners !== undefined && o.corners !== 'stop' && o.corners !== 'blend')
    throw new InputError(`corners must be 'stop' or 'blend', got ${describeValue(o.corners)}`, 'corners');
  const start = o.start ?? arm.home;
  if (!Array.isArray(start) || start.length !== 3 || !start.every(Number.isFinite))
    throw new InputError(
      `start must be 3 finite joint angles in radians, got ${describeValue(start)}`,
      'start',
    );
  const outside = outsideLimits(arm, start, 'start');
  if (outside) throw new InputError(outside, 'start');
  return {
    phi: o.phi ?? 'auto',
    dt: num(o.periodS, 'periodS', 'a period in s', 0.005, 1, 0.02),
    settle: num(o.settleS, 'settleS', 'a pen settle time in s', 0, 5, 0.25),
    dwell: num(o.dwellS, 'dwellS', 'a wait in s', 0, 5, 0.1),
    corners: o.corners ?? 'blend',
    blendTol: num(o.blendToleranceCm, 'blendToleranceCm', 'a corner deviation in cm', 0.0001, 1, 0.01),
    maxTurn: num(o.maxBlendTurn, 'maxBlendTurn', 'a corner angle in rad', 0, Math.PI, deg(60)),
    penSpeed: num(o.penSpeed, 'penSpeed', 'a pen speed in cm/s', 0.1, 1000, 4),
    penAccel: num(o.penAccel, 'penAccel', 'a pen acceleration in cm/s^2', 0.1, 100000, 40),
    tol: num(o.toleranceCm, 'toleranceCm', 'a distance in cm', 0.001, 1, 0.02),
    start: [start[0], start[1], start[2]],
    ret: o.returnToStart ?? true,
    profile: checkProfile(o.profile, 'profile', 'lspb'),
    jmax: armJerk(arm),
    vmax: lim(o.maxSpeed, arm.maxSpeed, 'maxSpeed', 'rad/s'),
    amax: lim(o.maxAccel, arm.maxAccel, 'maxAccel', 'rad/s^2'),
    ik: new ArmSolver(arm),
  };
}

// ------------------------------------------------------------------------------ path geometry

type Piece =
  | { kind: 'line'; ax: number; ay: number; dx: number; dy: number; len: number }
  | { kind: 'arc'; cx: number; cy: number; r: number; a0: number; dir: 1 | -1; len: number };

/**
 * The stroke's runs between stops: lines with blend arcs at the corners that are blended. A corner
 * turning by theta gets an arc of radius R tangent to both lines at distance T = R tan(theta/2)
 * from the vertex; the arc's distance from the vertex is R (1 / cos(theta/2) - 1), set to the
 * tolerance, with T capped at half of either neighbouring segment (blends never overlap).
 * Each run also gives the vertices it spans (from..to), whose polyline it must stay near.
 */
export function strokeSections(
  points: readonly Point[],
  o: Pick<Opts, 'corners' | 'blendTol' | 'maxTurn'>,
): { pieces: Piece[]; from: number; to: number }[] {
  const n = points.length;
  const dir: [number, number][] = [];
  const len: number[] = [];
  for (let i = 0; i + 1 < n; i++) {
    const dx = points[i + 1]![0] - points[i]![0],
      dy = points[i + 1]![1] - points[i]![1];
    const l = Math.hypot(dx, dy);
    len.push(l);
    dir.push([dx / l, dy / l]);
  }
  // Per interior vertex: 'stop', 'pass' (collinear) or the blend tangent length.
  const T = new Array<number>(n).fill(0);
  const stop = new Array<boolean>(n).fill(false);
  for (let i = 1; i + 1 < n; i++) {
    const u = dir[i - 1]!,
      w = dir[i]!;
    const cos = Math.max(-1, Math.min(1, u[0] * w[0] + u[1] * w[1]));
    const theta = Math.acos(cos);
    if (theta < 1e-9) continue;
    if (o.corners === 'stop' || theta > o.maxTurn) {
      stop[i] = true;
      continue;
    }
    const half = theta / 2;
    const R = o.blendTol / (1 / Math.cos(half) - 1);
    T[i] = Math.min(R * Math.tan(half), 0.5 * len[i - 1]!, 0.5 * len[i]!);
  }
  const sections: { pieces: Piece[]; from: number; to: number }[] = [];
  let cur: Piece[] = [];
  let from = 0;
  for (let i = 0; i + 1 < n; i++) {
    const [dx, dy] = dir[i]!;
    const p = points[i]!;
    const t0 = T[i]!,
      t1 = T[i + 1]!;
    const l = len[i]! - t0 - t1;
    if (l > 1e-12) cur.push({ kind: 'line', ax: p[0] + dx * t0, ay: p[1] + dy * t0, dx, dy, len: l });
    if (i + 1 < n - 1 && t1 > 0) {
      const w = dir[i + 1]!;
      const cross = dx * w[1] - dy * w[0];
      const theta = Math.acos(Math.max(-1, Math.min(1, dx * w[0] + dy * w[1])));
      const R = t1 / Math.tan(theta / 2);
      const sgn: 1 | -1 = cross > 0 ? 1 : -1;
      const q = points[i + 1]!;
      const tx = q[0] - dx * t1,
        ty = q[1] - dy * t1;
      // Centre: to the left of the travel direction when turning left.
      const cx = tx - sgn * dy * R,
        cy = ty + sgn * dx * R;
      cur.push({ kind: 'arc', cx, cy, r: R, a0: Math.atan2(ty - cy, tx - cx), dir: sgn, len: R * theta });
    }
    if (stop[i + 1] || i + 1 === n - 1) {
      if (cur.length) sections.push({ pieces: cur, from, to: i + 1 });
      cur = [];
      from = i + 1;
    }
  }
  return sections;
}

/** The point at arc length u along the section (pieces in order; `hint` speeds up monotone queries). */
function pointAt(sec: Piece[], u: number, out: [number, number], hint: { i: number; s0: number }): void {
  while (hint.i < sec.length - 1 && u > hint.s0 + sec[hint.i]!.len) {
    hint.s0 += sec[hint.i]!.len;
    hint.i++;
  }
  const p = sec[hint.i]!;
  const v = Math.max(0, Math.min(p.len, u - hint.s0));
  if (p.kind === 'line') {
    out[0] = p.ax + p.dx * v;
    out[1] = p.ay + p.dy * v;
  } else {
    const a = p.a0 + (p.dir * v) / p.r;
    out[0] = p.cx + p.r * Math.cos(a);
    out[1] = p.cy + p.r * Math.sin(a);
  }
}

// ------------------------------------------------------------------------------ IK along a path

/**
 * Joint angles for the pen at (x, y, phi) within limits, the branch nearest `prev` (the kinematics'
 * one rule), into `out`. Returns false when there is none.
 */
function ikNear(
  ik: ArmSolver,
  x: number,
  y: number,
  phi: number,
  prev: readonly number[],
  out: number[],
): boolean {
  return ik.solveInto({ x, y, phi }, out, { current: prev as JointVector }) !== null;
}

const f2 = (v: number) => (+v.toFixed(2)).toString();

function whyNot(arm: ArmModel, x: number, y: number, phi: number): string {
  return `the pen at (${f2(x)}, ${f2(y)}) cm, phi ${f2(toDeg(phi))} deg: ${inverse(arm, { x, y, phi }).reason ?? 'no solution near the previous one'}`;
}

/**
 * Cruise speed V (cm/s) and acceleration A (cm/s^2) along a section so every joint stays within
 * its limits. Along the path q = q(s), so qd = q'(s) v and qdd = q''(s) v^2 + q'(s) a; with
 * v <= V and |a| <= A it suffices that
 *
 *     V <= vmax_j / max|q'_j|,   max|q''_j| V^2 <= amax_j / 2,   max|q'_j| A <= amax_j / 2
 *
 * (q', q'' by finite differences of the IK every 0.1 cm). V and A are also capped by the pen's
 * speed and acceleration, and on a blend arc of radius R by sqrt(8 R e) / dt, which keeps the chord
 * between two samples within e = tolerance / 8 of the arc.
 */
function sectionLimits(
  arm: ArmModel,
  sec: Piece[],
  L: number,
  phi: number,
  q0: readonly number[],
  o: Opts,
): { V: number; A: number } | string {
  const n = Math.max(8, Math.ceil(L / 0.1));
  const h = L / n;
  const qs: number[][] = [];
  const prev = [...q0];
  const pt: [number, number] = [0, 0];
  const hint = { i: 0, s0: 0 };
  for (let k = 0; k <= n; k++) {
    pointAt(sec, k * h, pt, hint);
    const q = [0, 0, 0];
    if (!ikNear(o.ik, pt[0], pt[1], phi, prev, q)) return whyNot(arm, pt[0], pt[1], phi);
    qs.push(q);
    prev[0] = q[0]!;
    prev[1] = q[1]!;
    prev[2] = q[2]!;
  }
  const d1 = [0, 0, 0],
    d2 = [0, 0, 0];
  for (let k = 0; k < n; k++) {
    for (let j = 0; j < 3; j++) {
      d1[j] = Math.max(d1[j]!, Math.abs(qs[k + 1]![j]! - qs[k]![j]!) / h);
      if (k > 0)
        d2[j] = Math.max(d2[j]!, Math.abs(qs[k + 1]![j]! - 2 * qs[k]![j]! + qs[k - 1]![j]!) / (h * h));
    }
  }
  let V = o.penSpeed,
    A = o.penAccel;
  for (let j = 0; j < 3; j++) {
    if (d1[j]! > 0) {
      V = Math.min(V, o.vmax[j]! / d1[j]!);
      A = Math.min(A, o.amax[j]! / (2 * d1[j]!));
    }
    if (d2[j]! > 0) V = Math.min(V, Math.sqrt(o.amax[j]! / (2 * d2[j]!)));
  }
  for (const p of sec) if (p.kind === 'arc') V = Math.min(V, Math.sqrt(8 * p.r * (o.tol / 8)) / o.dt);
  return { V, A };
}

// ------------------------------------------------------------------------------ the plan

/** Thrown inside planWriting when the setpoints pass the job's duration cap. */
class JobTooLong extends Error {}

/**
 * Plans writing the strokes (cm, in the arm's plane):
 * 1. checks them against the job's caps (strokes, points, ink, the shortest possible duration)
 *    in time linear in the points and before anything is sampled (limits.ts);
 * 2. simplifies each stroke within a quarter of the pen tolerance (simplify.ts: Ramer-Douglas-
 *    Peucker, Hausdorff distance <= toleranceCm / 4), and plans the simplified stroke within the
 *    remaining three quarters, so the modelled pen stays within toleranceCm of the stroke as
 *    given (the triangle inequality); strokes that lose no vertex keep the whole tolerance;
 * 3. checks reach and limits along the strokes (nothing is planned when any point is out, and the
 *    failure says which strokes and why);
 * 4. builds the setpoints: lift, then for each stroke travel, dwell, drop, draw, lift; then the
 *    return; refused as soon as they pass WRITING_MAX_DURATION_S.
 * @throws InputError on bad options or strokes that are not finite points.
 */
export function planWriting(
  arm: ArmModel,
  strokes: readonly Stroke[],
  opts: ToolPathOptions = {},
): WritingPlan | WritingFailure {
  ensureArm(arm);
  checkStrokes(strokes);
  const o = options(arm, opts);
  const clean: Stroke[] = strokes.map((st) => ({ ...st, points: dedupe(st.points) }));
  if (clean.length === 0) return { ok: false, message: 'there is nothing to write: no strokes' };
  const bounds = checkDrawing(clean, { settle: o.settle, dwell: o.dwell, penSpeed: o.penSpeed });
  if (!bounds.ok) return { ok: false, message: bounds.message };
  const simplifyTol = o.tol / 4;
  const drawn: Stroke[] = clean.map((st) => ({ ...st, points: simplifyPolyline(st.points, simplifyTol) }));
  // Reach (nothing is planned when a point is out): phi searched on points every 0.5 cm, checked every 0.1 cm.
  const reach = checkReach(arm, drawn, { phi: o.phi });
  const phi = reach.phi;
  if (!reach.ok) return { ok: false, message: reach.message!, reach };

  const sp: Setpoint[] = [];
  const segments: PlanSegment[] = [];
  const maxSetpoints = Math.floor(WRITING_MAX_DURATION_S / o.dt + 1e-9) + 1;
  const push = (q: readonly number[], pen: PenState) => {
    if (sp.length >= maxSetpoints) throw new JobTooLong();
    sp.push({ q: [q[0]!, q[1]!, q[2]!], pen });
  };
  const hold = (
    q: readonly number[],
    pen: PenState,
    seconds: number,
    kind: SegmentKind,
    stroke: number | null,
  ) => {
    const n = Math.max(1, Math.ceil(seconds / o.dt - 1e-9));
    const first = sp.length;
    for (let i = 0; i < n; i++) push(q, pen);
    segments.push({ kind, stroke, first, last: sp.length - 1 });
  };
  const travel = (from: readonly number[], to: readonly number[], stroke: number | null) => {
    const tr = scaledJtraj(from, to, {
      maxSpeed: o.vmax,
      maxAccel: o.amax,
      maxJerk: o.jmax,
      profile: o.profile,
      dt: o.dt,
    });
    const first = sp.length;
    for (let k = 1; k < tr.q.length; k++) push(tr.q[k]!, 'up');
    segments.push({ kind: 'travel', stroke, first, last: sp.length - 1 });
  };

  let drawS = 0,
    travelS = 0,
    maxDev = 0;
  try {
    push(o.start, 'up');
    hold(o.start, 'up', o.settle, 'lift', null);
    let q: number[] = [...o.start];

    for (let si = 0; si < drawn.length; si++) {
      const pts = drawn[si]!.points;
      // A simplified stroke is planned within what simplification left of the tolerance.
      const slack = pts.length < clean[si]!.points.length ? simplifyTol : 0;
      const q0 = [0, 0, 0];
      if (!ikNear(o.ik, pts[0]![0], pts[0]![1], phi, q, q0)) {
        return {
          ok: false,
          message: `stroke ${si} cannot start: ${whyNot(arm, pts[0]![0], pts[0]![1], phi)}`,
        };
      }
      const t0 = sp.length;
      travel(q, q0, si);
      travelS += (sp.length - t0) * o.dt;
      if (o.dwell > 0) hold(q0, 'up', o.dwell, 'dwell', si);
      hold(q0, 'down', o.settle, 'drop', si);
      q = q0;
      const first = sp.length;
      for (const sec of pts.length > 1 ? strokeSections(pts, o) : []) {
        // The deviation is measured against the vertices the run spans (never nearer than the whole stroke).
        const ideal = pts.slice(sec.from, sec.to + 1);
        const r = drawSection(arm, sec.pieces, phi, q, o, o.tol - slack, ideal);
        if (typeof r === 'string')
          return { ok: false, message: `stroke ${si}${strokeName(clean[si]!)}: ${r}` };
        for (let k = 1; k < r.q.length; k++) push(r.q[k]!, 'down');
        q = r.q[r.q.length - 1]!;
        maxDev = Math.max(maxDev, r.dev + slack);
      }
      if (sp.length > first) {
        segments.push({ kind: 'draw', stroke: si, first, last: sp.length - 1 });
        drawS += (sp.length - first) * o.dt;
      }
      hold(q, 'up', o.settle, 'lift', si);
      opts.onProgress?.(si + 1, clean.length);
    }
    if (o.ret) {
      const t0 = sp.length;
      travel(q, o.start, null);
      travelS += (sp.length - t0) * o.dt;
    }
  } catch (e) {
    if (!(e instanceof JobTooLong)) throw e;
    return {
      ok: false,
      message: `the job would take more than ${WRITING_MAX_DURATION_S} s (30 minutes) at the speeds the joints allow; write less at a time`,
    };
  }
  // The setpoints as the firmware will follow them, checked against the servos before anything is
  // returned as a plan (speed between setpoints, change of speed at each, ranges, from and to rest).
  const fit = checkSetpoints(
    { limits: arm.limits, maxSpeed: o.vmax, maxAccel: o.amax },
    sp.map((p) => p.q),
    o.dt,
  );
  if (!fit.ok) return { ok: false, message: `the servos cannot follow this writing plan: ${fit.message}` };
  return {
    ok: true,
    plan: { periodS: o.dt, setpoints: sp },
    segments,
    phi,
    marginRad: reach.marginRad,
    durationS: (sp.length - 1) * o.dt,
    drawS,
    travelS,
    strokes: clean,
    inkCm: bounds.inkCm,
    maxDeviationCm: maxDev,
  };
}

function strokeName(st: Stroke): string {
  return st.char ? ` (character '${st.char.text}' at position ${st.char.index + 1})` : '';
}

/**
 * One run between stops, rest to rest: s(t) by the library's LSPB time scaling with the limits of
 * {@link sectionLimits}, IK at every sample; then the deviation check against the ideal polyline
 * at the samples and at the midpoints of joint-linear interpolation, slowing down when it fails.
 */
function drawSection(
  arm: ArmModel,
  sec: Piece[],
  phi: number,
  q0: readonly number[],
  o: Opts,
  tol: number,
  ideal: readonly Point[],
): { q: number[][]; dev: number } | string {
  let L = 0;
  for (const p of sec) L += p.len;
  const lim = sectionLimits(arm, sec, L, phi, q0, o);
  if (typeof lim === 'string') return lim;
  const A = lim.A;
  let V = lim.V;
  const [a1, a2, a3] = arm.links;
  for (let attempt = 0; attempt < 10; attempt++) {
    // Rest to rest at cruise V and acceleration A (and jerk A / 0.1 s): the profile's shortest.
    const run = { maxSpeed: [V], maxAccel: [A], maxJerk: [A / 0.1], profile: o.profile };
    const T = minDuration([0], [L], run);
    if (!(T <= MAX_DURATION_S))
      return `a run of ${f2(L)} cm would take ${Math.ceil(T)} s at the ${f2(V)} cm/s the joints allow there; at most ${MAX_DURATION_S} s per run`;
    const tr = scaledJtraj([0], [L], { ...run, dt: o.dt });
    const out: number[][] = [];
    const prev = [...q0];
    const pt: [number, number] = [0, 0];
    const hint = { i: 0, s0: 0 };
    let dev = 0;
    for (let k = 0; k < tr.q.length; k++) {
      const u = Math.min(L, Math.max(0, tr.q[k]![0]!));
      pointAt(sec, u, pt, hint);
      const q = [0, 0, 0];
      if (!ikNear(o.ik, pt[0], pt[1], phi, prev, q)) return whyNot(arm, pt[0], pt[1], phi);
      out.push(q);
      // Forward kinematics of the sample and of the midpoint the firmware interpolates to.
      for (const w of k === 0 ? [1] : [0.5, 1]) {
        const t1 = prev[0]! + w * (q[0]! - prev[0]!);
        const t12 = t1 + prev[1]! + w * (q[1]! - prev[1]!);
        const t123 = t12 + prev[2]! + w * (q[2]! - prev[2]!);
        const x = a1 * Math.cos(t1) + a2 * Math.cos(t12) + a3 * Math.cos(t123);
        const y = a1 * Math.sin(t1) + a2 * Math.sin(t12) + a3 * Math.sin(t123);
        dev = Math.max(dev, distToPolyline(x, y, ideal));
      }
      prev[0] = q[0]!;
      prev[1] = q[1]!;
      prev[2] = q[2]!;
    }
    if (dev <= tol) return { q: out, dev };
    V *= 0.7;
  }
  return `cannot keep the pen within ${+(tol * 10).toFixed(3)} mm of the stroke even at ${f2(V)} cm/s`;
}
