/**
 * The settings the page keeps: the arm (a preset or a custom model) and the planned move.
 *
 * Two forms:
 * - {@link Settings}: what the page holds, in the library's units (cm, radians, seconds), the arm
 *   as a validated {@link ArmModel}.
 * - {@link SettingsDocument}: what is written to localStorage and to an exported JSON file, in the
 *   UI's units with the unit in every field name (cm, degrees, seconds), so a student can read
 *   and edit it:
 *
 * ```json
 * {
 *   "format": "arm3r-settings", "version": 1,
 *   "arm": { "preset": "paper" },
 *   "move": {
 *     "startDeg": [0, 0, 0],
 *     "target": { "xCm": 12, "yCm": 10, "phiDeg": 90 },
 *     "elbow": "nearest", "profile": "quintic", "space": "joint", "durationS": 3,
 *     "lspbV": null, "qd0DegPerS": null, "qdfDegPerS": null,
 *     "qdd0DegPerS2": null, "qddfDegPerS2": null, "vias": [], "throughVias": false
 *   }
 * }
 * ```
 * The Writing panel's font is kept too: `"writing": { "font": "hershey" }` (or "arm3r", ours);
 * settings without it leave the panel's font as it is.
 * A custom arm is written in full instead of `{ "preset": ... }`:
 * `{ "name", "linksCm": [3], "limitsDeg": [[min, max] x 3], "maxSpeedDegPerS": [3],
 * "maxAccelDegPerS2": [3], "homeDeg": [3] }`. An LSPB cruise speed is written with its unit, which
 * follows the space: `"lspbV": { "value": 30, "unit": "deg/s" }` (joint space: the joint that
 * travels farthest) or `{ "value": 5, "unit": "cm/s" }` (Cartesian: along the line).
 *
 * {@link readSettingsDocument} checks a parsed document field by field (unknown fields and
 * prototype-polluting keys refused, every number finite and within a stated range, names without
 * markup) and returns every problem with the field's path and what is allowed.
 */
import { PRESET_IDS, armJerk, validateArm, deg, toDeg } from '../arm';
import { ELBOW_PREFERENCES, type ElbowPreference } from '../kinematics/elbow';
import { PROFILES } from '../trajectory/profiles';
import type { Profile } from '../trajectory/types';
import type { ArmModel, JointVector, Pose, PresetId } from '../arm';
import { MAX_DURATION_S } from '../trajectory/bounds';
import { DEFAULT_MOVE, PAGE_PERIOD_S, SPACES, isRest, type MoveRequest, type Space } from '../app/move';
import { parseProgram } from '../program/validate';
import { PROGRAM_FONTS, type Program } from '../program/types';
import type { FontId } from '../writing/font';
import {
  Problems,
  checkChoice,
  checkName,
  checkNumber,
  allowedText,
  checkNumbers,
  describe,
  isRecord,
  ownFields,
  type NumberRule,
} from './check';

export const SETTINGS_FORMAT = 'arm3r-settings';
export const SETTINGS_VERSION = 1;

export { SPACES, type Space } from '../app/move';

/** Most via points a move may carry. */
export const MAX_VIAS = 32;

/**
 * A move as the settings keep it: where it goes (start, target, elbow, via points) and the
 * {@link MoveRequest} that times and shapes it, the same record the page plans with. The document
 * form carries no period: the page streams at {@link PAGE_PERIOD_S}, which a read move gets.
 */
export interface SavedMove extends MoveRequest {
  /** Joint angles (rad) the move starts from; null: wherever the arm is when it is planned. */
  readonly start: JointVector | null;
  /** The goal pose of the pen (cm, cm, rad). */
  readonly target: Pose;
  /** Which IK branch to aim for. */
  readonly elbow: ElbowPreference;
  /** Via points between start and target, in order. */
  readonly vias: readonly Pose[];
  /** The planned move runs through the via points (the last one is the goal), not to the target. */
  readonly throughVias: boolean;
}

export interface Settings {
  /** Which preset the arm is, or null for a custom arm. */
  readonly preset: PresetId | null;
  /** The arm model (the preset's own object when preset is set). */
  readonly arm: ArmModel;
  /** The planned move, or null when none is planned. */
  readonly move: SavedMove | null;
  /**
   * The Program panel's program (src/program, validated), or null/absent: none. Settings written
   * before programs existed have none, and read as they did.
   */
  readonly program?: Program | null;
  /** The Writing panel's choices, or null/absent: none given (older settings). */
  readonly writing?: WritingSettings | null;
}

/** What the Writing panel keeps with the settings. */
export interface WritingSettings {
  /** The font: ours ('arm3r', the default) or Hershey Simplex ('hershey'). */
  readonly font: FontId;
}

/** The Writing panel's font when the settings name none. */
export const DEFAULT_WRITING_FONT: FontId = 'arm3r';

/** The settings of a fresh page: the paper's arm, nothing planned. */
export const DEFAULT_SETTINGS: Settings = Object.freeze({
  preset: 'paper',
  arm: PRESET_IDS.paper,
  move: null,
});

/**
 * A move with the page's defaults ({@link DEFAULT_MOVE}) for everything but the target, as a
 * document or link that names only the target reads: its duration is 'auto' (as fast as the
 * servos allow), the document format's rule for a move that names no duration.
 */
export function defaultMove(target: Pose, start: JointVector | null = null): SavedMove {
  return { ...DEFAULT_MOVE, duration: 'auto', start, target, elbow: 'nearest', vias: [], throughVias: false };
}

export const PRESET_ID_LIST = Object.keys(PRESET_IDS) as PresetId[];

/** The preset id whose model is this very object (or deep-equal to it), else null. */
export function presetIdOf(arm: ArmModel): PresetId | null {
  for (const id of PRESET_ID_LIST) {
    const p = PRESET_IDS[id];
    if (p === arm || sameArm(p, arm)) return id;
  }
  return null;
}

function sameArm(a: ArmModel, b: ArmModel): boolean {
  const eq = (x: readonly number[], y: readonly number[]) =>
    x.length === y.length && x.every((v, i) => v === y[i]);
  return (
    a.name === b.name &&
    eq(a.links, b.links) &&
    a.limits.every((r, i) => eq(r, b.limits[i]!)) &&
    eq(a.maxSpeed, b.maxSpeed) &&
    eq(a.maxAccel, b.maxAccel) &&
    eq(armJerk(a), armJerk(b)) &&
    eq(a.home, b.home)
  );
}

// ---------------------------------------------------------------------------------------------
// Ranges (UI units). Generous enough for any classroom arm, small enough to refuse nonsense.

/**
 * The page streams at PAGE_PERIOD_S (20 ms, src/app/move.ts): a move lasts at least one period and
 * at most the trajectory library's MAX_DURATION_S (300 s, 5 minutes).
 */
export { PAGE_PERIOD_S };

export const RULES = {
  linkCm: { min: 0, minExclusive: true, max: 200, unit: 'cm', what: 'a link length' },
  limitDeg: { min: -360, max: 360, unit: 'deg', what: 'a joint limit' },
  jointDeg: { min: -360, max: 360, unit: 'deg', what: 'a joint angle' },
  speedDegPerS: { min: 0, minExclusive: true, max: 3600, unit: 'deg/s', what: 'a joint speed' },
  accelDegPerS2: { min: 0, minExclusive: true, max: 36000, unit: 'deg/s^2', what: 'a joint acceleration' },
  jerkDegPerS3: { min: 0, minExclusive: true, max: 3600000, unit: 'deg/s^3', what: 'a joint jerk' },
  boundaryVelDegPerS: { min: -3600, max: 3600, unit: 'deg/s', what: 'a boundary velocity' },
  boundaryAccDegPerS2: { min: -36000, max: 36000, unit: 'deg/s^2', what: 'a boundary acceleration' },
  positionCm: { min: -1000, max: 1000, unit: 'cm', what: 'a position' },
  phiDeg: { min: -360, max: 360, unit: 'deg', what: 'an orientation' },
  durationS: { min: PAGE_PERIOD_S, max: MAX_DURATION_S, unit: 's', what: 'a duration' },
  lspbVDegPerS: { min: 0, minExclusive: true, max: 3600, unit: 'deg/s', what: 'an LSPB cruise speed' },
  lspbVCmPerS: { min: 0, minExclusive: true, max: 1000, unit: 'cm/s', what: 'an LSPB cruise speed' },
} as const satisfies Record<string, NumberRule>;

// ---------------------------------------------------------------------------------------------
// Document form (JSON)

export interface PoseDocument {
  xCm: number;
  yCm: number;
  phiDeg: number;
}

export type ArmDocument =
  | { preset: PresetId }
  | {
      name: string;
      linksCm: number[];
      limitsDeg: number[][];
      maxSpeedDegPerS: number[];
      maxAccelDegPerS2: number[];
      /** Optional (documents saved before the jerk limit existed): the MG995 default then. */
      maxJerkDegPerS3?: number[];
      homeDeg: number[];
    };

export interface MoveDocument {
  startDeg: number[] | null;
  target: PoseDocument;
  elbow: ElbowPreference;
  profile: Profile;
  space: Space;
  durationS: number | 'auto';
  lspbV: { value: number; unit: 'deg/s' | 'cm/s' } | null;
  qd0DegPerS: number[] | null;
  qdfDegPerS: number[] | null;
  qdd0DegPerS2: number[] | null;
  qddfDegPerS2: number[] | null;
  vias: PoseDocument[];
  throughVias: boolean;
}

export interface SettingsDocument {
  format: typeof SETTINGS_FORMAT;
  version: typeof SETTINGS_VERSION;
  arm: ArmDocument;
  move: MoveDocument | null;
  /** The program, in the program file's own versioned schema (src/program/types.ts); absent: none. */
  program?: Program;
  /** The Writing panel's font; absent: as it is (settings written before it was kept). */
  writing?: { font: FontId };
}

/**
 * Radians to degrees for writing: 12 significant digits, so 60 deg read back through radians is
 * written 60, not 59.99999999999999 (1e-12 relative is far below any servo's resolution).
 */
export function degOut(rad: number): number {
  const d = Number(toDeg(rad).toPrecision(12));
  return d === 0 ? 0 : d;
}
const vecDeg = (v: readonly number[]) => v.map(degOut);
const vecRad = (v: readonly number[]) => v.map(deg) as unknown as JointVector;
const poseDoc = (p: Pose): PoseDocument => ({ xCm: p.x, yCm: p.y, phiDeg: degOut(p.phi) });

/** Settings to the JSON document form (cm, degrees, seconds). */
export function toDocument(s: Settings): SettingsDocument {
  const arm: ArmDocument =
    s.preset !== null
      ? { preset: s.preset }
      : {
          name: s.arm.name,
          linksCm: [...s.arm.links],
          limitsDeg: s.arm.limits.map((r) => vecDeg(r)),
          maxSpeedDegPerS: vecDeg(s.arm.maxSpeed),
          maxAccelDegPerS2: vecDeg(s.arm.maxAccel),
          ...(s.arm.maxJerk ? { maxJerkDegPerS3: vecDeg(s.arm.maxJerk) } : {}),
          homeDeg: vecDeg(s.arm.home),
        };
  const m = s.move;
  const move: MoveDocument | null =
    m === null
      ? null
      : {
          startDeg: m.start ? vecDeg(m.start) : null,
          target: poseDoc(m.target),
          elbow: m.elbow,
          profile: m.profile,
          space: m.space,
          durationS: m.duration,
          lspbV:
            m.lspbV === null
              ? null
              : m.space === 'joint'
                ? { value: degOut(m.lspbV), unit: 'deg/s' }
                : { value: m.lspbV, unit: 'cm/s' },
          qd0DegPerS: isRest(m.qd0) ? null : vecDeg(m.qd0),
          qdfDegPerS: isRest(m.qdf) ? null : vecDeg(m.qdf),
          qdd0DegPerS2: isRest(m.qdd0) ? null : vecDeg(m.qdd0),
          qddfDegPerS2: isRest(m.qddf) ? null : vecDeg(m.qddf),
          vias: m.vias.map(poseDoc),
          throughVias: m.throughVias,
        };
  const doc: SettingsDocument = { format: SETTINGS_FORMAT, version: SETTINGS_VERSION, arm, move };
  // An empty program is left out, so settings without one read and compare as before programs.
  if (s.program && s.program.steps.length > 0) doc.program = s.program;
  // The font whenever the settings carry it (the page's always do), the default too: a file
  // exported with ours sets it back to ours. Settings without it (older ones) read as before.
  if (s.writing) doc.writing = { font: s.writing.font };
  return doc;
}

export type SettingsResult = { ok: true; settings: Settings } | { ok: false; errors: string[] };

/**
 * Checks a parsed (untrusted) document and converts it to {@link Settings}. Never throws; on any
 * problem returns every problem found (up to a dozen), each naming the field and what is allowed.
 */
export function readSettingsDocument(doc: unknown): SettingsResult {
  const problems = new Problems();
  if (!isRecord(doc)) {
    return { ok: false, errors: [`settings must be a JSON object; got ${describe(doc)}`] };
  }
  const get = ownFields(
    doc,
    'settings',
    ['format', 'version', 'arm', 'move', 'program', 'writing'],
    problems,
  );
  if (get('format') !== SETTINGS_FORMAT) {
    problems.add(`settings.format must be "${SETTINGS_FORMAT}"; got ${describe(get('format'))}`);
  }
  const version = get('version');
  if (version !== SETTINGS_VERSION) {
    const newer = typeof version === 'number' && version > SETTINGS_VERSION;
    problems.add(
      newer
        ? `settings.version ${describe(version)} is newer than this page understands (version ${SETTINGS_VERSION})`
        : `settings.version must be ${SETTINGS_VERSION}; got ${describe(version)}`,
    );
  }
  const armPart = readArm(get('arm'), 'settings.arm', problems);
  const moveRaw = get('move');
  const move =
    moveRaw === null || moveRaw === undefined ? null : readMove(moveRaw, 'settings.move', problems);
  const program = readProgram(get('program'), problems);
  const writing = readWriting(get('writing'), problems);
  if (
    !problems.ok ||
    armPart === undefined ||
    move === undefined ||
    program === undefined ||
    writing === undefined
  )
    return { ok: false, errors: problems.list };
  const settings: Settings = {
    preset: armPart.preset,
    arm: armPart.arm,
    move,
    ...(program ? { program } : {}),
    ...(writing ? { writing } : {}),
  };
  return { ok: true, settings };
}

/** settings.writing: absent or null (the panel's defaults), or `{ "font": one of the fonts }`. */
function readWriting(raw: unknown, problems: Problems): WritingSettings | null | undefined {
  if (raw === undefined || raw === null) return null;
  const path = 'settings.writing';
  if (!isRecord(raw)) {
    problems.add(
      `${path} must be an object { "font": one of ${PROGRAM_FONTS.join(', ')} }, or null; got ${describe(raw)}`,
    );
    return undefined;
  }
  const get = ownFields(raw, path, ['font'], problems);
  const font = checkChoice(get('font'), `${path}.font`, PROGRAM_FONTS, problems);
  return font === undefined ? undefined : { font };
}

/** settings.program: absent or null (none), or a program as its own file holds it. */
function readProgram(raw: unknown, problems: Problems): Program | null | undefined {
  if (raw === undefined || raw === null) return null;
  const r = parseProgram(raw);
  if (r.ok) return r.program;
  problems.add(`settings.program: ${r.message}`);
  return undefined;
}

/** The fields of a custom arm, used by the share link too. */
export interface CustomArmFields {
  name: string;
  linksCm: readonly number[];
  limitsDeg: readonly (readonly number[])[];
  maxSpeedDegPerS: readonly number[];
  maxAccelDegPerS2: readonly number[];
  /** Optional: without it the arm has the MG995 default (armJerk). */
  maxJerkDegPerS3?: readonly number[] | undefined;
  homeDeg: readonly number[];
}

/** Builds and validates a custom arm from UI-unit fields already range-checked. */
export function buildCustomArm(f: CustomArmFields, path: string, problems: Problems): ArmModel | undefined {
  const limitsRad = f.limitsDeg.map((r) => [deg(r[0]!), deg(r[1]!)]);
  f.limitsDeg.forEach((r, i) => {
    if (!(r[0]! < r[1]!))
      problems.add(
        `${path} joint ${i + 1} limits must have min less than max; got min ${r[0]} deg, max ${r[1]} deg`,
      );
  });
  if (!problems.ok) return undefined;
  const v = validateArm({
    name: f.name,
    links: [...f.linksCm],
    limits: limitsRad,
    maxSpeed: vecRad(f.maxSpeedDegPerS),
    maxAccel: vecRad(f.maxAccelDegPerS2),
    ...(f.maxJerkDegPerS3 ? { maxJerk: vecRad(f.maxJerkDegPerS3) } : {}),
    home: vecRad(f.homeDeg),
  });
  if (!v.ok) {
    for (const e of v.errors) problems.add(`${path}: ${e}`);
    return undefined;
  }
  return v.arm;
}

/**
 * Checks an arm given in the document form (`{ "preset": id }` or a custom arm in cm and degrees),
 * e.g. from the page's custom-arm fields. Never throws.
 */
export function readArmDocument(
  raw: unknown,
  path = 'arm',
): { ok: true; preset: PresetId | null; arm: ArmModel } | { ok: false; errors: string[] } {
  const problems = new Problems();
  const r = readArm(raw, path, problems);
  return r && problems.ok ? { ok: true, ...r } : { ok: false, errors: problems.list };
}

function readArm(
  raw: unknown,
  path: string,
  problems: Problems,
): { preset: PresetId | null; arm: ArmModel } | undefined {
  if (!isRecord(raw)) {
    problems.add(
      `${path} must be an object: { "preset": one of ${PRESET_ID_LIST.join(', ')} } or a custom arm; got ${describe(raw)}`,
    );
    return undefined;
  }
  if (Object.prototype.hasOwnProperty.call(raw, 'preset')) {
    const get = ownFields(raw, path, ['preset'], problems);
    const id = checkChoice(get('preset'), `${path}.preset`, PRESET_ID_LIST, problems);
    return id === undefined ? undefined : { preset: id, arm: PRESET_IDS[id] };
  }
  const get = ownFields(
    raw,
    path,
    ['name', 'linksCm', 'limitsDeg', 'maxSpeedDegPerS', 'maxAccelDegPerS2', 'maxJerkDegPerS3', 'homeDeg'],
    problems,
  );
  const name = checkName(get('name'), `${path}.name`, problems);
  const linksCm = checkNumbers(get('linksCm'), `${path}.linksCm`, 3, RULES.linkCm, problems);
  const limitsRaw = get('limitsDeg');
  let limitsDeg: number[][] | undefined;
  if (!Array.isArray(limitsRaw) || limitsRaw.length !== 3) {
    problems.add(
      `${path}.limitsDeg must be a list of 3 [min, max] pairs in degrees; got ${describe(limitsRaw)}`,
    );
  } else {
    const pairs = limitsRaw.map((r, i) =>
      checkNumbers(r, `${path}.limitsDeg[${i}]`, 2, RULES.limitDeg, problems),
    );
    if (pairs.every((p) => p !== undefined)) limitsDeg = pairs as number[][];
  }
  const maxSpeedDegPerS = checkNumbers(
    get('maxSpeedDegPerS'),
    `${path}.maxSpeedDegPerS`,
    3,
    RULES.speedDegPerS,
    problems,
  );
  const maxAccelDegPerS2 = checkNumbers(
    get('maxAccelDegPerS2'),
    `${path}.maxAccelDegPerS2`,
    3,
    RULES.accelDegPerS2,
    problems,
  );
  const jerkRaw = get('maxJerkDegPerS3');
  const maxJerkDegPerS3 =
    jerkRaw === undefined
      ? undefined
      : checkNumbers(jerkRaw, `${path}.maxJerkDegPerS3`, 3, RULES.jerkDegPerS3, problems);
  const homeDeg = checkNumbers(get('homeDeg'), `${path}.homeDeg`, 3, RULES.jointDeg, problems);
  if (!name || !linksCm || !limitsDeg || !maxSpeedDegPerS || !maxAccelDegPerS2 || !homeDeg || !problems.ok)
    return undefined;
  const arm = buildCustomArm(
    { name, linksCm, limitsDeg, maxSpeedDegPerS, maxAccelDegPerS2, maxJerkDegPerS3, homeDeg },
    path,
    problems,
  );
  if (arm === undefined) return undefined;
  const id = presetIdOf(arm);
  return id === null ? { preset: null, arm } : { preset: id, arm: PRESET_IDS[id] };
}

function readPose(raw: unknown, path: string, problems: Problems): Pose | undefined {
  if (!isRecord(raw)) {
    problems.add(`${path} must be an object { "xCm", "yCm", "phiDeg" }; got ${describe(raw)}`);
    return undefined;
  }
  const get = ownFields(raw, path, ['xCm', 'yCm', 'phiDeg'], problems);
  const x = checkNumber(get('xCm'), `${path}.xCm`, RULES.positionCm, problems);
  const y = checkNumber(get('yCm'), `${path}.yCm`, RULES.positionCm, problems);
  const phi = checkNumber(get('phiDeg'), `${path}.phiDeg`, RULES.phiDeg, problems);
  if (x === undefined || y === undefined || phi === undefined) return undefined;
  return { x, y, phi: deg(phi) };
}

/** A list of 3 numbers or null/absent (meaning "none"); undefined on a problem. */
function optionalVec(
  raw: unknown,
  path: string,
  rule: NumberRule,
  problems: Problems,
): JointVector | null | undefined {
  if (raw === null || raw === undefined) return null;
  const v = checkNumbers(raw, path, 3, rule, problems);
  return v === undefined ? undefined : vecRad(v);
}

function readMove(raw: unknown, path: string, problems: Problems): SavedMove | undefined {
  if (!isRecord(raw)) {
    problems.add(`${path} must be an object with at least a "target", or null; got ${describe(raw)}`);
    return undefined;
  }
  const get = ownFields(
    raw,
    path,
    [
      'startDeg',
      'target',
      'elbow',
      'profile',
      'space',
      'durationS',
      'lspbV',
      'qd0DegPerS',
      'qdfDegPerS',
      'qdd0DegPerS2',
      'qddfDegPerS2',
      'vias',
      'throughVias',
    ],
    problems,
  );
  const before = problems.list.length;
  const start = optionalVec(get('startDeg'), `${path}.startDeg`, RULES.jointDeg, problems);
  const target = readPose(get('target'), `${path}.target`, problems);
  const or = <T>(v: unknown, d: T) => (v === undefined ? d : v);
  const elbow = checkChoice(or(get('elbow'), 'nearest'), `${path}.elbow`, ELBOW_PREFERENCES, problems);
  const profile = checkChoice(
    or(get('profile'), DEFAULT_MOVE.profile),
    `${path}.profile`,
    PROFILES,
    problems,
  );
  const space = checkChoice(or(get('space'), DEFAULT_MOVE.space), `${path}.space`, SPACES, problems);
  const durRaw = or(get('durationS'), 'auto');
  const duration: number | 'auto' | undefined =
    durRaw === 'auto' ? 'auto' : checkDuration(durRaw, `${path}.durationS`, problems);
  const lspbV = space === undefined ? undefined : readLspbV(get('lspbV'), `${path}.lspbV`, space, problems);
  const qd0 = optionalVec(get('qd0DegPerS'), `${path}.qd0DegPerS`, RULES.boundaryVelDegPerS, problems);
  const qdf = optionalVec(get('qdfDegPerS'), `${path}.qdfDegPerS`, RULES.boundaryVelDegPerS, problems);
  const qdd0 = optionalVec(get('qdd0DegPerS2'), `${path}.qdd0DegPerS2`, RULES.boundaryAccDegPerS2, problems);
  const qddf = optionalVec(get('qddfDegPerS2'), `${path}.qddfDegPerS2`, RULES.boundaryAccDegPerS2, problems);
  const viasRaw = or(get('vias'), []);
  const vias: Pose[] = [];
  if (!Array.isArray(viasRaw) || viasRaw.length > MAX_VIAS) {
    problems.add(`${path}.vias must be a list of at most ${MAX_VIAS} poses; got ${describe(viasRaw)}`);
  } else {
    viasRaw.forEach((v, i) => {
      const p = readPose(v, `${path}.vias[${i}]`, problems);
      if (p) vias.push(p);
    });
  }
  const through = or(get('throughVias'), false);
  if (typeof through !== 'boolean')
    problems.add(`${path}.throughVias must be true or false; got ${describe(through)}`);
  else if (through && vias.length === 0 && Array.isArray(viasRaw) && viasRaw.length === 0)
    problems.add(`${path}.throughVias is true but there are no via points; give "vias" or set it false`);
  if (problems.list.length > before) return undefined;
  return {
    start: start!,
    target: target!,
    elbow: elbow!,
    profile: profile!,
    space: space!,
    duration: duration!,
    lspbV: lspbV!,
    qd0: qd0 ?? DEFAULT_MOVE.qd0,
    qdf: qdf ?? DEFAULT_MOVE.qdf,
    qdd0: qdd0 ?? DEFAULT_MOVE.qdd0,
    qddf: qddf ?? DEFAULT_MOVE.qddf,
    periodS: PAGE_PERIOD_S,
    vias,
    throughVias: through === true,
  };
}

function checkDuration(raw: unknown, path: string, problems: Problems): number | undefined {
  if (typeof raw === 'number') return checkNumber(raw, path, RULES.durationS, problems);
  problems.add(
    `${path} must be "auto" (as fast as the servos allow) or ${allowedText(RULES.durationS)}; got ${describe(raw)}`,
  );
  return undefined;
}

/** `null`, or `{ value, unit }` with the unit the space calls for; returns the library's units. */
function readLspbV(raw: unknown, path: string, space: Space, problems: Problems): number | null | undefined {
  if (raw === null || raw === undefined) return null;
  const unit = space === 'joint' ? 'deg/s' : 'cm/s';
  if (!isRecord(raw)) {
    problems.add(
      `${path} must be null (the default speed) or { "value": number, "unit": "${unit}" }; got ${describe(raw)}`,
    );
    return undefined;
  }
  const get = ownFields(raw, path, ['value', 'unit'], problems);
  if (get('unit') !== unit) {
    problems.add(`${path}.unit must be "${unit}" for a ${space}-space move; got ${describe(get('unit'))}`);
    return undefined;
  }
  const rule = space === 'joint' ? RULES.lspbVDegPerS : RULES.lspbVCmPerS;
  const v = checkNumber(get('value'), `${path}.value`, rule, problems);
  return v === undefined ? undefined : space === 'joint' ? deg(v) : v;
}
