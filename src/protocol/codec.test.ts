import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  DEFAULT_CALIBRATION,
  FEEDBACK_MAX,
  centidegToRad,
  feedbackAngle,
  okFault,
  statusFault,
  pulseUs,
  crc16,
  frameLine,
  hex4,
  move,
  parseLine,
  capSize,
  parseBanner,
  parseCalibrationData,
  parseLimitData,
  setJointCalibration,
  parsePeriodData,
  parseReply,
  radToCentideg,
  setpoint,
  withCrc,
  type Centideg3,
  type WireCommand,
  commandBody,
} from './index';

/** The line for a command as the vectors write it: numbered and checked when n is given, plain otherwise. */
const encodeLine = (c: WireCommand, n?: number | null): string =>
  n === undefined || n === null ? commandBody(c) : frameLine(n, commandBody(c));

const angle = fc.integer({ min: -18000, max: 18000 });
const angles: fc.Arbitrary<Centideg3> = fc.tuple(angle, angle, angle);
const lineNumber = fc.integer({ min: 0, max: 999_999_999 });
const command: fc.Arbitrary<WireCommand> = fc.oneof(
  fc
    .tuple(angles, fc.boolean(), fc.option(fc.integer({ min: 1, max: 60000 }), { nil: undefined }))
    .map(([a, p, ms]) => setpoint(a, p, ms)),
  fc
    .tuple(angles, fc.option(fc.integer({ min: 1000, max: 60000 }), { nil: undefined }))
    .map(([a, s]) => move(a, s)),
);

/** Bitwise reference CRC over bytes, written independently of crc.ts (MSB first, poly 0x1021). */
function referenceCrc(bytes: readonly number[]): number {
  let reg = 0xffff;
  for (const byte of bytes) {
    for (let bit = 7; bit >= 0; bit--) {
      const top = ((reg >> 15) ^ (byte >> bit)) & 1;
      reg = ((reg << 1) & 0xffff) ^ (top ? 0x1021 : 0);
    }
  }
  return reg;
}

describe('crc16', () => {
  it('matches a bit-by-bit reference on any ASCII text', () => {
    fc.assert(
      fc.property(
        fc.string({ unit: fc.integer({ min: 0, max: 127 }).map((c) => String.fromCharCode(c)) }),
        (s) => {
          expect(crc16(s)).toBe(referenceCrc([...s].map((c) => c.charCodeAt(0))));
        },
      ),
    );
  });
});

describe('command lines', () => {
  it('encode then parse gives the same command, number and bytes', () => {
    fc.assert(
      fc.property(command, lineNumber, (c, n) => {
        const line = encodeLine(c, n);
        const p = parseLine(line);
        expect(p.ok).toBe(true);
        if (!p.ok) return;
        expect(p.n).toBe(n);
        expect(p.checked).toBe(true);
        expect(p.command).toEqual(c);
        expect(encodeLine(p.command, p.n)).toBe(line);
      }),
    );
  });

  it('every single-character change of a numbered line is rejected', () => {
    const printable = fc.integer({ min: 0x20, max: 0x7e }).map((c) => String.fromCharCode(c));
    fc.assert(
      fc.property(command, lineNumber, fc.nat(), printable, (c, n, at, ch) => {
        const line = encodeLine(c, n);
        const i = at % line.length;
        fc.pre(line[i] !== ch);
        const damaged = line.slice(0, i) + ch + line.slice(i + 1);
        expect(parseLine(damaged).ok).toBe(false);
      }),
    );
  });

  it('a numbered line split in two by a stray line end never yields a numbered line', () => {
    // The second half can be a valid plain command (a CRC ending in "D" leaves "D", pen down):
    // after N0 the firmware rejects every unnumbered line (error 7), so neither half executes.
    fc.assert(
      fc.property(command, lineNumber, fc.nat(), (c, n, at) => {
        const line = encodeLine(c, n);
        const i = 1 + (at % (line.length - 1));
        expect(parseLine(line.slice(0, i)).ok).toBe(false);
        const tail = parseLine(line.slice(i));
        expect(tail.ok && tail.n !== null).toBe(false);
      }),
    );
    const p = parseLine('D');
    expect(p.ok && p.n === null).toBe(true);
  });

  it('parseLine never throws, whatever arrives', () => {
    fc.assert(
      fc.property(fc.string({ maxLength: 120 }), (s) => {
        const p = parseLine(s);
        if (p.ok) expect(p.command.args.length).toBeLessThanOrEqual(8);
        else expect(p.code).toBeGreaterThan(0);
      }),
    );
  });

  it('rejects values that are not wire integers, saying what is allowed', () => {
    expect(() => setpoint([9000.5, 0, 0], false)).toThrow(/angle 1 \(0.01 deg\) must be an integer/);
    expect(() => setpoint([0, 0, 0], true, 0)).toThrow(/ms must be an integer in 1..60000, got 0/);
    expect(() => move([0, Number.NaN, 0])).toThrow(/angle 2/);
    expect(() => frameLine(-1, 'U')).toThrow(/line number must be an integer in 0..999999999/);
  });
});

describe('replies', () => {
  it('parseReply never throws and needs a valid CRC', () => {
    fc.assert(
      fc.property(fc.string({ maxLength: 120 }), (s) => {
        const r = parseReply(s);
        const framed = parseReply(withCrc(s.replace(/[\r\n]/g, '')));
        expect(r.kind === 'corrupt' || s.includes('*')).toBe(true);
        expect(framed.kind).not.toBe('corrupt');
      }),
    );
  });

  it('reads an ok whatever its numbers', () => {
    fc.assert(
      fc.property(fc.option(lineNumber, { nil: null }), fc.nat(32), fc.nat(128), (n, q, r) => {
        const text = `ok${n === null ? '' : ` N${n}`} Q${q} R${r}`;
        expect(parseReply(withCrc(text))).toEqual({ kind: 'ok', n, q, r });
      }),
    );
  });

  it('any single-character change of a reply makes it corrupt', () => {
    const printable = fc.integer({ min: 0x20, max: 0x7e }).map((c) => String.fromCharCode(c));
    fc.assert(
      fc.property(angles, fc.nat(), printable, (c, at, ch) => {
        const line = withCrc(`<Run|C:${c.join(',')}|F:${c.join(',')}|P:0|Q:3|R:100|N:7|E:1|A:0>`);
        const i = at % line.length;
        fc.pre(line[i] !== ch);
        expect(parseReply(line.slice(0, i) + ch + line.slice(i + 1)).kind).toBe('corrupt');
      }),
    );
  });

  it('bounds every number as the firmware types it: a reply is in range or unknown, never 1e23 or Infinity', () => {
    // Any decimal field, including 400 digits: a value inside the field's C type comes back as
    // itself; anything else makes the whole line unknown.
    const digits = fc.oneof(
      fc.integer({ min: -300, max: 300 }).map(String),
      fc.constantFrom('999999999', '1000000000', '2147483647', '-2147483648', '2147483648', '4294967296'),
      fc.bigInt({ min: -(2n ** 40n), max: 2n ** 40n }).map(String),
      fc.integer({ min: 11, max: 400 }).map((n) => '9'.repeat(n)),
    );
    const inRange = (v: string, lo: number, hi: number) => /^-?\d{1,10}$/.test(v) && +v >= lo && +v <= hi;
    fc.assert(
      fc.property(digits, digits, digits, (a, b, c) => {
        const ok = parseReply(
          withCrc(`ok N${a.replace('-', '')} Q${b.replace('-', '')} R${c.replace('-', '')}`),
        );
        const want =
          inRange(a.replace('-', ''), 0, 999_999_999) &&
          inRange(b.replace('-', ''), 0, 255) &&
          inRange(c.replace('-', ''), 0, 255);
        expect(ok.kind).toBe(want ? 'ok' : 'unknown');
        const st = parseReply(withCrc(`<Run|C:${a},${b},0|F:0,0,${c}|P:0|Q:3|R:100|N:7|E:1|A:0>`));
        const i32 = (v: string) => inRange(v, -(2 ** 31), 2 ** 31 - 1);
        expect(st.kind).toBe(i32(a) && i32(b) && i32(c) ? 'status' : 'unknown');
        if (st.kind === 'status')
          for (const v of [...st.c, ...st.f]) expect(Number.isSafeInteger(v)).toBe(true);
        const al = parseReply(withCrc(`ALARM:${a.replace('-', '')} x`));
        expect(al.kind).toBe(inRange(a.replace('-', ''), 0, 255) ? 'alarm' : 'unknown');
      }),
    );
  });

  it('trusts banner sizes and stored limits only within their firmware types', () => {
    const banner = (caps: string) => parseBanner(`Arm3R 0.1.0 proto:1 caps:${caps}`);
    expect(capSize(banner('rx=128,queue=32'), 'rx', 32, 255)).toBe(128);
    expect(capSize(banner('rx=99999999999999999999999'), 'rx', 32, 255)).toBeNull();
    expect(capSize(banner('rx=1e3'), 'rx', 32, 255)).toBeNull();
    expect(capSize(banner('rx=-64'), 'rx', 32, 255)).toBeNull();
    expect(capSize(banner('rx'), 'rx', 32, 255)).toBeNull();
    expect(capSize(null, 'rx', 32, 255)).toBeNull();
    expect(parseLimitData('[LIM:2 -12000 0 35300]')).toEqual({ joint: 2, min: -12000, max: 0, vmax: 35300 });
    expect(parseLimitData('[LIM:2 -99999999999999999999 0 35300]')).toBeNull();
    expect(parseLimitData('[LIM:2 -12000 0 65536]')).toBeNull();
    expect(parseLimitData('[LIM:4 0 1 1]')).toBeNull();
    expect(parseLimitData('[LIM:1 10 -10 1]')).toBeNull();
    expect(parseCalibrationData('[CAL:2 -9000 -1 1000 1500]')).toEqual({
      joint: 2,
      offset: -9000,
      dir: -1,
      uspd: 1000,
      center: 1500,
    });
    expect(parseCalibrationData('[CAL:4 1100 1900 300]')).toBeNull(); // the pen's line
    expect(parseCalibrationData('[CAL:1 18001 1 1000 1500]')).toBeNull(); // offset beyond what $C takes
    expect(parseCalibrationData('[CAL:1 9000 0 1000 1500]')).toBeNull(); // dir is 1 or -1
    expect(parseCalibrationData('[CAL:1 9000 1 99999999999999999999 1500]')).toBeNull();
    expect(parseCalibrationData('[CAL:1 9000 1 1000 2001]')).toBeNull();
    expect(parseCalibrationData('[LIM:1 0 18000 20000]')).toBeNull();
    expect(() => setJointCalibration(1, { offset: 18001, dir: 1, uspd: 1000, center: 1500 })).toThrow(
      /offset \(0.01 deg\) must be an integer in -18000..18000, got 18001/,
    );
    expect(parsePeriodData('[PERIOD:20]')).toBe(20);
    expect(parsePeriodData('[PERIOD:1000]')).toBe(1000);
    expect(parsePeriodData('[PERIOD:4]')).toBeNull(); // below the 5 ms $P takes
    expect(parsePeriodData('[PERIOD:1001]')).toBeNull();
    expect(parsePeriodData('[PERIOD:99999999999999999999]')).toBeNull();
    expect(parsePeriodData('[PERIOD:-20]')).toBeNull();
    expect(parsePeriodData('[LIM:1 0 18000 20000]')).toBeNull();
  });

  it('ignores a trailing CR', () => {
    expect(parseReply(`${withCrc('ok Q32 R128')}\r`)).toEqual({ kind: 'ok', n: null, q: 32, r: 128 });
    expect(hex4(0x1a)).toBe('001A');
  });
});

describe('units', () => {
  it('radians to 0.01 degree and back is within half a unit', () => {
    fc.assert(
      fc.property(fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }), (rad) => {
        const cd = radToCentideg(rad);
        expect(Number.isInteger(cd)).toBe(true);
        expect(Math.abs(centidegToRad(cd) - rad)).toBeLessThanOrEqual((0.5 * Math.PI) / 18000 + 1e-12);
      }),
    );
    expect(Object.is(radToCentideg(-1e-9), 0)).toBe(true);
  });
});

describe('calibration', () => {
  it('default pulses are 600 + 10 us per servo degree, to the half-microsecond tick', () => {
    fc.assert(
      fc.property(fc.integer({ min: 0, max: 2 }), fc.integer({ min: -18000, max: 18000 }), (j, theta) => {
        const c = DEFAULT_CALIBRATION[j]!;
        const servoDeg = 90 + (c.dir * (theta - c.offset)) / 100;
        const exact = Math.min(2500, Math.max(500, 600 + 10 * servoDeg));
        expect(Math.abs(pulseUs(c, theta) - exact)).toBeLessThanOrEqual(0.25);
      }),
    );
  });

  it('pulses are monotonic in the joint angle, in the servo direction', () => {
    fc.assert(
      fc.property(fc.integer({ min: -18000, max: 17999 }), (theta) => {
        const [j1, j2] = DEFAULT_CALIBRATION;
        expect(pulseUs(j1!, theta + 1)).toBeGreaterThanOrEqual(pulseUs(j1!, theta));
        expect(pulseUs(j2!, theta + 1)).toBeLessThanOrEqual(pulseUs(j2!, theta));
      }),
    );
  });
});

describe('impossible reports (docs/protocol.md 3.8)', () => {
  const status = (c: string, f: string, q = 32, r = 128) => {
    const body = `<Idle|C:${c}|F:${f}|P:0|Q:${q}|R:${r}|N:5|E:1|A:0>`;
    const rep = parseReply(withCrc(body));
    if (rep.kind !== 'status') throw new Error(`not a status: ${body}`);
    return rep;
  };
  const bounds = { queue: 32, rx: 128, limits: null };
  const limits = [
    { min: 0, max: 18000 },
    { min: -12000, max: 0 },
    { min: 0, max: 15000 },
  ];

  it('bounds the measured angle by what the feedback formula can give, at its extremes', () => {
    // The widest the firmware computes: offset +-180 deg, a pot span of one count, the far end.
    const c = { ...DEFAULT_CALIBRATION[0]!, offset: 18000, fbLo: 0, fbHi: 1 };
    expect(feedbackAngle(c, 1023 * 16)).toBe(FEEDBACK_MAX);
    expect(feedbackAngle({ ...c, offset: -18000, fbLo: 1, fbHi: 0 }, 1023 * 16)).toBe(-FEEDBACK_MAX);
    expect(feedbackAngle({ ...c, dir: -1, fbLo: 1, fbHi: 0 }, 1023 * 16)).toBe(FEEDBACK_MAX);
    expect(statusFault(status('9000,-9000,9000', `${FEEDBACK_MAX},0,0`), bounds)).toBeNull();
    expect(statusFault(status('9000,-9000,9000', `0,${-FEEDBACK_MAX - 1},0`), bounds)).toMatch(
      /^status F: joint 2 measured at -18423001 /,
    );
  });

  it('bounds the commanded angle by the limits (10 degrees more for the soft start), the counts by the sizes', () => {
    expect(statusFault(status('19000,-19000,-19000', '0,0,0'), bounds)).toBeNull();
    expect(statusFault(status('19001,0,0', '0,0,0'), bounds)).toMatch(
      /^status C: joint 1 commanded at 19001 /,
    );
    const known = { ...bounds, limits };
    expect(statusFault(status('-1000,1000,16000', '0,0,0'), known)).toBeNull();
    expect(statusFault(status('0,0,16001', '0,0,0'), known)).toMatch(
      /^status C: joint 3 commanded at 16001 \(160\.01°\), outside the board’s own limits \(\$L\) 0\.00°\.\.150\.00° \(allowed -1000\.\.16000/,
    );
    expect(statusFault(status('0,0,0', '0,0,0', 33), bounds)).toMatch(/^status Q:33: 33 free setpoint slots/);
    expect(statusFault(status('0,0,0', '0,0,0', 32, 129), bounds)).toMatch(
      /^status R:129: 129 free receive-buffer/,
    );
    expect(okFault({ kind: 'ok', n: 1, q: 32, r: 128 }, bounds)).toBeNull();
    expect(okFault({ kind: 'ok', n: 1, q: 0, r: 200 }, { ...bounds, rx: 64 })).toMatch(
      /^ok R200: .* has 64 \(allowed 0\.\.64\)/,
    );
  });
});
