/**
 * The command line run in-process for tests: cli/main.ts's `main` with the arguments and its own
 * output streams, in a directory of the test's, so each command, its messages and its exit code
 * are checked without spawning a process.
 */
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { main } from '../../cli/main';

export interface CliRun {
  readonly code: number;
  readonly out: string;
  readonly err: string;
}

/** @param onErr sees stderr as it grows (a test interrupts the run at a step, say) */
export async function runCli(
  argv: readonly string[],
  cwd: string,
  options: { interrupt?: AbortSignal; onErr?: (soFar: string) => void } = {},
): Promise<CliRun> {
  let out = '';
  let err = '';
  const code = await main(argv, {
    stdout: (t) => (out += t),
    stderr: (t) => {
      err += t;
      options.onErr?.(err);
    },
    cwd,
    ...(options.interrupt ? { interrupt: options.interrupt } : {}),
  });
  return { code, out, err };
}

/** A fresh directory for a test's files. */
export const scratchDir = () => mkdtempSync(join(tmpdir(), 'arm3r-cli-'));
