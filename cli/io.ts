/**
 * What a command touches outside itself: its output streams, files and the directory it runs in.
 * The bin (arm3r.mjs) passes Node's; tests pass their own, so every command runs in a test as it
 * does in a terminal, without spawning a process.
 */
import { readFile, stat, writeFile } from 'node:fs/promises';
import { resolve } from 'node:path';
import { usage } from './exit-codes';

export interface CliIo {
  /** Results (a CSV asked for with `-`, the LCD, where the arm ended). */
  readonly stdout: (text: string) => void;
  /** Progress, warnings and errors. */
  readonly stderr: (text: string) => void;
  /** Relative paths are resolved against it. */
  readonly cwd: string;
  /** Aborted when the user interrupts (Ctrl-C): a run on a board stops the arm first. */
  readonly interrupt?: AbortSignal;
}

export function nodeIo(): CliIo {
  const interrupt = new AbortController();
  // The first Ctrl-C asks the command to stop the arm and end; a second one ends the process.
  process.once('SIGINT', () => {
    interrupt.abort('interrupted (Ctrl-C)');
    process.once('SIGINT', () => process.exit(130));
  });
  return {
    stdout: (t) => void process.stdout.write(t),
    stderr: (t) => void process.stderr.write(t),
    cwd: process.cwd(),
    interrupt: interrupt.signal,
  };
}

/**
 * A text file, refused before it is read when it is larger than `maxBytes` (every input is
 * bounded), with the option's name in the message.
 */
export async function readTextFile(io: CliIo, path: string, what: string, maxBytes: number): Promise<string> {
  const full = resolve(io.cwd, path);
  let size: number;
  try {
    const s = await stat(full);
    if (!s.isFile()) throw usage(`${what}: ${path} is not a file`);
    size = s.size;
  } catch (e) {
    if (e instanceof Error && e.name === 'CliError') throw e;
    throw usage(`${what}: cannot read ${path} (${(e as NodeJS.ErrnoException).code ?? String(e)})`);
  }
  if (size > maxBytes)
    throw usage(`${what}: ${path} is ${size} bytes; at most ${maxBytes} bytes are allowed`);
  return readFile(full, 'utf8');
}

/** Writes `text` to `path`, or to stdout when the path is `-`. */
export async function writeTextFile(io: CliIo, path: string, what: string, text: string): Promise<void> {
  if (path === '-') {
    io.stdout(text);
    return;
  }
  try {
    await writeFile(resolve(io.cwd, path), text, 'utf8');
  } catch (e) {
    throw usage(`${what}: cannot write ${path} (${(e as NodeJS.ErrnoException).code ?? String(e)})`);
  }
}
