import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { PAPER, deg } from '../src/arm';
import { setpointsCsv } from '../src/export';
import { toSvg } from '../src/writing';
import { buildWriting } from '../src/writing/job';
import { runCli, scratchDir } from '../test-support/cli/run-cli';

const dir = scratchDir();

describe('arm3r write', () => {
  it('empty text is bad usage (exit 2), as text too long is; a character the font lacks is refused (exit 1)', async () => {
    for (const text of ['', '   ']) {
      const r = await runCli(['write', text], dir);
      expect(r).toEqual({
        code: 2,
        out: '',
        err: 'arm3r: TEXT is empty: give the text to write, 1 to 200 characters (quote it)\n',
      });
    }
    expect((await runCli(['write', 'x'.repeat(201)], dir)).code).toBe(2);
    expect((await runCli(['write', 'A~'], dir)).code).toBe(1);
  });

  it('writes the SVG the Writing panel exports and the setpoints as CSV, for the same plan', async () => {
    const r = await runCli(['write', 'HELLO 42', '--svg', 'out.svg', '--csv', 'out.csv'], dir);
    expect(r.err).toBe('');
    expect(r.code).toBe(0);
    expect(r.out).toMatch(/^Planned "HELLO 42" in 2 cm letters \(Arm3R Single\): 10 strokes, .* cm of ink/);
    expect(r.out).toMatch(/Wrote out\.svg and out\.csv\.\n$/);
    const b = buildWriting(PAPER, {
      source: { kind: 'text', text: 'HELLO 42', font: 'arm3r' },
      area: { x: 0, y: 17, angle: 0, letterHeight: 2 },
      phi: 'auto',
      corners: 'blend',
      start: PAPER.home,
    });
    if (!b.ok) throw new Error(b.message);
    expect(readFileSync(join(dir, 'out.svg'), 'utf8')).toBe(toSvg(b.strokes, { title: 'Arm3R: HELLO 42' }));
    const csv = readFileSync(join(dir, 'out.csv'), 'utf8');
    expect(csv).toBe(setpointsCsv(PAPER, b.plan.plan));
    const rows = csv.trimEnd().split('\n');
    expect(rows[0]).toBe('t_s,q1_deg,q2_deg,q3_deg,pen,x_cm,y_cm,phi_deg');
    expect(rows).toHaveLength(b.plan.plan.setpoints.length + 1);
    expect(rows.some((l) => l.includes(',down,'))).toBe(true);
  });

  it('starts from --start-joints: the setpoints begin there, as the panel plans from where the arm stands', async () => {
    const r = await runCli(['write', 'HI', '--start-joints', '90,-90,90', '--csv', 'start.csv'], dir);
    expect(r.err).toBe('');
    expect(r.code).toBe(0);
    const b = buildWriting(PAPER, {
      source: { kind: 'text', text: 'HI', font: 'arm3r' },
      area: { x: 0, y: 17, angle: 0, letterHeight: 2 },
      phi: 'auto',
      corners: 'blend',
      start: [deg(90), deg(-90), deg(90)],
    });
    if (!b.ok) throw new Error(b.message);
    const csv = readFileSync(join(dir, 'start.csv'), 'utf8');
    expect(csv).toBe(setpointsCsv(PAPER, b.plan.plan));
    expect(csv.split('\n')[1]).toMatch(/^0,90,-90,90,up,/);
    const bad = await runCli(['write', 'HI', '--start-joints', '90,10,90'], dir);
    expect(bad.code).toBe(2);
    expect(bad.err).toMatch(
      /--start-joints: θ2 = 10° is outside its range on the arm .*: allowed -120° to 0°/,
    );
    const help = await runCli(['write', '--help'], dir);
    expect(help.out).toMatch(
      /--start-joints <q1,q2,q3>\s+where the arm starts \(degrees, within the arm’s\s+ranges; default: its home\)/,
    );
  });

  it('writes lower case in Hershey Simplex, 1 cm letters, the SVG on stdout', async () => {
    const r = await runCli(['write', 'hello', '--font', 'hershey', '--height', '1', '--svg', '-'], dir);
    expect(r.code).toBe(0);
    expect(r.out).toMatch(/^<svg xmlns="http:\/\/www\.w3\.org\/2000\/svg"/);
    expect(r.out.match(/<polyline /g)!.length).toBeGreaterThan(4);
    expect(r.err).toMatch(/^Planned "hello" in 1 cm letters \(Hershey Simplex\)/);
  });

  it('refuses text it cannot write (exit 1): a character the font lacks, an area out of reach', async () => {
    const missing = await runCli(['write', 'Ω'], dir);
    expect(missing.code).toBe(1);
    expect(missing.err).toMatch(/^arm3r: cannot write "Ω": /);
    const far = await runCli(['write', '42', '--y', '60'], dir);
    expect(far.code).toBe(1);
    expect(far.err).toMatch(/^arm3r: cannot write "42": /);
  });

  it.each([
    [['write'], /missing required argument 'text'/],
    [['write', 'A'.repeat(201)], /TEXT is 201 characters long; at most 200 are allowed/],
    [
      ['write', '42', '--height', '50'],
      /--height <cm>' argument '50' is invalid\. It must be a number from 0\.2 to 20 cm/,
    ],
    [['write', '42', '--font', 'comic'], /Allowed choices are arm3r, hershey/],
  ])('%j is bad usage (exit 2)', async (argv, message) => {
    const r = await runCli(argv, dir);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(message);
  });
});
