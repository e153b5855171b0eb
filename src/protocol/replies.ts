/**
 * Parsing what the firmware sends (docs/protocol.md section 3). Every line ends in `*XXXX`, the
 * CRC-16 of the text before it; a line whose CRC is missing or wrong is `corrupt` (line noise) and
 * must be treated as never received.
 */
import { FIRMWARE_NAME, isResendCode } from './constants';
import { crc16, hex4 } from './crc';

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
  const capList = m[4] ? m[4].split(',').filter((c) => c.length > 0) : [];
  const caps: Record<string, string | true> = {};
  for (const c of capList) {
    const eq = c.indexOf('=');
    if (eq > 0) caps[c.slice(0, eq)] = c.slice(eq + 1);
    else caps[c] = true;
  }
  return { kind: 'banner', text, name: m[1], version: m[2]!, protocol: Number(m[3]), capList, caps };
}

const INT = '-?[0-9]+';
const STATUS = new RegExp(
  `^<(Idle|Run|Hold|Stop|Alarm)\\|C:(${INT}),(${INT}),(${INT})\\|F:(${INT}),(${INT}),(${INT})` +
    `\\|P:([01])\\|Q:([0-9]+)\\|R:([0-9]+)\\|N:([0-9]+)\\|E:([01])\\|A:([0-9]+)>$`,
);

function parseStatus(body: string): StatusReport | null {
  const m = STATUS.exec(body);
  if (!m) return null;
  const n = (i: number): number => Number(m[i]);
  return {
    kind: 'status',
    state: m[1] as FirmwareState,
    c: [n(2), n(3), n(4)],
    f: [n(5), n(6), n(7)],
    pen: n(8) === 1 ? 1 : 0,
    q: n(9),
    r: n(10),
    next: n(11),
    enabled: n(12) === 1,
    alarm: n(13),
  };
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
  let m = /^ok(?: N([0-9]+))? Q([0-9]+) R([0-9]+)$/.exec(body);
  if (m) return { kind: 'ok', n: m[1] !== undefined ? Number(m[1]) : null, q: Number(m[2]), r: Number(m[3]) };
  m = /^error:([0-9]+)(?: N([0-9]+))? (.*)$/.exec(body);
  if (m) {
    const code = Number(m[1]);
    return {
      kind: 'error',
      code,
      n: m[2] !== undefined ? Number(m[2]) : null,
      text: m[3]!,
      resend: isResendCode(code),
    };
  }
  if (body.startsWith('<')) return parseStatus(body) ?? { kind: 'unknown', text: body };
  m = /^ALARM:([0-9]+) (.*)$/.exec(body);
  if (m) return { kind: 'alarm', code: Number(m[1]), text: m[2]! };
  m = /^\[MSG:(.*)\]$/.exec(body);
  if (m) return { kind: 'message', text: m[1]! };
  m = /^\[([A-Z]+):(.*)\]$/.exec(body);
  if (m) return { kind: 'data', tag: m[1]!, text: m[2]! };
  return { kind: 'unknown', text: body };
}
