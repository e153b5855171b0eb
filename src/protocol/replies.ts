/**
 * Parsing what the firmware sends (docs/protocol.md section 3). Every line ends in `*XXXX`, the
 * CRC-16 of the text before it; a line whose CRC is missing or wrong is `corrupt` (line noise) and
 * must be treated as never received.
 *
 * Every number is bounded as the firmware bounds it (docs/protocol.md section 3.7): at most 10
 * digits, and within the range of the C type the firmware writes it from (uint8 codes and counts,
 * line numbers 0..999999999 and "expected next" up to one more, int32 angles). A line with a
 * number outside its field's range is no line the firmware sends: it is `unknown`, never a reply
 * carrying 1e23 or Infinity.
 */
import {
  FIRMWARE_NAME,
  JOINT_LIMIT_RANGE,
  LINE_NUMBER_MAX,
  PERIOD_MS,
  START_MARGIN,
  isResendCode,
  JOINT_CAL_RANGE,
} from './constants';
import { crc16, hex4 } from './crc';
import type { JointCalibration } from './commands';

/** The ranges of the numbers in replies: the C types of firmware/arm3r/report.h. */
export const WIRE_RANGE = {
  /** uint8_t: error and alarm codes, free queue slots, free receive bytes, the protocol version. */
  u8: [0, 255],
  /** A line number the firmware acknowledges (it accepts at most 9 digits). */
  line: [0, LINE_NUMBER_MAX],
  /** The line number the firmware expects next (one past the last accepted). */
  next: [0, LINE_NUMBER_MAX + 1],
  /** int32_t: joint angles in 0.01 degree. */
  i32: [-2147483648, 2147483647],
  /** int16_t: stored joint limits, 0.01 degree. */
  i16: [-32768, 32767],
  /** uint16_t: stored slew limits, 0.01 degree/s. */
  u16: [0, 65535],
} as const satisfies Record<string, readonly [number, number]>;

/**
 * The decimal integer `s` when it is an optional '-' and 1 to 10 digits (the most an int32 or a
 * uint32 takes) and lies within range, else null. At 10 digits Number() is exact.
 */
export function wireInt(s: string | undefined, range: readonly [number, number]): number | null {
  if (s === undefined || !/^-?[0-9]{1,10}$/.test(s)) return null;
  const v = Number(s);
  return Number.isInteger(v) && v >= range[0] && v <= range[1] ? v : null;
}

export type FirmwareState = 'Idle' | 'Run' | 'Hold' | 'Stop' | 'Alarm';
export const FIRMWARE_STATES: readonly FirmwareState[] = ['Idle', 'Run', 'Hold', 'Stop', 'Alarm'];

export interface Banner {
  readonly kind: 'banner';
  /** The banner text without its CRC. */
  readonly text: string;
  readonly name: string;
  readonly version: string;
  readonly protocol: number;
  /** Capabilities as listed: `key=value` sizes and bare feature words. */
  readonly capList: readonly string[];
  /** The same as a map: sizes as strings, bare words as true. */
  readonly caps: Readonly<Record<string, string | true>>;
}

export interface StatusReport {
  readonly kind: 'status';
  readonly state: FirmwareState;
  /** Commanded joint angles, 0.01 degree. */
  readonly c: readonly [number, number, number];
  /** Measured (potentiometer) joint angles, 0.01 degree. */
  readonly f: readonly [number, number, number];
  readonly pen: 0 | 1;
  /** Free queue slots. */
  readonly q: number;
  /** Free receive-buffer bytes. */
  readonly r: number;
  /** The line number the firmware expects next. */
  readonly next: number;
  readonly enabled: boolean;
  /** Latched alarm code, 0 when none. */
  readonly alarm: number;
}

export interface OkReply {
  readonly kind: 'ok';
  /** The line acknowledged, for numbered lines. */
  readonly n: number | null;
  readonly q: number;
  readonly r: number;
}

export interface ErrorReply {
  readonly kind: 'error';
  readonly code: number;
  /**
   * Transmission errors (resend): the line the firmware expects next. Command errors: the number
   * of the rejected line. Null when the line was not numbered.
   */
  readonly n: number | null;
  readonly text: string;
  /** A transmission error (codes 1..9): resend from n. */
  readonly resend: boolean;
}

export type Reply =
  | Banner
  | OkReply
  | ErrorReply
  | StatusReport
  | { readonly kind: 'alarm'; readonly code: number; readonly text: string }
  | { readonly kind: 'message'; readonly text: string }
  | { readonly kind: 'data'; readonly tag: string; readonly text: string }
  /** CRC missing or wrong: treat as not received. */
  | { readonly kind: 'corrupt'; readonly line: string }
  /** CRC right but not a line this protocol version sends. */
  | { readonly kind: 'unknown'; readonly text: string };

/** Parses a banner text without its CRC (also the text of `[INFO:...]`); null if it is not one. */
export function parseBanner(text: string): Banner | null {
  const m = /^(\S+) (\S+) proto:(\d+)(?: caps:(\S*))?$/.exec(text);
  if (!m || m[1] !== FIRMWARE_NAME) return null;
  const protocol = wireInt(m[3], WIRE_RANGE.u8);
  if (protocol === null) return null;
  const capList = m[4] ? m[4].split(',').filter((c) => c.length > 0) : [];
  const caps: Record<string, string | true> = {};
  for (const c of capList) {
    const eq = c.indexOf('=');
    if (eq > 0) caps[c.slice(0, eq)] = c.slice(eq + 1);
    else caps[c] = true;
  }
  return { kind: 'banner', text, name: m[1], version: m[2]!, protocol, capList, caps };
}

/**
 * A size from the banner's capabilities (`rx=128`, `queue=32`) when it is a decimal integer
 * within [lo, hi], else null (missing, a bare word, or a value the host must not trust: a
 * receive buffer of 1e23 bytes would let the host flood the firmware).
 */
export function capSize(
  banner: Banner | null | undefined,
  key: string,
  lo: number,
  hi: number,
): number | null {
  const v = banner?.caps[key];
  return typeof v === 'string' && v[0] !== '-' ? wireInt(v, [lo, hi]) : null;
}

const INT = '-?[0-9]+';
const UINT = '[0-9]+';
const STATUS = new RegExp(
  `^<(Idle|Run|Hold|Stop|Alarm)\\|C:(${INT}),(${INT}),(${INT})\\|F:(${INT}),(${INT}),(${INT})` +
    `\\|P:([01])\\|Q:(${UINT})\\|R:(${UINT})\\|N:(${UINT})\\|E:([01])\\|A:(${UINT})>$`,
);

function parseStatus(body: string): StatusReport | null {
  const m = STATUS.exec(body);
  if (!m) return null;
  const n = (i: number, range: readonly [number, number]) => wireInt(m[i], range);
  const c = [n(2, WIRE_RANGE.i32), n(3, WIRE_RANGE.i32), n(4, WIRE_RANGE.i32)];
  const f = [n(5, WIRE_RANGE.i32), n(6, WIRE_RANGE.i32), n(7, WIRE_RANGE.i32)];
  const q = n(9, WIRE_RANGE.u8),
    r = n(10, WIRE_RANGE.u8),
    next = n(11, WIRE_RANGE.next),
    alarm = n(13, WIRE_RANGE.u8);
  if (q === null || r === null || next === null || alarm === null) return null;
  if (c.includes(null) || f.includes(null)) return null;
  return {
    kind: 'status',
    state: m[1] as FirmwareState,
    c: [c[0]!, c[1]!, c[2]!],
    f: [f[0]!, f[1]!, f[2]!],
    pen: m[8] === '1' ? 1 : 0,
    q,
    r,
    next,
    enabled: m[12] === '1',
    alarm,
  };
}

/** One joint's stored limits from `$L` (0.01 degree, 0.01 degree/s). */
export interface JointLimitData {
  /** 1..3 */
  readonly joint: number;
  readonly min: number;
  readonly max: number;
  readonly vmax: number;
}

/**
 * The data line `[LIM:j min max vmax]` (the text of a `data` reply with its brackets), each number
 * within its firmware type (min and max int16, vmax uint16) and j a joint; null otherwise.
 */
export function parseLimitData(line: string): JointLimitData | null {
  const m = /^\[LIM:([0-9]+) (-?[0-9]+) (-?[0-9]+) ([0-9]+)\]$/.exec(line);
  if (!m) return null;
  const joint = wireInt(m[1], [1, 3]),
    min = wireInt(m[2], WIRE_RANGE.i16),
    max = wireInt(m[3], WIRE_RANGE.i16),
    vmax = wireInt(m[4], WIRE_RANGE.u16);
  if (joint === null || min === null || max === null || vmax === null || min > max) return null;
  return { joint, min, max, vmax };
}

/** One joint's output calibration as `$C` lists it (docs/protocol.md 5.4), in wire units. */
export interface JointCalibrationData extends JointCalibration {
  readonly joint: 1 | 2 | 3;
}

/**
 * The data line `[CAL:j offset dir uspd center]` (a joint's line of the `$C` answer, with its
 * brackets), each number within the range `$C` takes (JOINT_CAL_RANGE) and j a joint; null
 * otherwise, and for the pen's line `[CAL:4 up down settle]`.
 */
export function parseCalibrationData(line: string): JointCalibrationData | null {
  const m = /^\[CAL:([0-9]+) (-?[0-9]+) (-?[0-9]+) ([0-9]+) ([0-9]+)\]$/.exec(line);
  if (!m) return null;
  const joint = wireInt(m[1], [1, 3]),
    offset = wireInt(m[2], JOINT_CAL_RANGE.offset),
    dir = wireInt(m[3], [-1, 1]),
    uspd = wireInt(m[4], JOINT_CAL_RANGE.uspd),
    center = wireInt(m[5], JOINT_CAL_RANGE.center);
  if (joint === null || offset === null || uspd === null || center === null || (dir !== 1 && dir !== -1))
    return null;
  return { joint: joint as 1 | 2 | 3, offset, dir, uspd, center };
}

/** The data line `[PERIOD:ms]` (the answer to `$P` alone): the stream period in ms, or null. */
export function parsePeriodData(line: string): number | null {
  const m = /^\[PERIOD:([0-9]+)\]$/.exec(line);
  return m ? wireInt(m[1], PERIOD_MS) : null;
}

/** Splits `text*XXXX`; null when the CRC is missing or wrong. */
export function checkCrc(line: string): string | null {
  const star = line.lastIndexOf('*');
  if (star < 0) return null;
  const crc = line.slice(star + 1);
  if (!/^[0-9A-F]{4}$/.test(crc)) return null;
  const text = line.slice(0, star);
  return hex4(crc16(text)) === crc ? text : null;
}

/** Parses one line from the firmware (without its line end; a trailing CR is ignored). */
export function parseReply(line: string): Reply {
  const raw = line.endsWith('\r') ? line.slice(0, -1) : line;
  const body = checkCrc(raw);
  if (body === null) return { kind: 'corrupt', line: raw };
  if (body.startsWith(`${FIRMWARE_NAME} `)) return parseBanner(body) ?? { kind: 'unknown', text: body };
  const unknown = { kind: 'unknown', text: body } as const;
  let m = /^ok(?: N([0-9]+))? Q([0-9]+) R([0-9]+)$/.exec(body);
  if (m) {
    const n = wireInt(m[1], WIRE_RANGE.line),
      q = wireInt(m[2], WIRE_RANGE.u8),
      r = wireInt(m[3], WIRE_RANGE.u8);
    if ((m[1] !== undefined && n === null) || q === null || r === null) return unknown;
    return { kind: 'ok', n, q, r };
  }
  m = /^error:([0-9]+)(?: N([0-9]+))? (.*)$/.exec(body);
  if (m) {
    const code = wireInt(m[1], WIRE_RANGE.u8);
    // A transmission error carries the line expected next, a command error the rejected line.
    const n = code === null ? null : wireInt(m[2], isResendCode(code) ? WIRE_RANGE.next : WIRE_RANGE.line);
    if (code === null || (m[2] !== undefined && n === null)) return unknown;
    return { kind: 'error', code, n, text: m[3]!, resend: isResendCode(code) };
  }
  if (body.startsWith('<')) return parseStatus(body) ?? unknown;
  m = /^ALARM:([0-9]+) (.*)$/.exec(body);
  if (m) {
    const code = wireInt(m[1], WIRE_RANGE.u8);
    return code === null ? unknown : { kind: 'alarm', code, text: m[2]! };
  }
  m = /^\[MSG:(.*)\]$/.exec(body);
  if (m) return { kind: 'message', text: m[1]! };
  m = /^\[([A-Z]+):(.*)\]$/.exec(body);
  if (m) return { kind: 'data', tag: m[1]!, text: m[2]! };
  return unknown;
}

/**
 * What the board announced and reported of itself, against which its replies are checked: its
 * queue and receive buffer sizes (the banner's `queue=` and `rx=`, or the defaults), and its joint
 * limits once `$L` has answered (null before: only the range `$L` takes then bounds a command).
 */
export interface BoardBounds {
  readonly queue: number;
  readonly rx: number;
  readonly limits: readonly { readonly min: number; readonly max: number }[] | null;
}

/**
 * The largest measured angle (status `F:`, 0.01 degree, either sign) the firmware's feedback
 * formula (calibration.cpp cal_feedback_angle) can give: theta = offset + dir * u with |offset| at
 * most 18000 and u = 18000 * (adc - lo) / (hi - lo) - 9000, where adc (the filtered reading),
 * lo and hi are ADC counts 0..1023 (each scaled by 16) and hi != lo. The ratio then lies in
 * -1022..1023, so |u| <= 18000 * 1023 - 9000 = 18,405,000 and |theta| <= 18,423,000.
 */
export const FEEDBACK_MAX = 18000 + 18000 * 1023 - 9000;

const deg = (cd: number) => `${(cd / 100).toFixed(2)}°`;

/** A free count (`Q`, `R`) above its size: the message naming it, else null. */
function freeFault(field: string, v: number, size: number, what: 'queue' | 'rx'): string | null {
  if (v <= size) return null;
  const [free, has] =
    what === 'queue' ? ['setpoint slots', 'queue has'] : ['receive-buffer bytes', 'receive buffer has'];
  return `${field}${v}: ${v} free ${free}, but the board’s ${has} ${size} (allowed 0..${size})`;
}

/**
 * Why a status report (CRC-valid, each number within its C type) cannot have come from the board
 * as it announced itself, naming the field, the value and what is allowed; null when it can. The
 * commanded angle (`C:`) is clamped by the firmware to the joint's limits every servo frame, and
 * starts at most START_MARGIN outside them (the soft start); the free counts are at most the sizes
 * the banner gave; the measured angle (`F:`) at most what the feedback formula can give.
 */
export function statusFault(s: StatusReport, b: BoardBounds): string | null {
  const free = freeFault('status Q:', s.q, b.queue, 'queue') ?? freeFault('status R:', s.r, b.rx, 'rx');
  if (free) return free;
  for (let j = 0; j < 3; j++) {
    const lim = b.limits?.[j];
    const [lo, hi] = lim ? [lim.min, lim.max] : JOINT_LIMIT_RANGE;
    const c = s.c[j]!;
    if (c < lo - START_MARGIN || c > hi + START_MARGIN)
      return (
        `status C: joint ${j + 1} commanded at ${c} (${deg(c)}), outside ${lim ? 'the board’s own limits ($L)' : 'any limits the board can have'} ` +
        `${deg(lo)}..${deg(hi)} (allowed ${lo - START_MARGIN}..${hi + START_MARGIN}: ${deg(START_MARGIN)} more while it starts)`
      );
    const f = s.f[j]!;
    if (Math.abs(f) > FEEDBACK_MAX)
      return `status F: joint ${j + 1} measured at ${f} (${deg(f)}), more than the feedback can give (allowed ${-FEEDBACK_MAX}..${FEEDBACK_MAX})`;
  }
  return null;
}

/** Why an `ok` reply cannot have come from the board (its free counts above the sizes), or null. */
export function okFault(r: OkReply, b: BoardBounds): string | null {
  return freeFault('ok Q', r.q, b.queue, 'queue') ?? freeFault('ok R', r.r, b.rx, 'rx');
}
