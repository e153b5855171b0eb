/**
 * Reading a program from anything a user, a file, a share link or a script can hand us: the
 * format is checked field by field, in linear time, within fixed bounds, and a bad program is
 * refused with the step number, the field as the page names it, the value and what is allowed
 * ("step 3 (move): x must be a number of cm from -1000 to 1000, got \"12cm\"").
 *
 * The validator only checks the format. Whether the arm can do it (reach, limits, speeds) is
 * checked by checkProgram, which plans every step.
 */
import { describeValue } from '../errors';
import { ELBOW_PREFERENCES } from '../kinematics/elbow';
import { MAX_DURATION_S, MIN_PERIOD_S } from '../trajectory/bounds';
import { PROFILES } from '../trajectory/types';
import {
  PROGRAM_FONTS,
  PROGRAM_VERSION,
  STEP_KINDS,
  type PagePose,
  type Program,
  type Step,
  type StepKind,
} from './types';

/** The largest program file (UTF-16 code units of JSON): a few thousand steps' worth. */
export const MAX_PROGRAM_CHARS = 256_000;
export const MAX_STEPS = 500;
export const MAX_VIA_POINTS = 50;
export const MAX_TEXT_CHARS = 200;
export const MAX_NAME_CHARS = 80;
/** Positions (cm) and angles (°) a step may name; the arm's reach is checked later. */
export const MAX_ABS_CM = 1000;
export const MAX_ABS_DEG = 720;
/** The longest wait, s. */
export const MAX_WAIT_S = MAX_DURATION_S;
/** Letter heights, cm. */
export const MIN_LETTER_CM = 0.2;
export const MAX_LETTER_CM = 20;

export type ProgramParse =
  | { readonly ok: true; readonly program: Program }
  | {
      readonly ok: false;
      readonly message: string;
      /** The step (1-based) the problem is in, when it is in one. */
      readonly step?: number;
      /** The field as the page names it (x, φ, θ2, duration, ...). */
      readonly field?: string;
    };

class ProgramError extends Error {
  constructor(
    message: string,
    readonly field?: string,
  ) {
    super(message);
  }
}

const bad = (field: string, what: string, got: unknown): never => {
  throw new ProgramError(`${field} must be ${what}, got ${describeValue(got)}`, field);
};

function isRecord(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function onlyKeys(o: Record<string, unknown>, allowed: readonly string[], where: string): void {
  for (const k of Object.keys(o))
    if (!allowed.includes(k))
      throw new ProgramError(
        `${where} has an unknown field “${k.slice(0, 40)}”; allowed: ${allowed.join(', ')}`,
        k.slice(0, 40),
      );
}

function num(v: unknown, field: string, lo: number, hi: number, unit: string): number {
  if (typeof v !== 'number' || !Number.isFinite(v) || v < lo || v > hi)
    bad(field, `a number of ${unit} from ${lo} to ${hi}`, v);
  return v as number;
}

function oneOf<T extends string>(v: unknown, field: string, allowed: readonly T[]): T {
  if (typeof v !== 'string' || !(allowed as readonly string[]).includes(v))
    bad(field, `one of ${allowed.join(', ')}`, v);
  return v as T;
}

function text(v: unknown, field: string, max: number, allowEmpty: boolean): string {
  if (typeof v !== 'string') bad(field, 'text', v);
  const s = v as string;
  if (s.length > max)
    throw new ProgramError(`${field} is ${s.length} characters long; at most ${max}`, field);
  if (!allowEmpty && s.trim() === '') throw new ProgramError(`${field} is empty: type something`, field);
  return s;
}

function pose(v: unknown, where = ''): PagePose {
  if (!isRecord(v)) bad(where ? `${where} pose` : 'pose', 'an object { x, y, phi } in cm and degrees', v);
  const o = v as Record<string, unknown>;
  onlyKeys(o, ['x', 'y', 'phi'], where ? `${where} pose` : 'the pose');
  const p = where ? `${where} ` : '';
  return {
    x: num(o.x, `${p}x`, -MAX_ABS_CM, MAX_ABS_CM, 'cm'),
    y: num(o.y, `${p}y`, -MAX_ABS_CM, MAX_ABS_CM, 'cm'),
    phi: num(o.phi, `${p}φ`, -MAX_ABS_DEG, MAX_ABS_DEG, '°'),
  };
}

const TIMING_KEYS = ['profile', 'duration'] as const;

function timing(o: Record<string, unknown>): {
  profile?: (typeof PROFILES)[number];
  duration?: number | 'auto';
} {
  const out: { profile?: (typeof PROFILES)[number]; duration?: number | 'auto' } = {};
  if (o.profile !== undefined) out.profile = oneOf(o.profile, 'profile', PROFILES);
  if (o.duration !== undefined)
    out.duration =
      o.duration === 'auto'
        ? 'auto'
        : num(o.duration, 'duration', MIN_PERIOD_S, MAX_DURATION_S, 's (or "auto")');
  return out;
}

function elbow(o: Record<string, unknown>) {
  return o.elbow === undefined ? {} : { elbow: oneOf(o.elbow, 'elbow', ELBOW_PREFERENCES) };
}

const STEP_KEYS: Record<StepKind, readonly string[]> = {
  move: ['kind', 'pose', 'elbow', ...TIMING_KEYS],
  line: ['kind', 'pose', 'elbow', ...TIMING_KEYS],
  joints: ['kind', 'q', ...TIMING_KEYS],
  via: ['kind', 'points', 'space', 'elbow', ...TIMING_KEYS],
  pen: ['kind', 'pen'],
  wait: ['kind', 'seconds'],
  write: ['kind', 'text', 'x', 'y', 'height', 'font'],
  home: ['kind', ...TIMING_KEYS],
};

/** One step, checked. @throws ProgramError naming the field. */
function step(v: unknown): Step {
  if (!isRecord(v)) bad('the step', `an object with a kind (${STEP_KINDS.join(', ')})`, v);
  const o = v as Record<string, unknown>;
  const kind = oneOf(o.kind, 'kind', STEP_KINDS);
  onlyKeys(o, STEP_KEYS[kind], `a ${kind} step`);
  switch (kind) {
    case 'move':
    case 'line':
      return { kind, pose: pose(o.pose), ...elbow(o), ...timing(o) };
    case 'joints': {
      if (!Array.isArray(o.q) || o.q.length !== 3)
        bad('q', 'three joint angles [θ1, θ2, θ3] in degrees', o.q);
      const q = o.q as unknown[];
      const qs = q.map((a, j) => num(a, `θ${j + 1}`, -MAX_ABS_DEG, MAX_ABS_DEG, '°'));
      return { kind, q: [qs[0]!, qs[1]!, qs[2]!], ...timing(o) };
    }
    case 'via': {
      if (!Array.isArray(o.points) || o.points.length === 0 || o.points.length > MAX_VIA_POINTS)
        bad(
          'points',
          `a list of 1 to ${MAX_VIA_POINTS} poses`,
          Array.isArray(o.points) ? `${o.points.length} points` : o.points,
        );
      const points = (o.points as unknown[]).map((p, i) => pose(p, `point ${i + 1}`));
      return {
        kind,
        points,
        ...(o.space !== undefined ? { space: oneOf(o.space, 'space', ['joint', 'cartesian'] as const) } : {}),
        ...elbow(o),
        ...timing(o),
      };
    }
    case 'pen':
      return { kind, pen: oneOf(o.pen, 'pen', ['up', 'down'] as const) };
    case 'wait':
      return { kind, seconds: num(o.seconds, 'seconds', 0, MAX_WAIT_S, 's') };
    case 'write':
      return {
        kind,
        text: text(o.text, 'text', MAX_TEXT_CHARS, false),
        ...(o.x !== undefined ? { x: num(o.x, 'x', -MAX_ABS_CM, MAX_ABS_CM, 'cm') } : {}),
        ...(o.y !== undefined ? { y: num(o.y, 'y', -MAX_ABS_CM, MAX_ABS_CM, 'cm') } : {}),
        ...(o.height !== undefined
          ? { height: num(o.height, 'letter height', MIN_LETTER_CM, MAX_LETTER_CM, 'cm') }
          : {}),
        ...(o.font !== undefined ? { font: oneOf(o.font, 'font', PROGRAM_FONTS) } : {}),
      };
    case 'home':
      return { kind, ...timing(o) };
  }
}

export type StepParse =
  | { readonly ok: true; readonly step: Step }
  | { readonly ok: false; readonly message: string; readonly field?: string };

/**
 * One step from parsed JSON (as a script hands it to `window.arm3r`), checked as a program's step
 * is. Never throws: the message names the field ("x must be a number of cm from -1000 to 1000").
 */
export function parseStep(input: unknown): StepParse {
  try {
    return { ok: true, step: step(input) };
  } catch (e) {
    return failure(e);
  }
}

/**
 * A program from parsed JSON (an object) or JSON text. Never throws: a bad program comes back with
 * the message, and the step and field where it is.
 */
export function parseProgram(input: unknown): ProgramParse {
  let v = input;
  if (typeof input === 'string') {
    if (input.length > MAX_PROGRAM_CHARS)
      return {
        ok: false,
        message: `the program is ${input.length} characters long; at most ${MAX_PROGRAM_CHARS} (about ${MAX_STEPS} steps)`,
      };
    try {
      v = JSON.parse(input);
    } catch {
      return { ok: false, message: 'this is not a program: it is not JSON' };
    }
  }
  if (!isRecord(v) || v.arm3r !== 'program')
    return { ok: false, message: 'this is not an Arm3R program: it has no "arm3r": "program" field' };
  if (v.version !== PROGRAM_VERSION) {
    const newer = typeof v.version === 'number' && v.version > PROGRAM_VERSION;
    return {
      ok: false,
      field: 'version',
      message: newer
        ? `this program is version ${v.version}, saved by a newer Arm3R; this page reads version ${PROGRAM_VERSION}`
        : `version must be ${PROGRAM_VERSION}, got ${describeValue(v.version)}`,
    };
  }
  let name = '';
  try {
    onlyKeys(v, ['arm3r', 'version', 'name', 'steps'], 'the program');
    if (v.name !== undefined) name = text(v.name, 'name', MAX_NAME_CHARS, true);
    if (!Array.isArray(v.steps)) bad('steps', 'a list of steps', v.steps);
  } catch (e) {
    return failure(e);
  }
  const list = v.steps as unknown[];
  if (list.length > MAX_STEPS)
    return {
      ok: false,
      field: 'steps',
      message: `the program has ${list.length} steps; at most ${MAX_STEPS}`,
    };
  const steps: Step[] = [];
  for (let i = 0; i < list.length; i++) {
    try {
      steps.push(step(list[i]));
    } catch (e) {
      const f = failure(e);
      const item = list[i];
      const kind = isRecord(item) && typeof item.kind === 'string' ? ` (${item.kind.slice(0, 20)})` : '';
      return { ...f, step: i + 1, message: `step ${i + 1}${kind}: ${f.message}` };
    }
  }
  return {
    ok: true,
    program: {
      arm3r: 'program',
      version: PROGRAM_VERSION,
      name,
      steps,
    },
  };
}

function failure(e: unknown): { ok: false; message: string; field?: string } {
  if (e instanceof ProgramError)
    return { ok: false, message: e.message, ...(e.field ? { field: e.field } : {}) };
  return { ok: false, message: e instanceof Error ? e.message : String(e) };
}

/** A new, empty program. */
export function emptyProgram(name = ''): Program {
  return { arm3r: 'program', version: PROGRAM_VERSION, name, steps: [] };
}

/** The program as the JSON a file holds (two-space indent, steps one per line group). */
export function programToJson(p: Program): string {
  return JSON.stringify(p, null, 2) + '\n';
}
