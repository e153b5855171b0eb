/**
 * `arm3r run` on the Virtual Arduino: our shipped firmware in avr8js, in Node, on simulated time.
 * The shared example program ends where the scripting API's lesson test and the Program panel's
 * test say it does.
 */
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { PAPER, toDeg } from '../src/arm';
import { checkProgram, parseProgram } from '../src/program';
import { runCli, scratchDir } from '../test-support/cli/run-cli';
import type { RunSummary } from './commands/run';

const dir = scratchDir();
const SQUARE = new URL('../examples/square.program.json', import.meta.url).pathname;
/** Where the square program ends, as examples/lesson.spec.ts and the Program panel's test assert it (deg). */
const SQUARE_END = [77.46, -84.78, 97.32];

const file = (name: string, text: string) => {
  writeFileSync(join(dir, name), text);
  return name;
};

describe('arm3r run --virtual', { timeout: 600_000 }, () => {
  it('runs examples/square.program.json on the real firmware: the LCD, the joints and the pose it ended at', async () => {
    const r = await runCli(['run', SQUARE, '--virtual', '--json'], dir);
    expect(r.err).toMatch(/^checked: 10 steps, 10\.06 s of motion; running\nstep 1\/10: Home\n/);
    expect(r.code).toBe(0);
    const s = JSON.parse(r.out) as RunSummary;
    // The program's own plan says where it ends; the board was told exactly that (0.01° steps).
    const text = (await import('node:fs')).readFileSync(SQUARE, 'utf8');
    const p = parseProgram(text);
    if (!p.ok) throw new Error(p.message);
    const planned = checkProgram(PAPER, p.program, { start: PAPER.home });
    if (!planned.ok) throw new Error(planned.message);
    s.jointsDeg.forEach((v, j) => {
      expect(Math.abs(v - SQUARE_END[j]!)).toBeLessThanOrEqual(0.02);
      expect(Math.abs(v - toDeg(planned.endQ[j]!))).toBeLessThanOrEqual(0.01);
    });
    // Where the servos are, as the potentiometers read them.
    s.measuredDeg!.forEach((v, j) => expect(Math.abs(v - SQUARE_END[j]!)).toBeLessThanOrEqual(3));
    expect(Math.abs(s.pose.x - 12)).toBeLessThan(0.01);
    expect(Math.abs(s.pose.y - 10)).toBeLessThan(0.01);
    expect(Math.abs(s.pose.phi - 90)).toBeLessThan(0.01);
    expect(s.pen).toBe('up');
    expect(s.steps).toBe(10);
    expect(s.firmware).toMatch(/^Arm3R \d+\.\d+\.\d+, protocol \d+$/);
    // The firmware's LCD: its state, then the commanded angles in whole degrees and the pen.
    expect(s.lcd).toHaveLength(2);
    // No error on the board: the firmware keeps its last error on the LCD (`E27`) until it restarts.
    expect(s.lcd![0]).toBe('Idle  Q32       ');
    expect(s.lcd![1]).toMatch(/^\s*77\s+-85\s+97 U$/);
  });

  it('a writing program with pen moves between its streams leaves no error on the board (its LCD shows none)', async () => {
    const prog = file(
      'write.json',
      JSON.stringify({
        arm3r: 'program',
        version: 1,
        name: 'Pen then text',
        steps: [
          { kind: 'home' },
          { kind: 'move', pose: { x: 12, y: 10, phi: 90 }, duration: 1 },
          { kind: 'pen', pen: 'down' },
          { kind: 'write', text: 'Hi', height: 1, font: 'hershey' },
          { kind: 'pen', pen: 'down' },
          { kind: 'wait', seconds: 0.2 },
          { kind: 'pen', pen: 'up' },
          { kind: 'wait', seconds: 0.2 },
        ],
      }),
    );
    const r = await runCli(['run', prog, '--virtual', '--json'], dir);
    expect(r.err).not.toMatch(/did not finish/);
    expect(r.code).toBe(0);
    const s = JSON.parse(r.out) as RunSummary;
    expect(s.lcd![0]).toBe('Idle  Q32       ');
    expect(s.pen).toBe('up');
  });

  it('prints it for people: the LCD rows, the joints in degrees and the pose in cm', async () => {
    const prog = file(
      'two.json',
      JSON.stringify({
        arm3r: 'program',
        version: 1,
        name: 'Two moves',
        steps: [{ kind: 'home' }, { kind: 'move', pose: { x: 16, y: 10, phi: 45 }, duration: 1.5 }],
      }),
    );
    const r = await runCli(['run', prog, '--virtual'], dir);
    expect(r.code).toBe(0);
    expect(r.out).toMatch(/^Ran “Two moves”: 2 steps, .* s planned, on the Virtual Arduino/);
    expect(r.out).toMatch(/The LCD shows:\n {2}\|Idle.*\|\n {2}\|.*\|\n/);
    expect(r.out).toMatch(/The arm ended at θ1 = [\d.-]+°, θ2 = [\d.-]+°, θ3 = [\d.-]+° \(commanded\)/);
    expect(r.out).toMatch(/The pen is up at \(16 cm, 10 cm, 45°\)\.\n$/);
  });

  it('Ctrl-C mid-program cancels the step on the board and ends with exit 3, saying where it stopped', async () => {
    const ctrlC = new AbortController();
    const r = await runCli(['run', SQUARE, '--virtual'], dir, {
      interrupt: ctrlC.signal,
      onErr: (e) => {
        if (e.includes('step 2/10')) ctrlC.abort('interrupted (Ctrl-C)');
      },
    });
    expect(r.code).toBe(3);
    expect(r.err).toMatch(/^arm3r: step 2 \(Move to \(10, 10, 90°\)\) did not finish: /m);
    expect(r.err).not.toMatch(/step 3\/10/);
    expect(r.out).toBe('');
  });

  it('refuses a program that fails its check before anything moves (exit 1), with the step and why', async () => {
    const prog = file(
      'far.json',
      JSON.stringify({
        arm3r: 'program',
        version: 1,
        name: 'Too far',
        steps: [{ kind: 'home' }, { kind: 'line', pose: { x: 30, y: 0, phi: 0 } }],
      }),
    );
    const r = await runCli(['run', prog, '--virtual'], dir);
    expect(r.code).toBe(1);
    expect(r.err).toMatch(
      /^arm3r: the program was refused, nothing moved: step 2 \(Line to \(30, 0, 0°\)\): beyond reach/m,
    );
    expect(r.err).not.toMatch(/step 1\/2/);
  });
});

describe('arm3r run: bad files and arguments', () => {
  it('refuses a file that is not a program (exit 1), with the field and why', async () => {
    const notJson = await runCli(['run', file('bad.json', '{ steps: '), '--virtual'], dir);
    expect(notJson.code).toBe(1);
    expect(notJson.err).toMatch(
      /bad\.json is not a program this version runs: this is not a program: it is not JSON/,
    );
    const badStep = await runCli(
      [
        'run',
        file(
          'bad2.json',
          JSON.stringify({ arm3r: 'program', version: 1, name: 'x', steps: [{ kind: 'fly' }] }),
        ),
        '--virtual',
      ],
      dir,
    );
    expect(badStep.code).toBe(1);
    expect(badStep.err).toMatch(/fly/);
  });

  it('refuses 100,000 nested lists (exit 1) in the page’s words, not a stack overflow', async () => {
    const nested = `{"arm3r":"program","version":1,"steps":[${'['.repeat(100_000)}${']'.repeat(100_000)}]}`;
    const r = await runCli(['run', file('nested.json', nested), '--virtual'], dir);
    expect(r.code).toBe(1);
    expect(r.err).toBe(
      'arm3r: nested.json is not a program this version runs: step 1: the step must be an object with a kind (move, joints, line, via, pen, wait, write, home), got a list of 1\n',
    );
  });

  it('refuses a program longer than an hour (exit 1) before anything moves: 500 moves or waits of 300 s', async () => {
    for (const [name, step] of [
      ['joints300.json', { kind: 'joints', q: [30, -30, 30], duration: 300 }],
      ['waits300.json', { kind: 'wait', seconds: 300 }],
    ] as const) {
      const steps = Array.from({ length: 500 }, () => step);
      const r = await runCli(
        ['run', file(name, JSON.stringify({ arm3r: 'program', version: 1, steps })), '--virtual'],
        dir,
      );
      expect(r.code).toBe(1);
      expect(r.err).toBe(
        `arm3r: ${name} is not a program this version runs: step 13 (${step.kind}): the program's waits and durations add up to 3900 s by this step; ` +
          'a whole program lasts at most 3600 s (one hour: a lesson is under an hour); split it into shorter programs or shorten its waits and moves\n',
      );
    }
  });

  it(
    'refuses a program whose planned time passes an hour (exit 1), by the page’s checker',
    { timeout: 120_000 },
    async () => {
      const steps = [
        ...Array.from({ length: 12 }, () => ({ kind: 'wait', seconds: 300 })),
        { kind: 'move', pose: { x: 12, y: 10, phi: 90 } },
      ];
      const r = await runCli(
        ['run', file('hour.json', JSON.stringify({ arm3r: 'program', version: 1, steps })), '--virtual'],
        dir,
      );
      expect(r.code).toBe(1);
      expect(r.err).toMatch(
        /^arm3r: the program was refused, nothing moved: step 13 \(Move to \(12, 10, 90°\)\): the program lasts 360\d s by the end of this step; a whole program lasts at most 3600 s/m,
      );
    },
  );

  it.each([
    [['run', 'nowhere.json', '--virtual'], /PROGRAM: cannot read nowhere\.json \(ENOENT\)/],
    [['run', SQUARE], /say where to run it: --virtual .* or --port <path>/],
    [['run', SQUARE, '--virtual', '--port', '/dev/ttyACM0'], /say where to run it/],
    [
      ['run', SQUARE, '--port', '/dev/ttyACM0', '--baud', '12'],
      /It must be a number from 1200 to 2000000 baud/,
    ],
    [['run'], /missing required argument 'program'/],
  ])('%j is bad usage (exit 2)', async (argv, message) => {
    const r = await runCli(argv, dir);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(message);
  });

  it('refuses a file larger than any program before reading it (exit 2)', async () => {
    const r = await runCli(['run', file('huge.json', ' '.repeat(1_100_000)), '--virtual'], dir);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(/PROGRAM: huge\.json is 1100000 bytes; at most \d+ bytes are allowed/);
  });

  it('a port that does not exist is a link failure (exit 3) that says what to check', async () => {
    const r = await runCli(['run', SQUARE, '--port', join(dir, 'ttyNONE')], dir);
    expect(r.code).toBe(3);
    expect(r.err).toMatch(/^arm3r: cannot open .*ttyNONE: .*(plugged in|serialport)/);
  });
});
