/**
 * `arm3r run PROGRAM.json`: a program file (the Program panel's Export, `window.arm3r`'s
 * runProgram, the same schema: src/program) run on the Virtual Arduino (--virtual: our real
 * firmware in avr8js, here in Node, on simulated time) or a real board (--port, through the
 * serialport package), through the page's own link (src/link's SerialLinkConnection). Prints what
 * the LCD shows and where the arm ended.
 */
import { Option, type Command } from 'commander';
import type { ArmModel } from '../../src/arm';
import type { LinkStatus } from '../../src/connection/types';
import { forward } from '../../src/kinematics';
import { SerialLinkConnection } from '../../src/link/connection';
import { MAX_PROGRAM_CHARS, parseProgram, type Program } from '../../src/program';
import { ARM_IDS, armOf, numberIn } from '../args';
import { EXIT, linkFailure, refused, usage } from '../exit-codes';
import { shippedHex } from '../firmware-files';
import { jointsText, poseText } from '../format';
import { readTextFile, type CliIo } from '../io';
import { openSerialPort, type SerialTransport } from '../link/serial-transport';
import { realClock, type Clock } from '../../src/clock';
import { BoardDesk } from '../../src/virtual-arduino/desk';
import { runProgramOn, type ProgramRunHooks } from '../program-run';

interface RunOptions {
  virtual?: boolean;
  port?: string;
  baud: number;
  arm: string;
  json?: boolean;
}

/** What the run ended with, as printed (and as --json gives it). */
export interface RunSummary {
  readonly program: string;
  readonly steps: number;
  readonly plannedS: number;
  readonly link: string;
  readonly firmware: string | null;
  /** The LCD's rows, or null when it cannot be read (a real board). */
  readonly lcd: readonly string[] | null;
  /** Commanded joints at the end, degrees; measured (potentiometers), degrees, when reported. */
  readonly jointsDeg: readonly number[];
  readonly measuredDeg: readonly number[] | null;
  /** The pen's pose from the commanded joints: cm, cm, degrees. */
  readonly pose: { readonly x: number; readonly y: number; readonly phi: number };
  readonly pen: 'up' | 'down';
}

/** Board time allowed to open the link: the reset, the firmware's start, its banner. */
const OPEN_MS = 10_000;
/** Board time after the last step: the servos settle, the LCD shows the last pose. */
const SETTLE_MS = 600;

const rd = (v: number, d = 4) => Number(v.toFixed(d)) || 0;
const toDegs = (q: readonly number[]) => q.map((v) => rd((v * 180) / Math.PI));

async function loadProgram(io: CliIo, file: string): Promise<Program> {
  // A little over the schema's limit, so an oversized file is named by parseProgram's own message.
  const text = await readTextFile(io, file, 'PROGRAM', MAX_PROGRAM_CHARS * 4 + 1024);
  const p = parseProgram(text);
  if (!p.ok) throw refused(`${file} is not a program this version runs: ${p.message}`);
  return p.program;
}

function progressHooks(io: CliIo): ProgramRunHooks {
  return {
    ...(io.interrupt ? { signal: io.interrupt } : {}),
    onChecked: (n, s) => io.stderr(`checked: ${n} steps, ${+s.toFixed(2)} s of motion; running\n`),
    onStep: (step, i, n) => io.stderr(`step ${i + 1}/${n}: ${step.label}\n`),
  };
}

function summarise(
  arm: ArmModel,
  program: Program,
  link: string,
  status: LinkStatus,
  run: { steps: number; durationS: number },
  lcd: readonly string[] | null,
): RunSummary {
  const q = status.commanded;
  if (!q) throw linkFailure('the board did not report where the arm is');
  const p = forward(arm, q);
  const fw = status.firmware;
  return {
    program: program.name,
    steps: run.steps,
    plannedS: rd(run.durationS, 3),
    link,
    firmware: fw ? `${fw.name} ${fw.version}, protocol ${fw.protocol}` : null,
    lcd,
    jointsDeg: toDegs(q),
    measuredDeg: status.measured ? toDegs(status.measured) : null,
    pose: { x: rd(p.x), y: rd(p.y), phi: rd((p.phi * 180) / Math.PI) },
    pen: status.pen,
  };
}

function printSummary(io: CliIo, s: RunSummary, status: LinkStatus, arm: ArmModel, json: boolean): void {
  if (json) {
    io.stdout(JSON.stringify(s, null, 2) + '\n');
    return;
  }
  const lines = [
    `Ran “${s.program}”: ${s.steps} steps, ${s.plannedS} s planned, on ${s.link}${s.firmware ? `; firmware ${s.firmware}` : ''}.`,
  ];
  if (s.lcd) {
    lines.push('The LCD shows:', ...s.lcd.map((r) => `  |${r}|`));
  } else lines.push('The LCD cannot be read over the serial link: look at the board.');
  lines.push(`The arm ended at ${jointsText(status.commanded!)} (commanded)`);
  if (status.measured) lines.push(`  measured by the potentiometers: ${jointsText(status.measured)}`);
  lines.push(`The pen is ${s.pen} at ${poseText(forward(arm, status.commanded!))}.`);
  io.stdout(lines.join('\n') + '\n');
}

async function runVirtual(io: CliIo, arm: ArmModel, program: Program, json: boolean): Promise<void> {
  const desk = new BoardDesk(await shippedHex(), { failure: linkFailure });
  const link = 'the Virtual Arduino (Arm3R firmware in avr8js)';
  const c = new SerialLinkConnection({
    kind: 'virtual-arduino',
    label: link,
    arm,
    openTransport: async () => desk.openTransport(),
    session: { clock: desk.clock },
  });
  try {
    await desk.settle(c.open(), OPEN_MS, 'connecting to the Virtual Arduino');
  } catch (e) {
    throw linkFailure(`the Virtual Arduino did not start: ${e instanceof Error ? e.message : String(e)}`);
  }
  // The limit grows to the planned motion once the program is checked (twice it, plus 30 s).
  let limitMs = 60_000;
  const hooks = progressHooks(io);
  const run = await desk.settle(
    runProgramOn(c, arm, program, desk.clock, {
      ...hooks,
      onChecked: (n, s) => {
        limitMs = 30_000 + 2000 * s;
        hooks.onChecked?.(n, s);
      },
    }),
    () => limitMs,
    'the program',
  );
  await desk.run(SETTLE_MS);
  const status = c.status();
  const summary = summarise(arm, program, link, status, run, desk.telemetry().lcd);
  await desk.settle(c.close(), 2000, 'closing the link');
  printSummary(io, summary, status, arm, json);
}

/** A board on a serial port: the transport, and the clock the link's timers run on. */
export interface PortBoard {
  readonly transport: SerialTransport;
  readonly path: string;
  /** Default the wall clock (a real board); a test passes a simulated board's. */
  readonly clock?: Clock;
}

/** Runs `program` on the Arm3R firmware at the other end of `board`'s transport. */
export async function runOnBoard(
  io: CliIo,
  arm: ArmModel,
  program: Program,
  board: PortBoard,
  json: boolean,
) {
  const { transport, path } = board;
  const clock = board.clock ?? realClock;
  const link = `the board on ${path}`;
  const c = new SerialLinkConnection({
    kind: 'webserial',
    label: link,
    arm,
    openTransport: async () => transport,
    session: { clock },
  });
  try {
    await c.open();
  } catch (e) {
    await transport.close();
    throw linkFailure(`no Arm3R firmware answered on ${path}: ${e instanceof Error ? e.message : String(e)}`);
  }
  // Ctrl-C: E-STOP first (the arm holds where it is, latched), then the run ends with exit 3.
  const onInterrupt = () => c.stop();
  io.interrupt?.addEventListener('abort', onInterrupt);
  try {
    const run = await runProgramOn(c, arm, program, clock, progressHooks(io));
    await new Promise((r) => clock.setTimeout(() => r(undefined), SETTLE_MS));
    const status = c.status();
    printSummary(io, summarise(arm, program, link, status, run, null), status, arm, json);
  } finally {
    io.interrupt?.removeEventListener('abort', onInterrupt);
    await c.close();
  }
}

export async function runRun(io: CliIo, file: string, o: RunOptions): Promise<void> {
  if (!o.virtual === !o.port)
    throw usage(
      'say where to run it: --virtual (the Virtual Arduino, no board) or --port <path> (a real board), one of them',
    );
  const arm = armOf(o.arm);
  const program = await loadProgram(io, file);
  if (o.port)
    await runOnBoard(
      io,
      arm,
      program,
      { transport: await openSerialPort(o.port, o.baud), path: o.port },
      o.json ?? false,
    );
  else await runVirtual(io, arm, program, o.json ?? false);
}

export function runCommand(program: Command, io: CliIo): void {
  program
    .command('run')
    .summary('run a program file on the Virtual Arduino or a real board')
    .description(
      'Run PROGRAM (a JSON program, as the Program panel exports it) on the Virtual Arduino (our real firmware in ' +
        'avr8js, on simulated time: as fast as this machine runs it) or on a board on a serial port. The whole ' +
        'program is checked before anything moves. Prints what the LCD shows and where the arm ended.',
    )
    .argument('<program>', 'the program file (.json)')
    .option('--virtual', 'run it on the Virtual Arduino')
    .option('--port <path>', 'run it on the board on this serial port (e.g. /dev/ttyACM0, COM3)')
    .option('--baud <rate>', 'serial speed of --port', numberIn(1200, 2_000_000, 'baud'), 115200)
    .addOption(new Option('--arm <preset>', 'arm model').choices(ARM_IDS).default('paper'))
    .option('--json', 'print the result as JSON (LCD rows, joints in degrees, pose in cm and degrees)')
    .addHelpText(
      'after',
      `\nExamples:\n  arm3r run examples/square.program.json --virtual\n  arm3r run lesson.json --port /dev/ttyACM0\n\nExit codes: 0 ran, 1 refused (not a program, a step out of reach or too fast: nothing moved),\n${EXIT.usage} bad usage, ${EXIT.link} the link or the board failed (no answer, a step not finished).`,
    )
    .action((file: string, o: RunOptions) => runRun(io, file, o));
}
