/**
 * The share link: the arm and the planned move in the URL fragment, readable and editable by hand.
 *
 * ```
 * #v=1&arm=paper&from=0,0,0&to=12,10,90&elbow=nearest&profile=quintic&space=joint&T=3
 * #v=1&arm=custom&name=My%20arm&links=10.5,9.8,1&limits=0,180,-120,0,0,150
 *     &speed=352.9,352.9,352.9&accel=1718.9,1718.9,1718.9&home=0,0,0
 * ```
 * Parameters (UI units: cm, degrees, seconds):
 * - `v` format version (1), required;
 * - `arm` a preset id (`paper`, `paper-pen-holder`) or `custom` with `name`, `links` (3 cm),
 *   `limits` (min,max for each joint, 6 deg), `speed` (3 deg/s), `accel` (3 deg/s^2), `jerk` (3 deg/s^3, optional: the MG995 default), `home` (3 deg);
 * - the move, all optional but `to` if any is given: `from` (3 joint deg), `to` (x cm, y cm, phi deg),
 *   `elbow` (nearest|up|down), `profile` (cubic|quintic|lspb), `space` (joint|cartesian),
 *   `T` (seconds or `auto`), `V` (LSPB cruise speed: deg/s of the farthest joint in joint space,
 *   cm/s along the line in Cartesian space), `qd0`, `qdf` (3 deg/s),
 *   `qdd0`, `qddf` (3 deg/s^2), `via` (x,y,phi;x,y,phi;... up to 32), `path` (`vias`: the move
 *   runs through the via points, the last being the goal; default `direct`, to `to`);
 * - `prog` the Program panel's program, its JSON in base64url (share-program.ts), at most 8000
 *   characters; a longer program is left out of the link (export it as a file instead).
 *
 * Decoding is strict: unknown or repeated parameters, numbers that are not plain decimals, values
 * out of range and an overlong fragment are refused with messages that name the parameter and what
 * is allowed; no part of the fragment is ever echoed unless it is short and harmless.
 */
import { PRESET_IDS, deg } from '../arm';
import type { JointVector, Pose, PresetId } from '../arm';
import { Problems, charName, checkChoice, checkName, checkNumber, describe, type NumberRule } from './check';
import { ELBOW_PREFERENCES } from '../kinematics/elbow';
import { PROFILES } from '../trajectory/profiles';
import {
  MAX_VIAS,
  PRESET_ID_LIST,
  RULES,
  SETTINGS_VERSION,
  SPACES,
  buildCustomArm,
  degOut,
  type SavedMove,
  type Settings,
} from './schema';
import { DEFAULT_MOVE, PAGE_PERIOD_S, isRest } from '../app/move';
import { MAX_SHARE_PROGRAM_CHARS, decodeShareProgram, encodeShareProgram } from './share-program';
import type { Program } from '../program/types';

/**
 * Longest fragment accepted, in characters: 4000 for the arm and the move (a full custom arm with
 * 32 vias is under 1500) and the longest program the link carries.
 */
export const MAX_FRAGMENT_CHARS = 4000 + MAX_SHARE_PROGRAM_CHARS;

const ARM_KEYS = ['name', 'links', 'limits', 'speed', 'accel', 'jerk', 'home'] as const;
const MOVE_KEYS = [
  'from',
  'to',
  'elbow',
  'profile',
  'space',
  'T',
  'V',
  'qd0',
  'qdf',
  'qdd0',
  'qddf',
  'via',
  'path',
] as const;
const ALL_KEYS: readonly string[] = ['v', 'arm', ...ARM_KEYS, ...MOVE_KEYS, 'prog'];

/** Shortest decimal that reads back to the same double; never exponent-free garbage like "1e+21". */
function fmt(x: number): string {
  return Object.is(x, -0) ? '0' : String(x);
}
const list = (v: readonly number[]) => v.map(fmt).join(',');
const listDeg = (v: readonly number[]) => list(v.map(degOut));
const poseText = (p: Pose) => list([p.x, p.y, degOut(p.phi)]);

/** Settings to a URL fragment, starting with '#'. */
export function encodeShareFragment(s: Settings): string {
  const p: [string, string][] = [['v', String(SETTINGS_VERSION)]];
  if (s.preset !== null) p.push(['arm', s.preset]);
  else {
    const a = s.arm;
    p.push(
      ['arm', 'custom'],
      ['name', a.name],
      ['links', list(a.links)],
      ['limits', listDeg(a.limits.flat())],
      ['speed', listDeg(a.maxSpeed)],
      ['accel', listDeg(a.maxAccel)],
      ...(a.maxJerk ? [['jerk', listDeg(a.maxJerk)] as [string, string]] : []),
      ['home', listDeg(a.home)],
    );
  }
  const m = s.move;
  if (m) {
    if (m.start) p.push(['from', listDeg(m.start)]);
    p.push(['to', poseText(m.target)], ['elbow', m.elbow], ['profile', m.profile], ['space', m.space]);
    p.push(['T', m.duration === 'auto' ? 'auto' : fmt(m.duration)]);
    if (m.lspbV !== null) p.push(['V', fmt(m.space === 'joint' ? degOut(m.lspbV) : m.lspbV)]);
    if (!isRest(m.qd0)) p.push(['qd0', listDeg(m.qd0)]);
    if (!isRest(m.qdf)) p.push(['qdf', listDeg(m.qdf)]);
    if (!isRest(m.qdd0)) p.push(['qdd0', listDeg(m.qdd0)]);
    if (!isRest(m.qddf)) p.push(['qddf', listDeg(m.qddf)]);
    if (m.vias.length > 0) p.push(['via', m.vias.map(poseText).join(';')]);
    if (m.throughVias) p.push(['path', 'vias']);
  }
  // A program too long for a link is left out (the Settings panel says so: export it as a file).
  const prog = s.program && s.program.steps.length > 0 ? encodeShareProgram(s.program) : null;
  if (prog !== null) p.push(['prog', prog]);
  // encodeURIComponent keeps the separators of lists (',' ';') out of the escaping it does.
  const enc = (v: string) => encodeURIComponent(v).replace(/%2C/g, ',').replace(/%3B/g, ';');
  return '#' + p.map(([k, v]) => `${k}=${enc(v)}`).join('&');
}

export type ShareResult =
  | { kind: 'none' } // no share link in this fragment (empty, or a plain #anchor such as #explain)
  | { kind: 'ok'; settings: Settings }
  | { kind: 'error'; errors: string[] };

/** A plain anchor (#explain): a letter, then letters, digits, '-' or '_'. Not a share link. */
const PLAIN_ANCHOR = /^[A-Za-z][A-Za-z0-9_-]*$/;

/**
 * True when a fragment must decode as a share link or be refused with why: anything but an empty
 * fragment or a plain #anchor. A link some app mangled (its '=' and '&' percent-encoded, cut
 * short, escaped twice) is thus answered with what is wrong, never ignored without a word.
 */
export function isShareFragment(fragment: string): boolean {
  const f = fragment.startsWith('#') ? fragment.slice(1) : fragment;
  return f !== '' && !PLAIN_ANCHOR.test(f);
}

/**
 * The fragment's parameters as written: a link whose '=' and '&' a chat or mail app
 * percent-encoded ("v%3D1%26arm%3Dpaper", every separator encoded, none left as it is) is read
 * as the link it was, decoded once. A link with a literal '&' is never decoded so: there an
 * encoded '=' or '&' belongs to a value (a custom arm's name).
 */
function unmangle(body: string): string {
  if (body.includes('&') || body.includes('=') || !/%3D/i.test(body)) return body;
  return safeDecode(body) ?? body;
}

const PLAIN_NUMBER = /^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d{1,3})?$/;

/** Reads a URL fragment ('#v=1&...' or 'v=1&...'). Never throws. */
export function decodeShareFragment(fragment: unknown): ShareResult {
  if (typeof fragment !== 'string') return { kind: 'error', errors: ['the share link must be text'] };
  if (!isShareFragment(fragment)) return { kind: 'none' };
  if (fragment.length > MAX_FRAGMENT_CHARS) {
    return {
      kind: 'error',
      errors: [
        `the share link is ${fragment.length} characters long; at most ${MAX_FRAGMENT_CHARS} are accepted`,
      ],
    };
  }
  const problems = new Problems();
  const body = unmangle(fragment.startsWith('#') ? fragment.slice(1) : fragment);
  if (!body.includes('=')) {
    // Nothing to read: say what a share link looks like, and what this one lacks.
    const twice = /%253D/i.test(body);
    return {
      kind: 'error',
      errors: [
        twice
          ? `the share link was escaped twice on its way here (its '=' arrived as "%253D"); copy the link again from Settings, Copy share link`
          : `the part of the address after '#' is not a share link: it has no parameters (a share link reads like #v=${SETTINGS_VERSION}&arm=paper&to=12,10,90)`,
      ],
    };
  }
  if (/&amp;[A-Za-z]/.test(body))
    // An app wrote the link into HTML and left its '&' escaped as "&amp;".
    return {
      kind: 'error',
      errors: [
        `the share link's '&' arrived as "&amp;" (an app escaped it on the way); copy the link again from Settings, Copy share link`,
      ],
    };
  const params = new Map<string, string>();
  for (const part of body.split('&')) {
    if (part === '') continue;
    const eq = part.indexOf('=');
    const rawKey = eq < 0 ? part : part.slice(0, eq);
    const rawVal = eq < 0 ? '' : part.slice(eq + 1);
    const key = safeDecode(rawKey);
    const val = safeDecode(rawVal);
    if (key === null || val === null) {
      problems.add(`the share link has a badly escaped part (a '%' not followed by two hex digits)`);
      continue;
    }
    if (!ALL_KEYS.includes(key)) {
      problems.add(
        `the share link has an unknown parameter ${describe(key)}; allowed are ${ALL_KEYS.join(', ')}`,
      );
      continue;
    }
    if (params.has(key)) {
      problems.add(`the share link gives "${key}" more than once; give each parameter once`);
      continue;
    }
    params.set(key, val);
  }
  // Unknown or repeated parameters are reported together with whatever else is wrong.

  const v = params.get('v');
  if (v !== String(SETTINGS_VERSION)) {
    const n = v !== undefined && PLAIN_NUMBER.test(v) ? Number(v) : NaN;
    problems.add(
      n > SETTINGS_VERSION
        ? `the share link is version ${n}, newer than this page understands (version ${SETTINGS_VERSION})`
        : `the share link must start with v=${SETTINGS_VERSION}; got ${v === undefined ? 'no v' : 'v=' + describe(v)}`,
    );
    return { kind: 'error', errors: problems.list };
  }

  const reader = new Reader(params, problems);
  const armValue = params.get('arm') ?? 'paper';
  const armChoice = checkChoice(armValue, 'arm', [...PRESET_ID_LIST, 'custom'] as const, problems);
  let preset: PresetId | null = null;
  let arm = PRESET_IDS.paper as Settings['arm'];
  if (armChoice === 'custom') {
    const name = params.has('name') ? checkName(params.get('name'), 'name', problems) : 'Custom';
    const links = reader.required('links', 3, RULES.linkCm);
    const limits = reader.required('limits', 6, RULES.limitDeg);
    const speed = reader.required('speed', 3, RULES.speedDegPerS);
    const accel = reader.required('accel', 3, RULES.accelDegPerS2);
    // Optional: links made before the jerk limit existed leave it out (the MG995 default then).
    const jerk = params.has('jerk') ? reader.required('jerk', 3, RULES.jerkDegPerS3) : null;
    const home = reader.required('home', 3, RULES.jointDeg);
    if (name && links && limits && speed && accel && jerk !== undefined && home && problems.ok) {
      const built = buildCustomArm(
        {
          name,
          linksCm: links,
          limitsDeg: [limits.slice(0, 2), limits.slice(2, 4), limits.slice(4, 6)],
          maxSpeedDegPerS: speed,
          maxAccelDegPerS2: accel,
          ...(jerk ? { maxJerkDegPerS3: jerk } : {}),
          homeDeg: home,
        },
        'custom arm',
        problems,
      );
      if (built) arm = built;
    }
  } else {
    for (const k of ARM_KEYS)
      if (params.has(k)) problems.add(`"${k}" is only allowed with arm=custom; a preset's values are fixed`);
    if (armChoice !== undefined) {
      preset = armChoice;
      arm = PRESET_IDS[armChoice];
    }
  }

  let move: SavedMove | null = null;
  const anyMove = MOVE_KEYS.some((k) => params.has(k));
  if (anyMove) {
    if (!params.has('to')) problems.add('a move in the share link needs "to" (x cm, y cm, phi deg)');
    const from = reader.optional('from', 3, RULES.jointDeg);
    const to = reader.pose('to', params.get('to'));
    const elbow = checkChoice(params.get('elbow') ?? 'nearest', 'elbow', ELBOW_PREFERENCES, problems);
    const profile = checkChoice(params.get('profile') ?? DEFAULT_MOVE.profile, 'profile', PROFILES, problems);
    const space = checkChoice(params.get('space') ?? DEFAULT_MOVE.space, 'space', SPACES, problems);
    const T = params.get('T') ?? 'auto';
    const duration = T === 'auto' ? 'auto' : reader.number('T', T, RULES.durationS, '"auto" or ');
    const vText = params.get('V');
    const vRule = space === 'cartesian' ? RULES.lspbVCmPerS : RULES.lspbVDegPerS;
    const vValue = vText === undefined ? null : reader.number('V', vText, vRule);
    const lspbV =
      vValue === null || vValue === undefined ? vValue : space === 'cartesian' ? vValue : deg(vValue);
    const qd0 = reader.optional('qd0', 3, RULES.boundaryVelDegPerS);
    const qdf = reader.optional('qdf', 3, RULES.boundaryVelDegPerS);
    const qdd0 = reader.optional('qdd0', 3, RULES.boundaryAccDegPerS2);
    const qddf = reader.optional('qddf', 3, RULES.boundaryAccDegPerS2);
    const vias: Pose[] = [];
    const viaText = params.get('via');
    if (viaText !== undefined && viaText !== '') {
      const parts = viaText.split(';');
      if (parts.length > MAX_VIAS)
        problems.add(`"via" gives ${parts.length} via points; at most ${MAX_VIAS} are allowed`);
      else
        parts.forEach((t, i) => {
          const p = reader.pose(`via ${i + 1}`, t);
          if (p) vias.push(p);
        });
    }
    const path = checkChoice(params.get('path') ?? 'direct', 'path', ['direct', 'vias'] as const, problems);
    if (path === 'vias' && vias.length === 0 && problems.ok)
      problems.add('path=vias needs via points ("via=x,y,phi;...")');
    if (
      problems.ok &&
      path &&
      to &&
      elbow &&
      profile &&
      space &&
      duration !== undefined &&
      lspbV !== undefined
    )
      move = {
        start: from as JointVector | null,
        target: to,
        elbow,
        profile,
        space,
        duration,
        lspbV,
        qd0: (qd0 as JointVector | null) ?? DEFAULT_MOVE.qd0,
        qdf: (qdf as JointVector | null) ?? DEFAULT_MOVE.qdf,
        qdd0: (qdd0 as JointVector | null) ?? DEFAULT_MOVE.qdd0,
        qddf: (qddf as JointVector | null) ?? DEFAULT_MOVE.qddf,
        periodS: PAGE_PERIOD_S,
        vias,
        throughVias: path === 'vias',
      };
  }
  let program: Program | null = null;
  const progText = params.get('prog');
  if (progText !== undefined) {
    const r = decodeShareProgram(progText);
    if (r.ok) program = r.program;
    else problems.add(r.message);
  }
  if (!problems.ok) return { kind: 'error', errors: problems.list };
  return { kind: 'ok', settings: program ? { preset, arm, move, program } : { preset, arm, move } };
}

function safeDecode(s: string): string | null {
  try {
    return decodeURIComponent(s);
  } catch {
    return null;
  }
}

/** Parses the numeric parameters of one fragment, adding problems as it goes. */
class Reader {
  constructor(
    private readonly params: Map<string, string>,
    private readonly problems: Problems,
  ) {}

  number(name: string, text: string, rule: NumberRule, alternatives = ''): number | undefined {
    if (text.length > 32 || !PLAIN_NUMBER.test(text)) {
      const bad = [...text].find((c) => !/[0-9.eE+-]/.test(c));
      const what = text === '' ? 'nothing' : bad ? `text containing ${charName(bad)}` : describe(text);
      this.problems.add(`"${name}" must be ${alternatives}a plain decimal number (like 12.5); got ${what}`);
      return undefined;
    }
    return checkNumber(Number(text), `"${name}"`, rule, this.problems);
  }

  numbers(name: string, text: string, n: number, rule: NumberRule): number[] | undefined {
    const parts = text.split(',');
    if (parts.length !== n) {
      this.problems.add(
        `"${name}" must be ${n} numbers separated by commas (${rule.what}, ${rule.unit}); got ${parts.length}`,
      );
      return undefined;
    }
    const out = parts.map((t, i) => this.number(n === 1 ? name : `${name}[${i}]`, t, rule));
    return out.every((x) => x !== undefined) ? (out as number[]) : undefined;
  }

  required(name: string, n: number, rule: NumberRule): number[] | undefined {
    const text = this.params.get(name);
    if (text === undefined) {
      this.problems.add(`arm=custom needs "${name}" (${n} numbers: ${rule.what}, ${rule.unit})`);
      return undefined;
    }
    return this.numbers(name, text, n, rule);
  }

  /** A list of 3 joint values in degrees (or deg/s, deg/s^2), converted to radians; null if absent. */
  optional(name: string, n: number, rule: NumberRule): number[] | null | undefined {
    const text = this.params.get(name);
    if (text === undefined) return null;
    const v = this.numbers(name, text, n, rule);
    return v === undefined ? undefined : v.map(deg);
  }

  pose(name: string, text: string | undefined): Pose | undefined {
    if (text === undefined) return undefined;
    const parts = text.split(',');
    if (parts.length !== 3) {
      this.problems.add(
        `"${name}" must be x,y,phi (cm, cm, deg); got ${parts.length} value${parts.length === 1 ? '' : 's'}`,
      );
      return undefined;
    }
    const x = this.number(`${name} x`, parts[0]!, RULES.positionCm);
    const y = this.number(`${name} y`, parts[1]!, RULES.positionCm);
    const phi = this.number(`${name} phi`, parts[2]!, RULES.phiDeg);
    if (x === undefined || y === undefined || phi === undefined) return undefined;
    return { x, y, phi: deg(phi) };
  }
}
