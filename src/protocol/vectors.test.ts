/**
 * The shared vectors (firmware/test/vectors.txt), TypeScript side: the same file the firmware's
 * C++ tests read, so both codecs agree byte for byte.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import {
  clearFault,
  crc16,
  enable,
  getCalibration,
  getLimits,
  info,
  move,
  parseCalibrationData,
  penDown,
  penUp,
  period,
  restoreDefaults,
  save,
  setJointCalibration,
  setpoint,
  type WireCommand,
  feedbackAngle,
  hex4,
  parseLine,
  parseReply,
  pulseTicks,
  REALTIME,
  type ParsedLine,
  type Reply,
  type ServoCalibration,
  commandBody,
  frameLine,
} from './index';

/** The line for a command as the vectors write it: numbered and checked when n is given, plain otherwise. */
const encodeLine = (c: WireCommand, n?: number | null): string =>
  n === undefined || n === null ? commandBody(c) : frameLine(n, commandBody(c));

interface Vector {
  readonly kind: string;
  readonly fields: readonly string[];
  readonly line: number;
}

const path = fileURLToPath(new URL('../../firmware/test/vectors.txt', import.meta.url));
const vectors: Vector[] = readFileSync(path, 'ascii')
  .split('\n')
  .map((text, i) => ({ text, line: i + 1 }))
  .filter(({ text }) => text.length > 0 && !text.startsWith('#'))
  .map(({ text, line }) => {
    const [kind, ...fields] = text.split('\t');
    return { kind: kind!, fields, line };
  });

const of = (kind: string): Vector[] => vectors.filter((v) => v.kind === kind);

/** The canonical parse of the vectors file: "n=12 S 9000 -4500 3000 1" or "error=21". */
function canonicalParse(p: ParsedLine): string {
  if (!p.ok) return `error=${p.code}`;
  return [`n=${p.n ?? '-'}`, p.command.word, ...p.command.args.map(String)].join(' ');
}

/** The canonical reply of the vectors file (see its header). */
function canonicalReply(r: Reply): string {
  switch (r.kind) {
    case 'banner':
      return `banner name=${r.name} version=${r.version} proto=${r.protocol} caps=${r.capList.join(',')}`;
    case 'ok':
      return `ok n=${r.n ?? '-'} q=${r.q} r=${r.r}`;
    case 'error':
      return `error code=${r.code} n=${r.n ?? '-'} class=${r.resend ? 'resend' : 'command'} text=${r.text}`;
    case 'status':
      return (
        `status state=${r.state} c=${r.c.join(',')} f=${r.f.join(',')} p=${r.pen} q=${r.q} r=${r.r} ` +
        `n=${r.next} e=${r.enabled ? 1 : 0} a=${r.alarm}`
      );
    case 'alarm':
      return `alarm code=${r.code} text=${r.text}`;
    case 'message':
      return `msg text=${r.text}`;
    case 'data':
      return `data tag=${r.tag} text=${r.text}`;
    case 'corrupt':
    case 'unknown':
      return 'invalid';
  }
}

describe('shared protocol vectors', () => {
  it('has every kind of record', () => {
    expect(of('crc').length).toBeGreaterThanOrEqual(3);
    expect(of('encode').length + of('parse').length).toBeGreaterThanOrEqual(40);
    expect(of('<').length).toBeGreaterThanOrEqual(80);
  });

  it.each(of('crc').map((v) => [v.line, v.fields[0]!, v.fields[1]!] as const))(
    'line %i: crc16(%j) = %s',
    (_line, text, want) => {
      expect(hex4(crc16(text))).toBe(want);
    },
  );

  it.each([...of('parse'), ...of('encode')].map((v) => [v.line, v.fields[0]!, v.fields[1]!] as const))(
    'line %i: parses %j as %s',
    (_line, raw, want) => {
      expect(canonicalParse(parseLine(raw))).toBe(want);
    },
  );

  it.each(of('encode').map((v) => [v.line, v.fields[0]!] as const))(
    'line %i: encodes %j byte for byte',
    (_line, raw) => {
      const p = parseLine(raw);
      if (!p.ok) throw new Error(`vector does not parse: error ${p.code}`);
      expect(encodeLine(p.command, p.n)).toBe(raw);
    },
  );

  it.each([...of('reply'), ...of('<')].map((v) => [v.line, v.fields[0]!, v.fields[1]!] as const))(
    'line %i: reads %j',
    (_line, raw, want) => {
      expect(canonicalReply(parseReply(raw))).toBe(want);
    },
  );

  it('every builder the page sends with writes an encode vector byte for byte', () => {
    // The lines the page sends come from these builders (src/link, the Connection methods), so the
    // vectors the firmware's tests read check the codec the page uses.
    const built: [WireCommand, number][] = [
      [setpoint([9000, -4500, 3000], 1), 12],
      [info(), 0],
      [period(10), 1],
      [setpoint([12345, -6789, 150], 0, 40), 3],
      [move([9000, -9000, 9000]), 4],
      [move([9000, -9000, 9000], 3000), 5],
      [penUp(), 6],
      [penDown(), 7],
      [enable(true), 8],
      [enable(false), 9],
      [clearFault(), 10],
      [getCalibration(), 11],
      [setJointCalibration(2, { offset: -9000, dir: -1, uspd: 1000, center: 1500 }), 12],
      [getLimits(), 16],
      [save(), 18],
      [restoreDefaults(), 19],
      [period(), 999_999_999],
    ];
    const encoded = new Set(of('encode').map((v) => v.fields[0]!));
    for (const [c, n] of built) expect(encoded, encodeLine(c, n)).toContain(encodeLine(c, n));
  });

  it('every joint calibration line of the vectors reads as the numbers it holds', () => {
    const cal = [...of('reply'), ...of('<')].filter((v) => /^\[CAL:[123] /.test(v.fields[0]!));
    expect(cal.length).toBeGreaterThanOrEqual(4);
    for (const v of cal) {
      const text = v.fields[0]!.replace(/\*[0-9A-F]{4}$/, '');
      const [j, offset, dir, uspd, center] = /^\[CAL:(.*)\]$/.exec(text)![1]!.split(' ').map(Number);
      expect(parseCalibrationData(text), `line ${v.line}`).toEqual({ joint: j, offset, dir, uspd, center });
    }
  });

  it('session lines the host sends parse the same as the firmware took them', () => {
    // Every '>' line of a session either parses or is one of the damaged lines the session
    // expects an error for; a parse result must encode back to the same bytes when canonical.
    let parsed = 0;
    for (const v of of('>')) {
      const p = parseLine(v.fields[0]!);
      if (p.ok && p.n !== null) {
        expect(encodeLine(p.command, p.n), `line ${v.line}`).toBe(v.fields[0]);
        parsed++;
      }
    }
    expect(parsed).toBeGreaterThan(20);
  });

  it('real-time bytes: every rt record is one of REALTIME, and each of REALTIME is exercised', () => {
    // A printable byte as itself, a control byte as 0xHH (the cancel byte, 0x18).
    const bytes = of('rt').map((v) => {
      const f = v.fields[0]!;
      return /^0x[0-9a-f]{2}$/i.test(f) ? String.fromCharCode(parseInt(f.slice(2), 16)) : f;
    });
    const known: string[] = Object.values(REALTIME);
    for (const b of bytes) expect(known).toContain(b);
    for (const k of known) expect(bytes).toContain(k);
    expect(REALTIME.cancel).toBe('\x18');
  });

  it.each(of('pulse').map((v) => [v.line, v.fields[0]!, Number(v.fields[1]), Number(v.fields[2])] as const))(
    'line %i: calibration %s drives theta %i as %i ticks',
    (_line, spec, theta, ticks) => {
      const [offset, dir, uspd, center, table] = spec.split(' ');
      const cal: ServoCalibration = {
        offset: Number(offset),
        dir: Number(dir) as 1 | -1,
        uspd: Number(uspd),
        center: Number(center),
        corr: table!.split(',').map(Number),
        fbLo: 102,
        fbHi: 921,
      };
      expect(pulseTicks(cal, theta)).toBe(ticks);
    },
  );

  it.each(
    of('feedback').map((v) => [v.line, v.fields[0]!, Number(v.fields[1]), Number(v.fields[2])] as const),
  )('line %i: feedback %s reads ADC x16 %i as theta %i', (_line, spec, adcX16, theta) => {
    const [offset, dir, lo, hi] = spec.split(' ').map(Number);
    const cal: ServoCalibration = {
      offset: offset!,
      dir: dir as 1 | -1,
      uspd: 1000,
      center: 1500,
      corr: [0, 0, 0, 0, 0, 0, 0],
      fbLo: lo!,
      fbHi: hi!,
    };
    expect(feedbackAngle(cal, adcX16)).toBe(theta);
  });
});
