/**
 * The program in the settings: saved with them (the program file's own schema inside the settings
 * document), carried by the share link (base64url JSON, bounded), and refused like a program file
 * when it is bad: the step, the field and why.
 */
import { describe, expect, it } from 'vitest';
import { PAPER_WRITING_DEMO } from '../program/examples';
import { emptyProgram } from '../program/validate';
import type { Program, Step } from '../program/types';
import {
  DEFAULT_SETTINGS,
  MAX_SHARE_PROGRAM_CHARS,
  decodeShareFragment,
  decodeShareProgram,
  encodeShareFragment,
  encodeShareProgram,
  settingsFromJson,
  settingsToJson,
  shareProgramChars,
  type Settings,
} from './index';

const withProgram = (program: Program | null): Settings => ({ ...DEFAULT_SETTINGS, program });
const longProgram = (n: number): Program => ({
  ...emptyProgram('long'),
  steps: Array.from({ length: n }, (_, i): Step => ({ kind: 'move', pose: { x: 12, y: 10, phi: i } })),
});
/** base64url of UTF-8 text, as the page writes `prog`. */
const b64url = (text: string) =>
  Buffer.from(text, 'utf8').toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');

describe('settings with a program', () => {
  it('round-trips the program through the settings JSON', () => {
    const r = settingsFromJson(settingsToJson(withProgram(PAPER_WRITING_DEMO)));
    expect(r.ok && r.settings.program).toEqual(PAPER_WRITING_DEMO);
  });

  it('leaves an empty program out, so settings without one read as before', () => {
    const doc = JSON.parse(settingsToJson(withProgram(emptyProgram())));
    expect(Object.keys(doc)).toEqual(['format', 'version', 'arm', 'move']);
    const r = settingsFromJson(JSON.stringify(doc));
    expect(r.ok && r.settings).toEqual(DEFAULT_SETTINGS);
  });

  it('refuses a bad program with the step, the field and the allowed range', () => {
    const doc = JSON.parse(settingsToJson(withProgram(PAPER_WRITING_DEMO)));
    doc.program.steps[1].pose.x = 5000;
    const r = settingsFromJson(JSON.stringify(doc));
    expect(r.ok).toBe(false);
    expect(!r.ok && r.errors.join('\n')).toMatch(
      /^settings\.program: step 2 \(move\): x must be .*-1000.*1000.*5000/,
    );
  });

  it('refuses a program of a newer version than the page reads', () => {
    const doc = JSON.parse(settingsToJson(withProgram(PAPER_WRITING_DEMO)));
    doc.program.version = 2;
    const r = settingsFromJson(JSON.stringify(doc));
    expect(!r.ok && r.errors.join('\n')).toMatch(/settings\.program: .*version 2.*newer/);
  });
});

describe('a program in the share link', () => {
  it('round-trips the paper’s demo with the arm and the move', () => {
    const s = withProgram(PAPER_WRITING_DEMO);
    const frag = encodeShareFragment(s);
    expect(frag).toMatch(/&prog=[A-Za-z0-9_-]+$/);
    const r = decodeShareFragment(frag);
    expect(r.kind === 'ok' && r.settings.program).toEqual(PAPER_WRITING_DEMO);
  });

  it('a link without one has none', () => {
    const r = decodeShareFragment('#v=1&arm=paper');
    expect(r.kind === 'ok' && r.settings).toEqual(DEFAULT_SETTINGS);
    expect(encodeShareFragment(withProgram(emptyProgram()))).not.toMatch(/prog=/);
  });

  it('leaves out a program longer than a link carries, and says how long it would be', () => {
    const fits = longProgram(40);
    expect(encodeShareProgram(fits)!.length).toBe(shareProgramChars(fits));
    const big = longProgram(200);
    expect(shareProgramChars(big)).toBeGreaterThan(MAX_SHARE_PROGRAM_CHARS);
    expect(encodeShareProgram(big)).toBeNull();
    expect(encodeShareFragment(withProgram(big))).not.toMatch(/prog=/);
  });

  const hostile: [string, string, RegExp][] = [
    ['not base64url', 'a+b/c==', /"prog" \(the program\) must be base64url text/],
    ['too long', 'A'.repeat(MAX_SHARE_PROGRAM_CHARS + 1), /is 8001 characters long; at most 8000/],
    ['cut short', 'QUJDR', /cut short/],
    ['not UTF-8', '_w', /not UTF-8/],
    ['not JSON', b64url('{"steps": ['), /was refused: this is not a program: it is not JSON/],
    [
      'a bad step',
      b64url(JSON.stringify({ ...PAPER_WRITING_DEMO, steps: [{ kind: 'wait', seconds: -1 }] })),
      /was refused: step 1 \(wait\): .*seconds/,
    ],
    [
      'an unknown step kind',
      b64url(JSON.stringify({ ...PAPER_WRITING_DEMO, steps: [{ kind: 'fly' }] })),
      /step 1: kind must be one of .*, got "fly"/,
    ],
  ];
  it.each(hostile)('refuses a program %s, saying why', (_, text, message) => {
    const r = decodeShareProgram(text);
    expect(r.ok).toBe(false);
    expect(!r.ok && r.message).toMatch(message);
    const f = decodeShareFragment(`#v=1&prog=${text.replace(/\+/g, '%2B').replace(/\//g, '%2F')}`);
    expect(f.kind === 'error' && f.errors.join('\n')).toMatch(message);
  });
});

describe('a refused program in a share link or a settings file quotes only short, harmless text', () => {
  const markup = '<img src=x onerror=alert(1)>';
  const hostile: unknown[] = [
    [{ kind: markup }],
    [{ kind: 'home', [markup]: 1 }],
    [{ kind: 'move', pose: { x: markup, y: 1, phi: 0 } }],
    [{ kind: 'via', points: [{ x: 1, y: 1, phi: 0, [`"${markup}`]: 2 }] }],
    [{ kind: 'write', text: 'HI', font: markup }],
    [{ kind: 'move', pose: { x: 12, y: 10, phi: 0 }, elbow: `${markup}${'x'.repeat(100)}` }],
  ];
  const noMarkup = (text: string) => {
    expect(text).not.toMatch(/[<>]|onerror/);
    expect(text.length).toBeLessThan(400);
  };

  it('in the share link', () => {
    for (const steps of hostile) {
      const json = JSON.stringify({ arm3r: 'program', version: 1, name: 'x', steps });
      const r = decodeShareFragment(`#v=1&prog=${b64url(json)}`);
      expect(r.kind).toBe('error');
      if (r.kind === 'error') r.errors.forEach(noMarkup);
    }
    const r = decodeShareFragment(
      `#v=1&prog=${b64url(JSON.stringify({ arm3r: 'program', version: 1, steps: hostile[0] }))}`,
    );
    expect(r).toEqual({
      kind: 'error',
      errors: [
        '"prog" (the program) was refused: step 1: kind must be one of move, joints, line, via, pen, wait, write, home, got a string containing U+003C (less-than sign)',
      ],
    });
  });

  it('in a settings file', () => {
    for (const steps of hostile) {
      const doc = JSON.parse(settingsToJson(withProgram(PAPER_WRITING_DEMO)));
      doc.program.steps = steps;
      const r = settingsFromJson(JSON.stringify(doc));
      expect(r.ok).toBe(false);
      if (!r.ok) r.errors.forEach(noMarkup);
    }
  });
});
