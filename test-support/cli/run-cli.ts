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

export async function runCli(argv: readonly string[], cwd: string): Promise<CliRun> {
  let out = '';
  let err = '';
  const code = await main(argv, { stdout: (t) => (out += t), stderr: (t) => (err += t), cwd });
  return { code, out, err };
}

/** A fresh directory for a test's files. */
export const scratchDir = () => mkdtempSync(join(tmpdir(), 'arm3r-cli-'));
