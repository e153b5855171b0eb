/**
 * `arm3r plan`: a move planned as the page's trajectory panel plans it (src/app/plan: IK with the
 * elbow choice, the profile, the servo checks) and, with --csv, the very CSV the page's Export
 * panel downloads (src/export's trajectoryCsv, the one function both call). A move the servos
 * cannot follow is refused with the planner's message (exit 1).
 */
import { Option, type Command } from 'commander';
import { deg, type ArmModel, type JointVector } from '../../src/arm';
import { DEFAULT_MOVE, planMove, type MoveRequest } from '../../src/app/plan';
import { trajectoryCsv, type AngleUnit } from '../../src/export';
import { forward, solve, ELBOW_PREFERENCES, type ElbowPreference } from '../../src/kinematics';
import { PROFILES, type Profile } from '../../src/trajectory';
import { ARM_IDS, armOf, numberIn, parseDuration, parseJointsDeg, parsePose } from '../args';
import { refused, usage } from '../exit-codes';
import { pct, poseText } from '../format';
import { writeTextFile, type CliIo } from '../io';
import { startJoints } from '../start';

interface PlanOptions {
  from?: { x: number; y: number; phi: number };
  startJoints?: [number, number, number];
  to: { x: number; y: number; phi: number };
  profile: Profile;
  duration: number | 'auto';
  space: 'joint' | 'cartesian';
  elbow: ElbowPreference;
  speed?: number;
  units: AngleUnit;
  arm: string;
  csv?: string;
}

/** Where the arm starts: the joints of `from` (IK nearest home), or --start-joints, or home. */
function startOf(arm: ArmModel, o: PlanOptions): JointVector {
  const { from, elbow } = o;
  if (from && o.startJoints)
    throw usage('give the start as a pose (--from) or as joints (--start-joints), not both');
  if (!from) return startJoints(arm, o.startJoints);
  const ik = solve(
    arm,
    { x: from.x, y: from.y, phi: deg(from.phi) },
    {
      current: arm.home,
      prefer: elbow,
      strictElbow: elbow !== 'nearest',
    },
  );
  if (!ik.ok) throw refused(`--from ${from.x},${from.y},${from.phi}: ${ik.message}`);
  return ik.q;
}

export async function runPlan(io: CliIo, o: PlanOptions): Promise<void> {
  const arm = armOf(o.arm);
  const settings: MoveRequest = {
    ...DEFAULT_MOVE,
    profile: o.profile,
    space: o.space,
    duration: o.duration,
    // The page's units: °/s of the farthest joint in joint space (the planner's rad/s), cm/s on a line.
    lspbV: o.speed === undefined ? null : o.space === 'joint' ? deg(o.speed) : o.speed,
  };
  const from = startOf(arm, o);
  const r = planMove(arm, from, { x: o.to.x, y: o.to.y, phi: deg(o.to.phi) }, o.elbow, settings);
  if (!r.ok) throw refused(`the move cannot be planned: ${r.message}`);
  const m = r.move;
  const by = m.check.limitedBy;
  const limit = by ? `, nearest limit: ${by.name}'s ${by.kind === 'accel' ? 'acceleration' : by.kind}` : '';
  const summary =
    `Planned a ${m.profile} ${m.space} move from ${poseText(forward(arm, from))} to ${poseText(m.target)}: ` +
    `${+m.duration.toFixed(3)} s, ${m.traj.t.length} samples every ${m.periodS * 1000} ms; ` +
    `${pct(m.check.usage)} of the servos' speed and acceleration used${limit}.\n`;
  if (o.csv === undefined) {
    io.stdout(summary);
    return;
  }
  const text = trajectoryCsv(arm, m.traj, { units: o.units });
  await writeTextFile(io, o.csv, '--csv', text);
  // With the CSV on stdout, the summary goes to stderr so a pipe gets only the CSV.
  (o.csv === '-' ? io.stderr : io.stdout)(
    summary +
      (o.csv === '-'
        ? ''
        : `Wrote ${o.csv}: ${m.traj.t.length} rows, angles in ${o.units === 'deg' ? 'degrees' : 'radians'}.\n`),
  );
}

export function planCommand(program: Command, io: CliIo): void {
  program
    .command('plan')
    .summary('plan a move and check it against the servos; --csv writes the page’s CSV')
    .description(
      'Plan a move of the pen from --from or --start-joints (default: home) to --to, as the page’s Trajectory panel does, and check it ' +
        'against the joints’ ranges and the servos’ speed and acceleration. A move the servos cannot follow is refused ' +
        'with the reason and the shortest duration that would do (exit 1).',
    )
    .requiredOption('--to <x,y,phi>', 'the goal pose: x and y in cm, phi in degrees', parsePose)
    .option('--from <x,y,phi>', 'the start pose (default: the arm’s home, all joints 0)', parsePose)
    .option(
      '--start-joints <q1,q2,q3>',
      'start from these joints instead (degrees, within the arm’s ranges): where the page’s arm stands',
      parseJointsDeg,
    )
    .addOption(new Option('--profile <name>', 'time profile').choices(PROFILES).default(DEFAULT_MOVE.profile))
    .option('--duration <s|auto>', `seconds, or auto: as fast as the servos allow`, parseDuration, 2)
    .addOption(
      new Option('--space <space>', 'joint space, or a straight line of the pen')
        .choices(['joint', 'cartesian'])
        .default('joint'),
    )
    .addOption(
      new Option('--elbow <branch>', 'elbow branch of the IK').choices(ELBOW_PREFERENCES).default('nearest'),
    )
    .option(
      '--speed <V>',
      'LSPB cruise speed: °/s of the joint that moves farthest (joint space), cm/s along the line (cartesian)',
      numberIn(0.0001, 1000, ''),
    )
    .addOption(new Option('--units <unit>', 'angle unit of the CSV').choices(['deg', 'rad']).default('deg'))
    .addOption(new Option('--arm <preset>', 'arm model').choices(ARM_IDS).default('paper'))
    .option(
      '--csv <file>',
      'write the trajectory as CSV (- for stdout), the same bytes as the page’s Download CSV',
    )
    .addHelpText(
      'after',
      '\nExamples:\n  arm3r plan --from 21.3,0,0 --to 12,10,90 --profile quintic --duration 2 --csv out.csv\n  arm3r plan --to 16,10,45 --duration auto\n  arm3r plan --start-joints 90,-90,90 --to 12,10,90\n\nExit codes: 0 planned, 1 refused (unreachable, out of range, too fast), 2 bad usage.',
    )
    .action((o: PlanOptions) => runPlan(io, o));
}
