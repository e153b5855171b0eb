/**
 * Reading a program from anything a user, a file, a share link or a script can hand us: the
 * format is checked field by field, in linear time, within fixed bounds, and a bad program is
 * refused with the step number, the field as the page names it, the value and what is allowed
 * ("step 3 (move): x must be a number of cm from -1000 to 1000, got \"12cm\"").
 *
 * The validator only checks the format, and what the format alone tells of the program's length:
 * its waits and stated durations may add up to at most MAX_PROGRAM_S. Whether the arm can do it
 * (reach, limits, speeds) and how long it really takes is checked by checkProgram, which plans
 * every step (and bounds the planned total the same way).
 *
 * Reading never throws and never recurses into the input: values are described for messages by
 * src/quote.ts (short, harmless text only: "got a list of 1", never the list), and an input whose
 * fields cannot be read (a getter that throws, a Proxy) is refused as not being plain data.
 */
import { ELBOW_PREFERENCES } from '../kinematics/elbow';
import { describe, isQuotable } from '../quote';
import { MAX_DURATION_S, MIN_PERIOD_S } from '../trajectory/bounds';
import { PROFILES } from '../trajectory/profiles';
import { WRITING_MAX_TEXT_CHARS } from '../writing/limits';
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
/** A write step's text: the writing library's one cap. */
export const MAX_TEXT_CHARS = WRITING_MAX_TEXT_CHARS;
export const MAX_NAME_CHARS = 80;
/** Positions (cm) and angles (°) a step may name; the arm's reach is checked later. */
export const MAX_ABS_CM = 1000;
export const MAX_ABS_DEG = 720;
/** The longest wait, s. */
export const MAX_WAIT_S = MAX_DURATION_S;
/**
 * The longest a whole program may last, s: one hour. A lesson is under an hour, and an hour is
 * what a class watches; a program that stated (or, planned, needs) more is refused before anything
 * moves, rather than starting a run of 41 hours.
 */
export const MAX_PROGRAM_S = 3600;
/**
 * The most setpoints a whole program may stream (moves at the page's 20 ms, waits at 100 ms): an
 * hour at 20 ms is 180,000, and each of the 500 steps adds its sample at t = 0. Planning costs in
 * proportion to the samples, so this bounds the check's time too; at the firmware's fastest
 * period (5 ms) it allows about 1000 s.
 */
export const MAX_PROGRAM_SAMPLES = 200_000;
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
  /** The step's kind, once it was read and is one of ours (for "step 3 (move): ..."). */
  kind?: StepKind;
  constructor(
    message: string,
    readonly field?: string,
  ) {
    super(message);
  }
}

const bad = (field: string, what: string, got: unknown): never => {
  throw new ProgramError(`${field} must be ${what}, got ${describe(got)}`, field);
};

/** Why an input that is not plain data was refused (its fields throw when read: getters, Proxies). */
const UNREADABLE =
  'a field of it cannot be read (a getter or a Proxy that throws); a program is plain data, as a JSON file holds it';

function isRecord(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function onlyKeys(o: Record<string, unknown>, allowed: readonly string[], where: string): void {
  for (const k of Object.keys(o))
    if (!allowed.includes(k))
      throw new ProgramError(
        `${where} has an unknown field ${describe(k)}; allowed: ${allowed.join(', ')}`,
        isQuotable(k) ? k : undefined,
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
  try {
    return stepOf(kind, o);
  } catch (e) {
    if (e instanceof ProgramError) e.kind = kind;
    throw e;
  }
}

/**
 * The fields of a step of this kind. Each field is read once (a getter could answer differently
 * the second time) and a list's items by index within the bound just checked.
 */
function stepOf(kind: StepKind, o: Record<string, unknown>): Step {
  onlyKeys(o, STEP_KEYS[kind], `a ${kind} step`);
  switch (kind) {
    case 'move':
    case 'line':
      return { kind, pose: pose(o.pose), ...elbow(o), ...timing(o) };
    case 'joints': {
      const q = o.q;
      if (!Array.isArray(q) || q.length !== 3) bad('q', 'three joint angles [θ1, θ2, θ3] in degrees', q);
      const a = q as unknown[];
      const angle = (j: number) => num(a[j], `θ${j + 1}`, -MAX_ABS_DEG, MAX_ABS_DEG, '°');
      return { kind, q: [angle(0), angle(1), angle(2)], ...timing(o) };
    }
    case 'via': {
      const list = o.points;
      const n: unknown = Array.isArray(list) ? list.length : undefined;
      if (typeof n !== 'number' || n < 1 || n > MAX_VIA_POINTS)
        bad('points', `a list of 1 to ${MAX_VIA_POINTS} poses`, list);
      const points: PagePose[] = [];
      for (let i = 0; i < (n as number); i++) points.push(pose((list as unknown[])[i], `point ${i + 1}`));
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
    return failure(e).result;
  }
}

/**
 * A program from parsed JSON (an object) or JSON text. Never throws: a bad program comes back with
 * the message, and the step and field where it is.
 */
export function parseProgram(input: unknown): ProgramParse {
  try {
    return readProgram(input);
  } catch {
    // Only a hostile object gets here (readProgram's own refusals are returned, not thrown).
    return { ok: false, message: `this is not a program: ${UNREADABLE}` };
  }
}

function readProgram(input: unknown): ProgramParse {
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
  const version = v.version;
  if (version !== PROGRAM_VERSION) {
    const newer = typeof version === 'number' && version > PROGRAM_VERSION;
    return {
      ok: false,
      field: 'version',
      message: newer
        ? `this program is version ${describe(version)}, saved by a newer Arm3R; this page reads version ${PROGRAM_VERSION}`
        : `version must be ${PROGRAM_VERSION}, got ${describe(version)}`,
    };
  }
  let name = '';
  let list: unknown[];
  try {
    onlyKeys(v, ['arm3r', 'version', 'name', 'steps'], 'the program');
    const n = v.name;
    if (n !== undefined) name = text(n, 'name', MAX_NAME_CHARS, true);
    const s = v.steps;
    if (!Array.isArray(s)) bad('steps', 'a list of steps', s);
    list = s as unknown[];
  } catch (e) {
    return failure(e).result;
  }
  const count: unknown = list.length;
  if (typeof count !== 'number' || count > MAX_STEPS)
    return {
      ok: false,
      field: 'steps',
      message: `the program has ${describe(count)} steps; at most ${MAX_STEPS}`,
    };
  const steps: Step[] = [];
  let statedS = 0;
  for (let i = 0; i < count; i++) {
    let s: Step;
    try {
      s = step(list[i]);
    } catch (e) {
      const f = failure(e);
      // The kind is named only when it is one of ours: a refusal never quotes what it refuses.
      const k = f.kind ?? '';
      return { ...f.result, step: i + 1, message: `step ${i + 1}${k ? ` (${k})` : ''}: ${f.result.message}` };
    }
    steps.push(s);
    // What the file states of the program's length: a guard before any planning, so 500 waits of
    // 300 s are refused as they are read. Moves without a duration and writing add more once
    // planned (checkProgram bounds that total too).
    statedS +=
      s.kind === 'wait' ? s.seconds : 'duration' in s && typeof s.duration === 'number' ? s.duration : 0;
    if (statedS > MAX_PROGRAM_S)
      return {
        ok: false,
        step: i + 1,
        field: 'steps',
        message: `step ${i + 1} (${s.kind}): the program's waits and durations add up to ${Math.round(statedS)} s by this step; ${programTooLong}`,
      };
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

/** What a program's length may be, for the refusals of the validator and the checker. */
export const programTooLong = `a whole program lasts at most ${MAX_PROGRAM_S} s (one hour: a lesson is under an hour); split it into shorter programs or shorten its waits and moves`;

/**
 * A refusal from what step() threw. A ProgramError is ours; anything else came from reading a
 * hostile object (a getter, a Proxy trap), whose message is never shown.
 */
function failure(e: unknown): {
  readonly result: { ok: false; message: string; field?: string };
  readonly kind?: StepKind;
} {
  if (e instanceof ProgramError)
    return {
      result: { ok: false, message: e.message, ...(e.field ? { field: e.field } : {}) },
      ...(e.kind ? { kind: e.kind } : {}),
    };
  return { result: { ok: false, message: UNREADABLE } };
}

/** A new, empty program. */
export function emptyProgram(name = ''): Program {
  return { arm3r: 'program', version: PROGRAM_VERSION, name, steps: [] };
}

/** The program as the JSON a file holds (two-space indent, steps one per line group). */
export function programToJson(p: Program): string {
  return JSON.stringify(p, null, 2) + '\n';
}
