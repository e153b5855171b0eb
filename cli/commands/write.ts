/**
 * `arm3r write TEXT`: text planned as the page's Writing panel plans it (src/writing's
 * buildWriting: the font, the writing area, the reach and servo checks, pen lifts), from the arm's
 * home or --start-joints (start.ts); --svg writes the strokes as the panel's Export SVG does
 * (toSvg), --csv the setpoints the arm would be streamed (setpointsCsv). Text the arm cannot write
 * is refused (exit 1).
 */
import { Option, type Command } from 'commander';
import { deg } from '../../src/arm';
import { setpointsCsv, type AngleUnit } from '../../src/export';
import { MAX_LETTER_CM, MIN_LETTER_CM } from '../../src/program/validate';
import { DEFAULT_AREA, FONTS, WRITING_MAX_TEXT_CHARS, toSvg, type FontId } from '../../src/writing';
import { buildWriting } from '../../src/writing/job';
import { ARM_IDS, MAX_ABS_CM, armOf, numberIn, parseJointsDeg } from '../args';
import { refused, usage } from '../exit-codes';
import { writeTextFile, type CliIo } from '../io';
import { startJoints } from '../start';

interface WriteOptions {
  font: FontId;
  height: number;
  x: number;
  y: number;
  angle: number;
  corners: 'blend' | 'stop';
  arm: string;
  startJoints?: [number, number, number];
  units: AngleUnit;
  svg?: string;
  csv?: string;
}

export async function runWrite(io: CliIo, text: string, o: WriteOptions): Promise<void> {
  // Empty text is a bad argument, as text too long is (exit 2), not a job the arm cannot do.
  if (/^\s*$/.test(text))
    throw usage(
      `TEXT is empty: give the text to write, 1 to ${WRITING_MAX_TEXT_CHARS} characters (quote it)`,
    );
  if (text.length > WRITING_MAX_TEXT_CHARS)
    throw usage(`TEXT is ${text.length} characters long; at most ${WRITING_MAX_TEXT_CHARS} are allowed`);
  const arm = armOf(o.arm);
  const b = buildWriting(arm, {
    source: { kind: 'text', text, font: o.font },
    area: { x: o.x, y: o.y, angle: deg(o.angle), letterHeight: o.height },
    phi: 'auto',
    corners: o.corners,
    start: startJoints(arm, o.startJoints),
  });
  if (!b.ok) throw refused(`cannot write ${JSON.stringify(text)}: ${b.message}`);
  const p = b.plan;
  if (o.svg !== undefined)
    await writeTextFile(io, o.svg, '--svg', toSvg(b.strokes, { title: `Arm3R: ${text}` }));
  if (o.csv !== undefined)
    await writeTextFile(io, o.csv, '--csv', setpointsCsv(arm, p.plan, { units: o.units }));
  const toStdout = o.svg === '-' || o.csv === '-';
  const files = [o.svg, o.csv].filter((f) => f !== undefined && f !== '-');
  (toStdout ? io.stderr : io.stdout)(
    `Planned ${JSON.stringify(text)} in ${o.height} cm letters (${FONTS[o.font].name}): ${b.strokes.length} strokes, ` +
      `${+p.inkCm.toFixed(1)} cm of ink, ${+p.durationS.toFixed(2)} s (${+p.drawS.toFixed(2)} s drawing), ` +
      `${p.plan.setpoints.length} setpoints; the pen within ${+(p.maxDeviationCm * 10).toFixed(3)} mm of the strokes.\n` +
      (files.length ? `Wrote ${files.join(' and ')}.\n` : ''),
  );
}

export function writeCommand(program: Command, io: CliIo): void {
  const cm = numberIn(-MAX_ABS_CM, MAX_ABS_CM, 'cm');
  program
    .command('write')
    .summary('plan text as the pen writes it; --svg and --csv write what would be drawn')
    .description(
      'Plan TEXT as the page’s Writing panel does, from the arm’s home (or --start-joints): the strokes of the font placed in the ' +
        'writing area, checked against the arm’s reach and the servos. Text the arm cannot write is refused (exit 1).',
    )
    .argument('<text>', `what to write (at most ${WRITING_MAX_TEXT_CHARS} characters; quote it)`)
    .addOption(
      new Option(
        '--font <font>',
        'arm3r: our capitals and digits; hershey: Hershey Simplex, all printable ASCII',
      )
        .choices(Object.keys(FONTS))
        .default('arm3r'),
    )
    .option('--height <cm>', 'letter height', numberIn(MIN_LETTER_CM, MAX_LETTER_CM, 'cm'), 2)
    .option('--x <cm>', 'centre of the writing area, x', cm, DEFAULT_AREA.x)
    .option('--y <cm>', 'centre of the writing area, y', cm, DEFAULT_AREA.y)
    .option('--angle <deg>', 'direction of the baseline', numberIn(-180, 180, 'degrees'), 0)
    .addOption(
      new Option('--corners <how>', 'blend corners, or stop at each')
        .choices(['blend', 'stop'])
        .default('blend'),
    )
    .addOption(new Option('--arm <preset>', 'arm model').choices(ARM_IDS).default('paper'))
    .option(
      '--start-joints <q1,q2,q3>',
      'where the arm starts (degrees, within the arm’s ranges; default: its home)',
      parseJointsDeg,
    )
    .addOption(new Option('--units <unit>', 'angle unit of the CSV').choices(['deg', 'rad']).default('deg'))
    .option('--svg <file>', 'write the strokes as SVG in cm (- for stdout)')
    .option('--csv <file>', 'write the setpoints (t, joints, pen, pen position) as CSV (- for stdout)')
    .addHelpText(
      'after',
      '\nExamples:\n  arm3r write "HELLO 42" --svg out.svg\n  arm3r write "hello" --font hershey --height 1 --csv hello.csv\n  arm3r write "HI" --start-joints 90,-90,90 --csv hi.csv\n\nExit codes: 0 planned, 1 refused (a character the font lacks, out of reach), 2 bad usage (an empty or too long TEXT, an option out of range).',
    )
    .action((text: string, o: WriteOptions) => runWrite(io, text, o));
}
