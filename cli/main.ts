/**
 * The Arm3R command line: `arm3r plan | write | run | flash`, for a teacher at a terminal and for
 * scripts. One entry point, `main(argv, io)`, that returns the exit code (exit-codes.ts) and
 * writes only through `io`, so tests run it in-process with their own streams.
 *
 * Arguments are parsed by commander: help for every command, choices and required options
 * checked with messages that name the option and the allowed values; its errors become exit 2.
 */
import { Command, CommanderError } from 'commander';
import { planCommand } from './commands/plan';
import { writeCommand } from './commands/write';
import { runCommand } from './commands/run';
import { flashCommand } from './commands/flash';
import { CliError, EXIT, type ExitCode } from './exit-codes';
import type { CliIo } from './io';
import { InputError } from '../src/errors';

const VERSION = '0.1.0';

function buildProgram(io: CliIo): Command {
  const program = new Command('arm3r')
    .description(
      'Arm3R from the command line: plan and check moves, write text, run programs on the Virtual Arduino ' +
        'or a real Mega 2560, and flash its firmware. Units as on the page: cm, degrees, seconds.',
    )
    .version(VERSION, '-V, --version')
    .showHelpAfterError('(add --help for the options)')
    .configureOutput({ writeOut: io.stdout, writeErr: io.stderr })
    .exitOverride()
    .addHelpText(
      'after',
      '\nExit codes: 0 ok, 1 refused (the arm cannot do it), 2 bad usage, 3 link or board failure.\nSee docs/cli.md.',
    );
  // Subcommands made after these calls inherit the output and exitOverride settings.
  planCommand(program, io);
  writeCommand(program, io);
  runCommand(program, io);
  flashCommand(program, io);
  return program;
}

/** Runs the command line on `argv` (without node and the script); resolves to the exit code. */
export async function main(argv: readonly string[], io: CliIo): Promise<ExitCode> {
  const program = buildProgram(io);
  if (argv.length === 0) {
    program.outputHelp({ error: true });
    return EXIT.usage;
  }
  try {
    await program.parseAsync([...argv], { from: 'user' });
    return EXIT.ok;
  } catch (e) {
    if (e instanceof CommanderError) {
      // --help and --version end with code 0; everything else commander refuses is bad usage.
      if (e.code === 'commander.unknownCommand')
        io.stderr(`the commands are: ${program.commands.map((c) => c.name()).join(', ')}\n`);
      return e.exitCode === 0 ? EXIT.ok : EXIT.usage;
    }
    if (e instanceof CliError) {
      io.stderr(`arm3r: ${e.message}\n`);
      return e.code;
    }
    // src/ refuses bad input with an InputError naming the field: the user's input, bad usage.
    if (e instanceof InputError) {
      io.stderr(`arm3r: ${e.message}\n`);
      return EXIT.usage;
    }
    io.stderr(`arm3r: ${e instanceof Error ? e.message : String(e)}\n`);
    return EXIT.link;
  }
}
