/**
 * The command line's exit codes, for scripts (docs/cli.md):
 *
 *   0  done
 *   1  refused: a plan, a program or a writing job the arm cannot do (out of reach, beyond a
 *      joint's range, faster than the servos), or a program file that is not a valid program
 *   2  bad usage: an unknown command or option, a value out of its range, a file that cannot be read
 *   3  the link or the board failed: no port, no answer, the board reset or faulted, flashing failed
 */
export const EXIT = Object.freeze({ ok: 0, refused: 1, usage: 2, link: 3 } as const);
export type ExitCode = (typeof EXIT)[keyof typeof EXIT];

/** An error the command line reports in one message and ends with `code`. */
export class CliError extends Error {
  constructor(
    message: string,
    readonly code: ExitCode,
  ) {
    super(message);
    this.name = 'CliError';
  }
}

/** Bad usage (exit 2): what was wrong and what is allowed. */
export const usage = (message: string) => new CliError(message, EXIT.usage);
/** The arm cannot do it (exit 1). */
export const refused = (message: string) => new CliError(message, EXIT.refused);
/** The link or the board failed (exit 3). */
export const linkFailure = (message: string) => new CliError(message, EXIT.link);
