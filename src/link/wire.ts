/**
 * The host's view of the wire protocol (docs/protocol.md): framing of outgoing lines and parsing
 * of every reply the firmware sends, as plain data.
 *
 * This is the link's small adapter over the protocol codec. The shared codec (src/protocol) is
 * written by the firmware's side; until the link imports it, this file implements the same
 * document sections it needs: 2 (N<n> ... *CRC-16/CCITT-FALSE), 3 (replies) and 3.4 (status).
 */

/** CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no xor) of the bytes of an ASCII string. */
export function crc16(text: string): number {
  let c = 0xffff;
  for (let i = 0; i < text.length; i++) {
    c ^= (text.charCodeAt(i) & 0xff) << 8;
    for (let b = 0; b < 8; b++) c = c & 0x8000 ? ((c << 1) ^ 0x1021) & 0xffff : (c << 1) & 0xffff;
  }
  return c;
}

export const hex4 = (v: number): string => v.toString(16).toUpperCase().padStart(4, '0');

/** `N<n> <body>*<crc>` without the line end. */
export function frameLine(n: number, body: string): string {
  const head = `N${n} ${body}`;
  return `${head}*${hex4(crc16(head))}`;
}

/** Transmission errors (1..9) mean "resend from N"; command errors (20+) are final. */
export const isResendCode = (code: number): boolean => code >= 1 && code <= 9;

export type FirmwareState = 'Idle' | 'Run' | 'Hold' | 'Stop' | 'Alarm';

export interface Banner {
  readonly kind: 'banner';
  readonly text: string;
  readonly name: string;
  readonly version: string;
  readonly protocol: number;
  /** Capabilities: `key=value` sizes as strings, bare words as true. */
  readonly caps: Readonly<Record<string, string | true>>;
  readonly capList: readonly string[];
}

export interface StatusReport {
  readonly kind: 'status';
  readonly state: FirmwareState;
  /** Commanded and measured joint angles, 0.01 degree. */
  readonly c: readonly [number, number, number];
  readonly f: readonly [number, number, number];
  readonly pen: 0 | 1;
  readonly q: number;
  readonly r: number;
  readonly next: number;
  readonly enabled: boolean;
  readonly alarm: number;
}

export type Reply =
  | Banner
  | { readonly kind: 'ok'; readonly n: number | null; readonly q: number | null; readonly r: number | null }
  | {
      readonly kind: 'error';
      readonly code: number;
      readonly n: number | null;
      readonly text: string;
      readonly resend: boolean;
    }
  | StatusReport
  | { readonly kind: 'alarm'; readonly code: number; readonly text: string }
  | { readonly kind: 'message'; readonly text: string }
  | { readonly kind: 'data'; readonly tag: string; readonly text: string }
  /** A line whose CRC is missing or wrong (line noise, or not our firmware): treat as not received. */
  | { readonly kind: 'corrupt'; readonly line: string }
  | { readonly kind: 'unknown'; readonly text: string };

/** Parses a banner text (without CRC), e.g. from `[INFO:...]`. */
export function parseBanner(text: string): Banner | null {
  const m = /^(\S+) (\S+) proto:(\d+)(?: caps:(\S*))?/.exec(text);
  if (!m || m[1] !== 'Arm3R') return null;
  const capList = m[4] ? m[4].split(',').filter(Boolean) : [];
  const caps: Record<string, string | true> = {};
  for (const c of capList) {
    const eq = c.indexOf('=');
    if (eq > 0) caps[c.slice(0, eq)] = c.slice(eq + 1);
    else caps[c] = true;
  }
  return { kind: 'banner', text, name: m[1], version: m[2]!, protocol: Number(m[3]), caps, capList };
}

const STATES: readonly string[] = ['Idle', 'Run', 'Hold', 'Stop', 'Alarm'];

function parseStatus(body: string): StatusReport | null {
  const m = /^<([A-Za-z]+)((?:\|[A-Z]:[-0-9,]*)*)>$/.exec(body);
  if (!m || !STATES.includes(m[1]!)) return null;
  const fields: Record<string, number[]> = {};
  for (const part of m[2]!.split('|').slice(1)) {
    const nums = part.slice(2).split(',').map(Number);
    if (nums.some((v) => !Number.isInteger(v))) return null;
    fields[part[0]!] = nums;
  }
  const three = (k: string): [number, number, number] | null => {
    const v = fields[k];
    return v && v.length === 3 ? [v[0]!, v[1]!, v[2]!] : null;
  };
  const one = (k: string): number | null => (fields[k]?.length === 1 ? fields[k]![0]! : null);
  const c = three('C');
  const f = three('F') ?? c;
  if (!c || !f) return null;
  return {
    kind: 'status',
    state: m[1] as FirmwareState,
    c,
    f,
    pen: one('P') === 1 ? 1 : 0,
    q: one('Q') ?? 0,
    r: one('R') ?? 0,
    next: one('N') ?? 0,
    enabled: one('E') !== 0,
    alarm: one('A') ?? 0,
  };
}

/** Parses one received line (without its line end). */
export function parseReply(line: string): Reply {
  const star = line.lastIndexOf('*');
  if (
    star < 0 ||
    !/^[0-9A-F]{4}$/.test(line.slice(star + 1)) ||
    hex4(crc16(line.slice(0, star))) !== line.slice(star + 1)
  )
    return { kind: 'corrupt', line };
  const body = line.slice(0, star);
  if (body.startsWith('Arm3R ')) return parseBanner(body) ?? { kind: 'unknown', text: body };
  let m = /^ok(?: N(\d+))?(?: Q(\d+))?(?: R(\d+))?$/.exec(body);
  if (m)
    return {
      kind: 'ok',
      n: m[1] !== undefined ? Number(m[1]) : null,
      q: m[2] !== undefined ? Number(m[2]) : null,
      r: m[3] !== undefined ? Number(m[3]) : null,
    };
  m = /^error:(\d+)(?: N(\d+))?(?: (.*))?$/.exec(body);
  if (m) {
    const code = Number(m[1]);
    return {
      kind: 'error',
      code,
      n: m[2] !== undefined ? Number(m[2]) : null,
      text: m[3] ?? '',
      resend: isResendCode(code),
    };
  }
  if (body.startsWith('<')) return parseStatus(body) ?? { kind: 'unknown', text: body };
  m = /^ALARM:(\d+) ?(.*)$/.exec(body);
  if (m) return { kind: 'alarm', code: Number(m[1]), text: m[2]! };
  m = /^\[MSG:(.*)\]$/.exec(body);
  if (m) return { kind: 'message', text: m[1]! };
  m = /^\[([A-Z]+):(.*)\]$/.exec(body);
  if (m) return { kind: 'data', tag: m[1]!, text: m[2]! };
  return { kind: 'unknown', text: body };
}
