import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { PAPER, deg } from '../src/arm';
import { DEFAULT_MOVE, planMove } from '../src/app/plan';
import { trajectoryCsv } from '../src/export';
import { PAGE_DEFAULT_MOVE } from '../test-support/cli/page-moves';
import { runCli, scratchDir } from '../test-support/cli/run-cli';

const dir = scratchDir();

describe('arm3r plan', () => {
  it('writes the CSV of the page’s Export panel for the same move, byte for byte', async () => {
    const r = await runCli(['plan', '--from', '21.3,0,0', ...PAGE_DEFAULT_MOVE, '--csv', 'out.csv'], dir);
    expect(r.err).toBe('');
    expect(r.code).toBe(0);
    expect(r.out).toMatch(
      /^Planned a quintic joint move from \(21\.3 cm, 0 cm, 0°\) to \(12 cm, 10 cm, 90°\): 2 s, 101 samples/,
    );
    // What the page does: App.plan (planMove from the arm's joints, home) then trajectoryCsv.
    const page = planMove(PAPER, PAPER.home, { x: 12, y: 10, phi: deg(90) }, 'nearest', DEFAULT_MOVE);
    if (!page.ok) throw new Error(page.message);
    expect(readFileSync(join(dir, 'out.csv'), 'utf8')).toBe(trajectoryCsv(PAPER, page.move.traj));
  });

  it('prints the CSV with --csv - (the summary on stderr), in radians with --units rad', async () => {
    const r = await runCli(
      ['plan', '--to', '16,10,45', '--profile', 'lspb', '--units', 'rad', '--csv', '-'],
      dir,
    );
    expect(r.code).toBe(0);
    expect(r.out.split('\n')[0]).toMatch(/^t_s,q1_rad,.*,phi_rad$/);
    // At rest at home, LSPB's blend accelerating from t = 0.
    expect(r.out.split('\n')[1]).toMatch(/^0,0,0,0,0,0,0,[\d.]+,-[\d.]+,[\d.]+,21\.3,0,0$/);
    expect(r.err).toMatch(/^Planned a lspb joint move/);
  });

  it('refuses a move too fast for the servos with the planner’s reason and the shortest duration (exit 1)', async () => {
    const r = await runCli(['plan', '--to', '12,10,90', '--duration', '0.2', '--csv', 'fast.csv'], dir);
    expect(r.code).toBe(1);
    expect(r.err).toMatch(
      /^arm3r: the move cannot be planned: 0\.2 s is too fast for θ3: .* 0\.58 s is the shortest/,
    );
    expect(r.out).toBe('');
  });

  it('refuses a pose out of reach (exit 1), and plans the same move with --duration auto', async () => {
    const far = await runCli(['plan', '--to', '40,0,0'], dir);
    expect(far.code).toBe(1);
    expect(far.err).toMatch(/beyond reach/);
    const auto = await runCli(['plan', '--to', '12,10,90', '--duration', 'auto'], dir);
    expect(auto.code).toBe(0);
    // As fast as the servos allow: 0.58 s, nearly all of θ3's acceleration (whole 20 ms samples).
    expect(auto.out).toMatch(
      /: 0\.58 s, 30 samples every 20 ms; 99% of the servos' speed and acceleration used, nearest limit: θ3's acceleration/,
    );
  });

  it('takes the LSPB cruise speed in the page’s °/s, and refuses one out of its range with the range', async () => {
    const ok = await runCli(
      ['plan', '--to', '12,10,90', '--profile', 'lspb', '--duration', '3', '--speed', '60'],
      dir,
    );
    expect(ok.code).toBe(0);
    const slow = await runCli(
      ['plan', '--to', '12,10,90', '--profile', 'lspb', '--duration', '3', '--speed', '20'],
      dir,
    );
    expect(slow.code).toBe(1);
    expect(slow.err).toMatch(
      /cruise speed V = 20 °\/s is out of range for this move: allowed 32\.4 to 64\.9 °\/s/,
    );
  });

  it('starts from --start-joints (degrees) as the page does once its arm stands there: the same CSV', async () => {
    const r = await runCli(
      ['plan', '--start-joints', '120,-30,40', '--to', '12,10,90', '--csv', 'start.csv'],
      dir,
    );
    expect(r.err).toBe('');
    expect(r.code).toBe(0);
    expect(r.out).toMatch(
      /^Planned a quintic joint move from \(-5\.89 cm, 19\.66 cm, 130°\) to \(12 cm, 10 cm, 90°\)/,
    );
    const from = [deg(120), deg(-30), deg(40)] as const;
    const page = planMove(PAPER, from, { x: 12, y: 10, phi: deg(90) }, 'nearest', DEFAULT_MOVE);
    if (!page.ok) throw new Error(page.message);
    const csv = readFileSync(join(dir, 'start.csv'), 'utf8');
    expect(csv).toBe(trajectoryCsv(PAPER, page.move.traj));
    expect(csv.split('\n')[1]).toMatch(/^0,120,-30,40,0,0,0,/);
    // On a limit is within it; the default stays home.
    const edge = await runCli(['plan', '--start-joints', '180,-120,150', '--to', '12,10,90'], dir);
    expect(edge.code).toBe(0);
    const home = await runCli(['plan', '--to', '12,10,90'], dir);
    expect(home.out).toMatch(/^Planned a quintic joint move from \(21\.3 cm, 0 cm, 0°\)/);
  });

  it.each([
    [
      ['120,-130,40'],
      /--start-joints: θ2 = -130° is outside its range on the arm “Paper \(Table 1\)”: allowed -120° to 0°/,
    ],
    [['180.5,-30,40'], /--start-joints: θ1 = 180\.5° is outside its range .*: allowed 0° to 180°/],
    [['90,-30,-1'], /--start-joints: θ3 = -1° is outside its range .*: allowed 0° to 150°/],
    [
      ['90,-170,40', '--arm', 'paper-pen-holder'],
      /θ2 = -170° is outside .*“Paper, 10 cm pen holder”: allowed -165° to 0°/,
    ],
    [['90,-30'], /argument '90,-30' is invalid\. Joint angles are three numbers q1,q2,q3 in degrees/],
    [['90,x,40'], /Each of q1,q2,q3 must be a number of degrees/],
    [['90,1e400,40'], /Each of q1,q2,q3 must be a number of degrees/],
    [['90,-30,800'], /Each joint angle must be from -720 to 720 degrees/],
    [
      ['90,-30,40', '--from', '21.3,0,0'],
      /give the start as a pose \(--from\) or as joints \(--start-joints\), not both/,
    ],
  ])(
    '--start-joints %j is bad usage (exit 2), naming the joint, the value and the range',
    async (args, message) => {
      const r = await runCli(['plan', '--to', '12,10,90', '--start-joints', ...args], dir);
      expect(r.err).toMatch(message);
      expect(r.code).toBe(2);
      expect(r.out).toBe('');
    },
  );

  it.each([
    [
      ['plan', '--to', '12,10'],
      /option '--to <x,y,phi>' argument '12,10' is invalid\. A pose is three numbers x,y,phi/,
    ],
    [['plan', '--to', '12,ten,90'], /Each of x,y,phi must be a number/],
    [
      ['plan', '--to', '12,10,90', '--profile', 'sine'],
      /argument 'sine' is invalid\. Allowed choices are cubic, quintic, lspb, jerk/,
    ],
    [['plan', '--to', '12,10,90', '--duration', '0'], /above 0 and at most 300, or auto/],
    [['plan', '--to', '12,10,90', '--duration', '1e400'], /above 0 and at most 300/],
    [['plan', '--to', '5000,0,0'], /x and y must be from -1000 to 1000 cm/],
    [['plan', '--to', '12,10,90', '--arm', 'big'], /Allowed choices are paper, paper-pen-holder/],
    [['plan'], /required option '--to <x,y,phi>' not specified/],
    [['plan', '--to', '12,10,90', '--frm', '1,2,3'], /unknown option '--frm'/],
    [['plot'], /unknown command 'plot'[\s\S]*the commands are: plan, write, run, flash/],
    [['plan', '--to', 'x'.repeat(300)], /at most 200 are allowed/],
  ])('%j is bad usage (exit 2) and says what is allowed', async (argv, message) => {
    const r = await runCli(argv, dir);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(message);
  });

  it('--help describes the command, its options with their choices and defaults, and the exit codes', async () => {
    const r = await runCli(['plan', '--help'], dir);
    expect(r.code).toBe(0);
    expect(r.out).toMatch(/^Usage: arm3r plan \[options\]/);
    expect(r.out).toMatch(
      /--profile <name>\s+time profile \(choices: "cubic", "quintic", "lspb",\s+"jerk", default: "quintic"\)/,
    );
    expect(r.out).toMatch(/Exit codes: 0 planned, 1 refused/);
    expect(r.out).toMatch(
      /--start-joints <q1,q2,q3>\s+start from these joints instead \(degrees, within\s+the arm’s ranges\)/,
    );
  });
});

describe('arm3r', () => {
  it('--help lists the commands and the exit codes; no arguments is bad usage with the help', async () => {
    const r = await runCli(['--help'], dir);
    expect(r.code).toBe(0);
    for (const c of ['plan', 'write', 'run', 'flash']) expect(r.out).toMatch(new RegExp(`^  ${c} `, 'm'));
    expect(r.out).toMatch(
      /Exit codes: 0 ok, 1 refused \(the arm cannot do it\), 2 bad usage, 3 link or board failure/,
    );
    const none = await runCli([], dir);
    expect(none.code).toBe(2);
    expect(none.err).toMatch(/^Usage: arm3r/);
  });
});
