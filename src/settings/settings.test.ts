import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { PAPER, PAPER_PEN_HOLDER, deg } from '../arm';
import type { ArmModel, JointVector, Pose } from '../arm';
import { PAGE_PERIOD_S } from '../app/move';
import {
  DEFAULT_SETTINGS,
  MAX_FRAGMENT_CHARS,
  MAX_SETTINGS_CHARS,
  STORAGE_KEY,
  decodeShareFragment,
  defaultMove,
  encodeShareFragment,
  isShareFragment,
  loadSettings,
  saveSettings,
  settingsFromJson,
  settingsToJson,
  type KeyValueStore,
  type SavedMove,
  type Settings,
} from './index';

// ---------------------------------------------------------------------------------------------
// Generators: every settings value the page can hold.

const NAME_CHARS = [
  ...'abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 ._()/+-',
  'é',
  'ß',
  '数',
];
const nameArb = fc
  .array(fc.constantFrom(...NAME_CHARS), { minLength: 1, maxLength: 40 })
  .map((cs) => cs.join('').trim())
  .filter((s) => s.length > 0);

const finite = (min: number, max: number) => fc.double({ min, max, noNaN: true, noDefaultInfinity: true });
const vec3 = (a: fc.Arbitrary<number>) => fc.tuple(a, a, a) as fc.Arbitrary<JointVector>;

const rangeArb = fc
  .tuple(finite(-360, 359), finite(0.001, 1), finite(0, 1))
  .map(([lo, frac, h]) => {
    const hi = Math.min(360, lo + frac * (360 - lo));
    const home = lo + h * (hi - lo);
    return { lo: deg(lo), hi: deg(hi), home: deg(home) };
  })
  .filter((r) => r.lo < r.hi);

const customArmArb: fc.Arbitrary<ArmModel> = fc
  .record({
    name: nameArb,
    links: vec3(finite(0.01, 200)),
    ranges: fc.tuple(rangeArb, rangeArb, rangeArb),
    maxSpeed: vec3(finite(0.01, deg(3600))),
    maxAccel: vec3(finite(0.01, deg(36000))),
  })
  .map(({ name, links, ranges, maxSpeed, maxAccel }) => ({
    name,
    links,
    limits: [
      [ranges[0].lo, ranges[0].hi],
      [ranges[1].lo, ranges[1].hi],
      [ranges[2].lo, ranges[2].hi],
    ] as const,
    maxSpeed,
    maxAccel,
    home: [ranges[0].home, ranges[1].home, ranges[2].home] as const,
  }));

const poseArb: fc.Arbitrary<Pose> = fc.record({
  x: finite(-1000, 1000),
  y: finite(-1000, 1000),
  phi: finite(deg(-360), deg(360)),
});

const optVec = (maxDeg: number) => fc.option(vec3(finite(deg(-maxDeg), deg(maxDeg))), { nil: null });
/** A boundary condition: 3 numbers, often all zero (at rest: the document writes null). */
const bcVec = (maxDeg: number) => optVec(maxDeg).map((v) => v ?? ([0, 0, 0] as JointVector));

const moveArb: fc.Arbitrary<SavedMove> = fc
  .record({
    start: optVec(360),
    target: poseArb,
    elbow: fc.constantFrom('nearest', 'up', 'down'),
    profile: fc.constantFrom('cubic', 'quintic', 'lspb'),
    space: fc.constantFrom('joint', 'cartesian'),
    duration: fc.oneof(fc.constant('auto' as const), finite(0.02, 300)),
    lspbV: fc.option(finite(0.001, 17), { nil: null }),
    qd0: bcVec(3600),
    qdf: bcVec(3600),
    qdd0: bcVec(36000),
    qddf: bcVec(36000),
    periodS: fc.constant(PAGE_PERIOD_S),
    vias: fc.array(poseArb, { maxLength: 32 }),
    throughVias: fc.boolean(),
  })
  .map((m) => ({ ...m, throughVias: m.throughVias && m.vias.length > 0 }));

const settingsArb: fc.Arbitrary<Settings> = fc
  .record({
    arm: fc.oneof(fc.constant(PAPER), fc.constant(PAPER_PEN_HOLDER), customArmArb),
    move: fc.option(moveArb, { nil: null }),
  })
  .map(({ arm, move }) => ({
    preset: arm === PAPER ? 'paper' : arm === PAPER_PEN_HOLDER ? 'paper-pen-holder' : null,
    arm,
    move,
  }));

/** Equal up to writing degrees with 12 significant digits (and the degrees <-> radians trip). */
function close(a: unknown, b: unknown, path = ''): void {
  if (typeof a === 'number' && typeof b === 'number') {
    const tol = 1e-10 * Math.max(1, Math.abs(a));
    if (!(Math.abs(a - b) <= tol)) expect.fail(`${path}: ${a} != ${b}`);
    return;
  }
  if (Array.isArray(a) && Array.isArray(b)) {
    expect(b.length, path).toBe(a.length);
    a.forEach((v, i) => close(v, b[i], `${path}[${i}]`));
    return;
  }
  if (a && b && typeof a === 'object' && typeof b === 'object') {
    expect(Object.keys(b).sort(), path).toEqual(Object.keys(a).sort());
    for (const k of Object.keys(a)) close((a as never)[k], (b as never)[k], `${path}.${k}`);
    return;
  }
  expect(b, path).toBe(a);
}

const sample: Settings = {
  preset: 'paper',
  arm: PAPER,
  move: { ...defaultMove({ x: 12, y: 10, phi: deg(90) }, [0, 0, 0]), duration: 3 },
};

// ---------------------------------------------------------------------------------------------

describe('settings JSON', () => {
  it('writes the UI units with the unit in every field name', () => {
    const doc = JSON.parse(settingsToJson(sample));
    expect(doc).toMatchObject({
      format: 'arm3r-settings',
      version: 1,
      arm: { preset: 'paper' },
      move: {
        target: { xCm: 12, yCm: 10, phiDeg: 90 },
        startDeg: [0, 0, 0],
        durationS: 3,
        profile: 'quintic',
      },
    });
  });

  it('writes a custom arm in full, in cm and degrees', () => {
    const arm = { ...PAPER, name: 'Bench arm', links: [12, 9, 2] as const };
    const doc = JSON.parse(settingsToJson({ preset: null, arm, move: null }));
    expect(doc.arm.linksCm).toEqual([12, 9, 2]);
    expect(doc.arm.limitsDeg[1][0]).toBeCloseTo(-120, 12);
    expect(doc.arm.maxSpeedDegPerS[0]).toBeCloseTo(60 / 0.17, 9);
  });

  it('round-trips every valid settings value', () => {
    fc.assert(
      fc.property(settingsArb, (s) => {
        const r = settingsFromJson(settingsToJson(s));
        if (!r.ok) expect.fail(r.errors.join('\n'));
        close(s, r.settings);
        if (s.preset) expect(r.settings.arm).toBe(s.arm); // the preset's own object, not a copy
      }),
      { numRuns: 300 },
    );
  });

  it('fills the defaults of missing optional move fields', () => {
    const r = settingsFromJson(
      JSON.stringify({
        format: 'arm3r-settings',
        version: 1,
        arm: { preset: 'paper-pen-holder' },
        move: { target: { xCm: 16, yCm: 10, phiDeg: 45 } },
      }),
    );
    expect(r.ok && r.settings.move).toEqual(defaultMove({ x: 16, y: 10, phi: deg(45) }));
    expect(r.ok && r.settings.arm).toBe(PAPER_PEN_HOLDER);
  });

  const base = JSON.parse(settingsToJson(sample));
  const withMove = (patch: object) => JSON.stringify({ ...base, move: { ...base.move, ...patch } });
  const withArm = (arm: unknown) => JSON.stringify({ ...base, arm });
  const customDoc = JSON.parse(
    settingsToJson({ preset: null, arm: { ...PAPER, name: 'Mine' }, move: null }),
  ).arm;

  const refused: [string, string, RegExp][] = [
    ['not JSON', '{"format": "arm3r-settings",', /not valid JSON/],
    ['empty', '   ', /empty/],
    ['an array', '[1,2,3]', /must be a JSON object; got a list of 3/],
    ['another format', JSON.stringify({ ...base, format: 'other' }), /format must be "arm3r-settings"/],
    [
      'a newer version',
      JSON.stringify({ ...base, version: 2 }),
      /version 2 is newer than this page understands/,
    ],
    [
      'a string number',
      withMove({ target: { xCm: '12', yCm: 10, phiDeg: 90 } }),
      /move\.target\.xCm must be a position .* got "12"/,
    ],
    [
      'a huge number',
      withMove({ target: { xCm: 1e300, yCm: 10, phiDeg: 90 } }),
      /xCm must be a position at least -1000 and at most 1000 cm; got 1e\+300/,
    ],
    [
      'an overflow to Infinity',
      withMove({ durationS: 'x' }).replace('"x"', '1e999'),
      /durationS .* got Infinity/,
    ],
    [
      'a duration shorter than one sample period',
      withMove({ durationS: 0.001 }),
      /move\.durationS must be a duration at least 0.02 and at most 300 s; got 0.001/,
    ],
    ['an hour-long move', withMove({ durationS: 3600 }), /durationS must be .* at most 300 s; got 3600/],
    [
      'a text duration',
      withMove({ durationS: 'fast' }),
      /must be "auto" \(as fast as the servos allow\) or a duration at least 0.02 and at most 300 s/,
    ],
    [
      'a cruise speed without its unit',
      withMove({ lspbV: 30 }),
      /lspbV must be null \(the default speed\) or \{ "value": number, "unit": "deg\/s" \}/,
    ],
    [
      'a cruise speed in the wrong unit',
      withMove({ lspbV: { value: 3, unit: 'cm/s' } }),
      /lspbV\.unit must be "deg\/s" for a joint-space move; got "cm\/s"/,
    ],
    [
      'an unknown profile',
      withMove({ profile: 'septic' }),
      /profile must be one of cubic, quintic, lspb, jerk; got "septic"/,
    ],
    [
      'an unknown preset',
      withArm({ preset: 'robot9000' }),
      /arm\.preset must be one of paper, paper-pen-holder; got "robot9000"/,
    ],
    [
      'a negative link',
      withArm({ ...customDoc, linksCm: [10, -1, 1] }),
      /arm\.linksCm\[1\] must be a link length more than 0 and at most 200 cm; got -1/,
    ],
    [
      'min above max',
      withArm({
        ...customDoc,
        limitsDeg: [
          [0, 180],
          [10, -10],
          [0, 150],
        ],
      }),
      /joint 2 limits must have min less than max; got min 10 deg, max -10 deg/,
    ],
    [
      'home outside the limits',
      withArm({ ...customDoc, homeDeg: [0, 0, 170] }),
      /home\[2\] must lie within limits\[2\]/,
    ],
    [
      'a markup name',
      withArm({ ...customDoc, name: '<img src=x onerror=alert(1)>' }),
      /arm\.name contains U\+003C \(less-than sign\), which is not allowed/,
    ],
    [
      'an overlong name',
      withArm({ ...customDoc, name: 'a'.repeat(41) }),
      /arm\.name must be a name of .* got a 41-character string/,
    ],
    [
      'too many vias',
      withMove({ vias: Array(33).fill({ xCm: 1, yCm: 1, phiDeg: 0 }) }),
      /vias must be a list of at most 32 poses; got a list of 33/,
    ],
    [
      'an unknown field',
      JSON.stringify({ ...base, theme: 'dark' }),
      /unknown field "theme"; allowed fields are format, version, arm, move/,
    ],
    [
      'oversized text',
      JSON.stringify({ ...base, pad: 'x'.repeat(MAX_SETTINGS_CHARS) }),
      new RegExp(`at most ${MAX_SETTINGS_CHARS} are accepted`),
    ],
  ];
  it.each(refused)('refuses %s with a message saying what is allowed', (_, text, message) => {
    const r = settingsFromJson(text);
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.errors.join('\n')).toMatch(message);
  });

  it('refuses prototype-pollution keys and never pollutes Object.prototype', () => {
    for (const text of [
      '{"__proto__": {"polluted": 1}, "format": "arm3r-settings", "version": 1, "arm": {"preset": "paper"}}',
      withArm({ preset: 'paper', constructor: { prototype: { polluted: 1 } } }),
      withMove({ __proto__: { polluted: 1 } }).replace('"move":{', '"move":{"__proto__":{"polluted":1},'),
    ]) {
      const r = settingsFromJson(text);
      expect(r.ok).toBe(false);
      if (!r.ok) expect(r.errors.join(' ')).toMatch(/never allowed/);
      expect(({} as Record<string, unknown>).polluted).toBeUndefined();
    }
  });

  it('does not read inherited properties such as "constructor" as fields', () => {
    // A document without "arm" must say arm is missing, not find Object.prototype.constructor.
    const r = settingsFromJson('{"format": "arm3r-settings", "version": 1}');
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.errors.join(' ')).toMatch(/settings\.arm must be an object.* got nothing/);
  });

  it('never puts markup or a long piece of the input in a message', () => {
    const hostile = fc.oneof(
      fc.string({ maxLength: 300 }),
      fc.constantFrom('<script>alert(1)</script>', '"><img src=x onerror=alert(1)>', "javascript:alert('x')"),
    );
    const value = fc.oneof(hostile, fc.double(), fc.constant(null), fc.array(hostile, { maxLength: 4 }));
    const where = fc.constantFrom('name', 'preset', 'profile', 'x', 'key', 'vias');
    fc.assert(
      fc.property(hostile, value, where, (str, v, w) => {
        const doc = JSON.parse(settingsToJson(sample));
        if (w === 'name') doc.arm = { ...customDoc, name: str };
        if (w === 'preset') doc.arm = { preset: str };
        if (w === 'profile') doc.move.profile = v;
        if (w === 'x') doc.move.target.xCm = v;
        if (w === 'key') doc.move[str] = 1;
        if (w === 'vias') doc.move.vias = [v];
        const r = settingsFromJson(JSON.stringify(doc));
        const text = r.ok ? '' : r.errors.join('\n');
        expect(text).not.toMatch(/[<>]/);
        if (str.length > 32) expect(text.includes(str)).toBe(false);
      }),
      { numRuns: 400 },
    );
  });
});

describe('the jerk limit in settings and share links', () => {
  const arm: ArmModel = { ...PAPER, name: 'Stiff', maxJerk: [deg(1000), deg(2000), deg(3000)] };
  const s: Settings = { ...sample, arm, preset: null };
  it('a custom arm keeps its jerk limit through JSON and a share link', () => {
    const doc = JSON.parse(settingsToJson(s));
    expect(doc.arm.maxJerkDegPerS3).toEqual([1000, 2000, 3000]);
    const back = settingsFromJson(settingsToJson(s));
    expect(back.ok && back.settings.arm.maxJerk!.map((x) => Math.round(x / deg(1)))).toEqual([
      1000, 2000, 3000,
    ]);
    const frag = encodeShareFragment(s);
    expect(frag).toContain('&jerk=1000,2000,3000&');
    const r = decodeShareFragment(frag);
    expect(r.kind === 'ok' && r.settings.arm.maxJerk!.map((x) => Math.round(x / deg(1)))).toEqual([
      1000, 2000, 3000,
    ]);
  });
  it('a jerk out of range is refused with the field and the range; one left out is the default', () => {
    const frag = encodeShareFragment(s).replace('jerk=1000,', 'jerk=0,');
    const r = decodeShareFragment(frag);
    expect(r.kind).toBe('error');
    if (r.kind === 'error') expect(r.errors.join('\n')).toMatch(/jerk/);
    const old = decodeShareFragment(encodeShareFragment(s).replace('&jerk=1000,2000,3000', ''));
    expect(old.kind === 'ok' && old.settings.arm.maxJerk).toBeUndefined();
  });
  it('takes the jerk-limited profile', () => {
    const j: Settings = { ...sample, move: { ...sample.move!, profile: 'jerk' } };
    const r = decodeShareFragment(encodeShareFragment(j));
    expect(r.kind === 'ok' && r.settings.move!.profile).toBe('jerk');
  });
});

describe('share link', () => {
  it('is short and readable for a preset and a move', () => {
    expect(encodeShareFragment(sample)).toBe(
      '#v=1&arm=paper&from=0,0,0&to=12,10,90&elbow=nearest&profile=quintic&space=joint&T=3',
    );
  });

  it('writes angles as typed, not as their radians read back (60, not 59.99999999999999)', () => {
    const s: Settings = {
      ...sample,
      move: { ...sample.move!, target: { x: 10, y: 12, phi: deg(60) }, start: null },
    };
    expect(encodeShareFragment(s)).toContain('&to=10,12,60&');
    expect(JSON.parse(settingsToJson(s)).move.target.phiDeg).toBe(60);
  });

  it('reads a hand-written link with defaults for what it leaves out', () => {
    const r = decodeShareFragment('#v=1&arm=paper-pen-holder&to=10,10,45');
    expect(r.kind).toBe('ok');
    if (r.kind === 'ok') {
      expect(r.settings.arm).toBe(PAPER_PEN_HOLDER);
      close(defaultMove({ x: 10, y: 10, phi: deg(45) }), r.settings.move);
    }
  });

  it('round-trips every valid settings value', () => {
    fc.assert(
      fc.property(settingsArb, (s) => {
        const frag = encodeShareFragment(s);
        expect(frag.length).toBeLessThanOrEqual(MAX_FRAGMENT_CHARS);
        const r = decodeShareFragment(frag);
        if (r.kind !== 'ok') expect.fail(r.kind === 'error' ? r.errors.join('\n') : 'no share link');
        close(s, r.settings);
      }),
      { numRuns: 300 },
    );
  });

  it('survives being put in a real URL and read back from location.hash', () => {
    const s: Settings = { preset: null, arm: { ...PAPER, name: "Ana's arm (v2)" }, move: sample.move };
    const url = new URL('http://127.0.0.1:4173/' + encodeShareFragment(s));
    const r = decodeShareFragment(url.hash);
    expect(r.kind === 'ok' && r.settings.arm.name).toBe("Ana's arm (v2)");
  });

  it('reads a link whose = and & a chat app percent-encoded', () => {
    const s: Settings = { preset: null, arm: { ...PAPER, name: "Ana's arm (v2)" }, move: sample.move };
    const frag = encodeShareFragment(s);
    // What a chat app sends on: every character outside [A-Za-z0-9-_.!~*'()] escaped, once.
    const mangled = '#' + encodeURIComponent(frag.slice(1));
    expect(mangled).toMatch(/^#v%3D1%26arm%3Dcustom%26name%3DAna'(s|%2527s)%2520arm/);
    const r = decodeShareFragment(mangled);
    if (r.kind !== 'ok') expect.fail(r.kind === 'error' ? r.errors.join('\n') : 'ignored');
    expect(r.settings.arm.name).toBe("Ana's arm (v2)");
    expect(r).toEqual(decodeShareFragment(frag));
    // Only '=' and '&' encoded (the commas kept), in upper or lower case.
    const some = '#v%3d1%26to%3D14,6,30%26T%3D3';
    const r2 = decodeShareFragment(some);
    expect(r2.kind === 'ok' && r2.settings.move?.target.x).toBe(14);
    expect(isShareFragment(some)).toBe(true);
  });

  it('refuses any other mangled link, saying what was wrong', () => {
    const refused = (f: string): string => {
      const r = decodeShareFragment(f);
      expect(r.kind, f).toBe('error');
      return r.kind === 'error' ? r.errors.join('\n') : '';
    };
    expect(refused('#v%253D1%2526to%253D14,6,30')).toMatch(/escaped twice .*"%253D"/);
    expect(refused('#v=1&amp;to=14,6,30')).toMatch(/'&' arrived as "&amp;"/);
    expect(refused('#v1&arm')).toMatch(/not a share link: it has no parameters .*#v=1&arm=paper/);
    expect(refused('#%zz')).toMatch(/not a share link/);
    expect(refused('#v=1&to=14,6')).toMatch(/"to" must be x,y,phi \(cm, cm, deg\); got 2 values/);
    expect(refused('#v=1&to=14,6,30&T=%3')).toMatch(/badly escaped part/);
  });

  it('ignores an empty fragment or a plain #anchor', () => {
    expect(decodeShareFragment('').kind).toBe('none');
    expect(decodeShareFragment('#').kind).toBe('none');
    expect(decodeShareFragment('#explain').kind).toBe('none');
  });

  const hostile: [string, string, RegExp][] = [
    [
      'a script as the preset',
      '#v=1&arm=%3Cscript%3Ealert(1)%3C/script%3E',
      /arm must be one of paper, paper-pen-holder, custom; got a string containing U\+003C/,
    ],
    [
      'a script as the name',
      '#v=1&arm=custom&name=%3Cimg%20src%3Dx%20onerror%3Dalert(1)%3E&links=1,1,1&limits=0,1,0,1,0,1&speed=1,1,1&accel=1,1,1&home=0,0,0',
      /name contains U\+003C \(less-than sign\)/,
    ],
    ['a prototype key', '#v=1&__proto__=1', /unknown parameter "__proto__"/],
    ['a constructor key', '#v=1&constructor=x', /unknown parameter "constructor"/],
    [
      'NaN',
      '#v=1&to=NaN,0,0',
      /"to x" must be a plain decimal number \(like 12\.5\); got text containing 'N'/,
    ],
    ['Infinity', '#v=1&to=12,Infinity,0', /"to y" must be a plain decimal number/],
    [
      'a huge number',
      '#v=1&to=1e308,0,0',
      /"to x" must be a position at least -1000 and at most 1000 cm; got 1e\+308/,
    ],
    ['an overflowing exponent', '#v=1&to=1e999,0,0', /"to x" must be a position .* got Infinity/],
    ['hex', '#v=1&T=0x10', /"T" must be "auto" or a plain decimal number/],
    // Durations: one 20 ms sample period to 300 s (5 minutes); the share links.
    [
      'T = 0.001 s',
      '#v=1&to=12,10,90&T=0.001',
      /"T" must be a duration at least 0.02 and at most 300 s; got 0.001/,
    ],
    [
      'T = 1e-300 s',
      '#v=1&to=12,10,90&profile=lspb&T=1e-300',
      /"T" must be a duration at least 0.02 and at most 300 s; got 1e-300/,
    ],
    [
      'T = 3600 s',
      '#v=1&to=12,10,90&T=3600&space=cartesian',
      /"T" must be a duration at least 0.02 and at most 300 s; got 3600/,
    ],
    ['T = 0', '#v=1&to=12,10,90&T=0', /"T" must be a duration at least 0.02/],
    ['an empty number', '#v=1&to=,10,90', /"to x" must be a plain decimal number .* got nothing/],
    ['a wrong count', '#v=1&to=12,10', /"to" must be x,y,phi \(cm, cm, deg\); got 2 values/],
    ['a repeated parameter', '#v=1&to=1,1,0&to=2,2,0', /gives "to" more than once/],
    ['a move without a target', '#v=1&profile=lspb', /needs "to"/],
    ['a via path without via points', '#v=1&to=1,1,0&path=vias', /path=vias needs via points/],
    ['a bad escape', '#v=1&to=%E0%A4%A,0,0', /badly escaped/],
    ['no version', '#arm=paper', /must start with v=1; got no v/],
    ['a newer version', '#v=7&arm=paper', /version 7, newer than this page understands/],
    [
      'arm fields with a preset',
      '#v=1&arm=paper&links=100,100,100',
      /"links" is only allowed with arm=custom/,
    ],
    ['a custom arm missing fields', '#v=1&arm=custom&links=10,10,1', /arm=custom needs "limits"/],
    [
      'an impossible custom arm',
      '#v=1&arm=custom&links=10,10,1&limits=0,180,10,-10,0,150&speed=1,1,1&accel=1,1,1&home=0,0,0',
      /joint 2 limits must have min less than max/,
    ],
    [
      'a zero cruise speed',
      '#v=1&to=1,1,0&V=0',
      /"V" must be an LSPB cruise speed more than 0 and at most 3600 deg\/s; got 0/,
    ],
    [
      'a Cartesian cruise speed too fast',
      '#v=1&to=1,1,0&space=cartesian&V=2000',
      /"V" must be .* at most 1000 cm\/s; got 2000/,
    ],
    ['too many vias', '#v=1&to=1,1,0&via=' + Array(33).fill('1,1,0').join(';'), /at most 32 are allowed/],
    [
      'an overlong link',
      '#v=1&name=' + 'a'.repeat(MAX_FRAGMENT_CHARS),
      new RegExp(`at most ${MAX_FRAGMENT_CHARS} are accepted`),
    ],
  ];
  it.each(hostile)('refuses %s with a message', (_, frag, message) => {
    const r = decodeShareFragment(frag);
    expect(r.kind).toBe('error');
    if (r.kind === 'error') {
      expect(r.errors.join('\n')).toMatch(message);
      expect(r.errors.join('\n')).not.toMatch(/[<>]/);
    }
  });

  it('reports every problem of a link at once, unknown parameters and bad values alike', () => {
    const r = decodeShareFragment('#v=1&__proto__=1&arm=robot&to=NaN,1e308,90');
    expect(r.kind === 'error' && r.errors).toEqual([
      expect.stringMatching(/unknown parameter "__proto__"/),
      expect.stringMatching(/^arm must be one of paper, paper-pen-holder, custom; got "robot"$/),
      expect.stringMatching(/^"to x" must be a plain decimal number/),
      expect.stringMatching(/^"to y" must be a position at least -1000 and at most 1000 cm; got 1e\+308$/),
    ]);
  });

  it('refuses any garbage without throwing and without markup in the message', () => {
    fc.assert(
      fc.property(
        fc.array(
          fc.tuple(
            fc.constantFrom('v', 'arm', 'to', 'from', 'T', 'via', 'name', '__proto__', 'x'),
            fc.oneof(
              fc.string({ maxLength: 40 }),
              fc.constantFrom('<b>x</b>', '1', 'paper', 'custom', '1,2,3'),
            ),
          ),
          { maxLength: 8 },
        ),
        (pairs) => {
          const frag = '#' + pairs.map(([k, v]) => `${k}=${encodeURIComponent(v)}`).join('&');
          const r = decodeShareFragment(frag);
          if (r.kind === 'error') expect(r.errors.join('\n')).not.toMatch(/[<>]/);
          if (r.kind === 'ok') expect(Number.isFinite(r.settings.arm.links[0])).toBe(true);
        },
      ),
      { numRuns: 500 },
    );
  });
});

describe('saved settings', () => {
  const memory = (): KeyValueStore & { map: Map<string, string> } => {
    const map = new Map<string, string>();
    return {
      map,
      getItem: (k) => map.get(k) ?? null,
      setItem: (k, v) => void map.set(k, v),
      removeItem: (k) => void map.delete(k),
    };
  };

  it('start from the defaults when nothing is saved', () => {
    expect(loadSettings(memory())).toEqual({ settings: DEFAULT_SETTINGS, source: 'default', problem: null });
    expect(loadSettings(null).settings).toBe(DEFAULT_SETTINGS);
  });

  it('come back as they were saved', () => {
    const store = memory();
    expect(saveSettings(store, sample)).toBeNull();
    expect(store.map.has(STORAGE_KEY)).toBe(true);
    const loaded = loadSettings(store);
    expect(loaded.source).toBe('saved');
    close(sample, loaded.settings);
  });

  it('fall back to the defaults with the reason when the saved text was tampered with', () => {
    const store = memory();
    store.setItem(STORAGE_KEY, '{"format":"arm3r-settings","version":1,"arm":{"preset":"<script>"}}');
    const loaded = loadSettings(store);
    expect(loaded.settings).toBe(DEFAULT_SETTINGS);
    expect(loaded.problem).toMatch(/^saved settings were ignored: settings\.arm\.preset must be one of/);
  });

  it('report a full or disabled storage instead of throwing', () => {
    const full: KeyValueStore = {
      getItem: () => {
        throw new Error('SecurityError');
      },
      setItem: () => {
        throw new DOMException('full', 'QuotaExceededError');
      },
      removeItem: () => {},
    };
    expect(saveSettings(full, sample)).toMatch(/could not be saved \(QuotaExceededError\)/);
    expect(loadSettings(full).problem).toMatch(/refused to read/);
  });
});
