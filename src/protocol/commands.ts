/**
 * Commands the host sends (docs/protocol.md section 5): building them, framing them with a line
 * number and CRC (section 2), and parsing a received line exactly as the firmware does
 * (firmware/arm3r/frame.cpp and command.cpp), for test doubles and consoles.
 *
 * Units on the wire: angles in 0.01 degree (integers), speeds in 0.01 degree/s, times in ms,
 * pulses in microseconds.
 */
import { ERROR, JOINT_CAL_RANGE, LINE_MAX, LINE_NUMBER_MAX, PERIOD_MS } from './constants';
import { crc16, hex4 } from './crc';

export type CommandWord =
  'S' | 'M' | 'U' | 'D' | '$' | '$P' | '$E' | '$X' | '$I' | '$C' | '$T' | '$F' | '$L' | '$S' | '$R';

/** A command as it is on the wire: its word and integer fields. */
export interface WireCommand {
  readonly word: CommandWord;
  readonly args: readonly number[];
}

/** Allowed field counts per word (the firmware's table). */
const FIELD_COUNTS: Readonly<Record<CommandWord, readonly number[]>> = {
  S: [4, 5],
  M: [3, 4],
  U: [0],
  D: [0],
  $: [0],
  $P: [0, 1],
  $E: [1],
  $X: [0],
  $I: [0],
  $C: [0, 4, 5],
  $T: [8],
  $F: [3],
  $L: [0, 4],
  $S: [0],
  $R: [0],
};

const WORDS = Object.keys(FIELD_COUNTS) as CommandWord[];

/** Largest magnitude of a field: nine digits, so it fits the firmware's int32. */
export const FIELD_MAX = 999_999_999;

/** Angles of the three joints in 0.01 degree. */
export type Centideg3 = readonly [number, number, number];

function checkInt(name: string, v: number, lo = -FIELD_MAX, hi = FIELD_MAX): number {
  if (!Number.isInteger(v) || v < lo || v > hi)
    throw new RangeError(`${name} must be an integer in ${lo}..${hi}, got ${String(v)}`);
  return v;
}

const angles3 = (a: Centideg3): number[] => a.map((v, i) => checkInt(`angle ${i + 1} (0.01 deg)`, v));

/** `S a1 a2 a3 pen [ms]`: a timed setpoint; without ms it lasts the stream period (`$P`). */
export function setpoint(angles: Centideg3, pen: 0 | 1 | boolean, ms?: number): WireCommand {
  const args = [...angles3(angles), pen === true || pen === 1 ? 1 : 0];
  if (ms !== undefined) args.push(checkInt('ms', ms, 1, 60000));
  return { word: 'S', args };
}

/** `M a1 a2 a3 [speed]`: move now, slew-limited, speed in 0.01 deg/s. */
export function move(angles: Centideg3, speed?: number): WireCommand {
  const args = angles3(angles);
  if (speed !== undefined) args.push(checkInt('speed (0.01 deg/s)', speed, 1000, 60000));
  return { word: 'M', args };
}

export const penUp = (): WireCommand => ({ word: 'U', args: [] });
export const penDown = (): WireCommand => ({ word: 'D', args: [] });
/** `$P ms` sets the stream period; `$P` alone asks for it. */
export const period = (ms?: number): WireCommand => ({
  word: '$P',
  args: ms === undefined ? [] : [checkInt('period (ms)', ms, PERIOD_MS[0], PERIOD_MS[1])],
});
export const enable = (on: boolean): WireCommand => ({ word: '$E', args: [on ? 1 : 0] });
export const clearFault = (): WireCommand => ({ word: '$X', args: [] });
export const info = (): WireCommand => ({ word: '$I', args: [] });
export const getCalibration = (): WireCommand => ({ word: '$C', args: [] });
export const getLimits = (): WireCommand => ({ word: '$L', args: [] });
export const save = (): WireCommand => ({ word: '$S', args: [] });
export const restoreDefaults = (): WireCommand => ({ word: '$R', args: [] });

/** Output calibration of a joint (1..3); see docs/protocol.md 5.4 for the formula. */
export interface JointCalibration {
  /** Joint angle at the servo's centre, 0.01 deg. */
  readonly offset: number;
  readonly dir: 1 | -1;
  /** 0.01 us per degree. */
  readonly uspd: number;
  /** Pulse at the centre, us. */
  readonly center: number;
}

/** `$C j offset dir uspd center`: a joint's output calibration, each field within what `$C` takes. */
export const setJointCalibration = (joint: 1 | 2 | 3, c: JointCalibration): WireCommand => ({
  word: '$C',
  args: [
    joint,
    checkInt('offset (0.01 deg)', c.offset, ...JOINT_CAL_RANGE.offset),
    c.dir === -1 ? -1 : 1,
    checkInt('uspd (0.01 us/deg)', c.uspd, ...JOINT_CAL_RANGE.uspd),
    checkInt('center (us)', c.center, ...JOINT_CAL_RANGE.center),
  ],
});
/** The command's text: `S 9000 -4500 3000 1`. */
export function commandBody(c: WireCommand): string {
  return [c.word, ...c.args.map((a) => String(a))].join(' ');
}

/** `N<n> <body>*<crc>`, without the line end. */
export function frameLine(n: number, body: string): string {
  checkInt('line number', n, 0, LINE_NUMBER_MAX);
  const head = `N${n} ${body}`;
  return `${head}*${hex4(crc16(head))}`;
}

export type ParsedLine =
  | { readonly ok: true; readonly n: number | null; readonly checked: boolean; readonly command: WireCommand }
  | { readonly ok: false; readonly code: number };

const HEX4 = /^[0-9A-F]{4}$/;

/**
 * Parses a received line (no line end) as the firmware does: characters and length (its line
 * assembler), checksum, line number and command syntax (the word and the number of fields).
 * Value ranges and sequencing are not checked here.
 */
export function parseLine(line: string): ParsedLine {
  const fail = (code: number): ParsedLine => ({ ok: false, code });
  // What the firmware's line assembler rejects before parsing.
  for (let i = 0; i < line.length; i++) {
    const b = line.charCodeAt(i);
    if (b < 0x20 || b > 0x7e) return fail(ERROR.badChar);
  }
  if (line.length > LINE_MAX) return fail(ERROR.tooLong);
  const numbered = line.length >= 2 && (line[0] === 'N' || line[0] === 'n') && /[0-9]/.test(line[1]!);
  let text = line;
  let checked = false;
  const star = line.indexOf('*');
  if (star >= 0) {
    const crc = line.slice(star + 1);
    if (crc.length !== 4 || !HEX4.test(crc)) return fail(ERROR.noChecksum);
    if (hex4(crc16(line.slice(0, star))) !== crc) return fail(ERROR.checksum);
    checked = true;
    text = line.slice(0, star);
  } else if (numbered) {
    return fail(ERROR.noChecksum);
  }
  let body = text;
  let n: number | null = null;
  if (numbered) {
    const m = /^[Nn]([0-9]+)( +)/.exec(text);
    if (!m || m[1]!.length > 9) return fail(ERROR.number);
    n = Number(m[1]);
    body = text.slice(m[0].length);
  }
  const tokens = body.split(' ').filter((t) => t.length > 0);
  const word = (tokens[0] ?? '').toUpperCase();
  if (word.length === 0 || word.length > 2 || !WORDS.includes(word as CommandWord))
    return fail(ERROR.unknown);
  const fields = tokens.slice(1);
  const args: number[] = [];
  for (const f of fields) {
    if (args.length >= 8) return fail(ERROR.fields);
    const m = /^([-+]?)([0-9]{1,9})$/.exec(f);
    if (!m) return fail(ERROR.number);
    const v = Number(m[2]);
    args.push(m[1] === '-' ? (v === 0 ? 0 : -v) : v);
  }
  if (!FIELD_COUNTS[word as CommandWord].includes(args.length)) return fail(ERROR.fields);
  return { ok: true, n, checked, command: { word: word as CommandWord, args } };
}
