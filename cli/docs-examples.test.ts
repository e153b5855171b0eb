/**
 * The examples of docs/cli.md, run: every ```console block marked `<!-- cli-example -->` is a
 * list of `$ npx arm3r …` lines, each followed by what the terminal shows (stderr and stdout in the
 * order written; then the exit code when the line ends with `; echo $?`). Each command runs
 * in-process from the repository's root through cli/main.ts's `main`, and its output must match:
 * exactly, except that `…` matches any text within a line and a line of `…` alone any number of
 * lines (docs/cli.md says what it may stand for: what varies between runs and machines).
 */
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { main } from './main';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const MARKER = '<!-- cli-example -->';

interface DocExample {
  /** The command line as written after `$ `. */
  readonly line: string;
  readonly argv: readonly string[];
  /** The line ends with `; echo $?`: the exit code is the last line of the output. */
  readonly echoCode: boolean;
  /** The expected output lines. */
  readonly expected: readonly string[];
}

/** The words of a command line, shell-like: blanks separate them, '…' and "…" quote. */
function shellWords(line: string): string[] {
  const words: string[] = [];
  let word: string | null = null;
  for (let i = 0; i < line.length; i++) {
    const c = line[i]!;
    if (c === ' ' || c === '\t') {
      if (word !== null) words.push(word);
      word = null;
    } else if (c === "'" || c === '"') {
      const end = line.indexOf(c, i + 1);
      if (end < 0) throw new Error(`unclosed ${c} in: ${line}`);
      word = (word ?? '') + line.slice(i + 1, end);
      i = end;
    } else word = (word ?? '') + c;
  }
  if (word !== null) words.push(word);
  return words;
}

/** The marked examples of a markdown text, in order. */
function docExamples(markdown: string): DocExample[] {
  const lines = markdown.split('\n');
  const out: DocExample[] = [];
  for (let i = 0; i < lines.length; i++) {
    if (lines[i]!.trim() !== MARKER) continue;
    if (lines[i + 1] !== '```console')
      throw new Error(`line ${i + 2}: ${MARKER} must precede a \`\`\`console block`);
    let k = i + 2;
    let current: { line: string; expected: string[] } | null = null;
    const flush = () => {
      if (!current) return;
      const echoCode = / ; echo \$\?$/.test(current.line);
      const words = shellWords(current.line.replace(/ ; echo \$\?$/, ''));
      if (words[0] !== 'npx' || words[1] !== 'arm3r')
        throw new Error(`an example must run npx arm3r, got: ${current.line}`);
      out.push({ line: current.line, argv: words.slice(2), echoCode, expected: current.expected });
    };
    for (; k < lines.length && lines[k] !== '```'; k++) {
      const l = lines[k]!;
      if (l.startsWith('$ ')) {
        flush();
        current = { line: l.slice(2), expected: [] };
      } else if (current) current.expected.push(l);
      else throw new Error(`line ${k + 1}: an example block starts with a $ line`);
    }
    flush();
    i = k;
  }
  return out;
}

/** The expected lines as one anchored pattern: `…` any text in a line, a `…` line any lines. */
function outputPattern(expected: readonly string[]): RegExp {
  const escape = (s: string) => s.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
  const body = expected
    .map((l) => (l === '…' ? '(?:[^\\n]*\\n)*?' : l.split('…').map(escape).join('[^\\n]*') + '\\n'))
    .join('');
  return new RegExp(`^${body}$`, 'u');
}

/** Runs one command as the terminal would show it: stderr and stdout in order, then the code. */
async function terminal(ex: DocExample): Promise<string> {
  let shown = '';
  const code = await main(ex.argv, { stdout: (t) => (shown += t), stderr: (t) => (shown += t), cwd: ROOT });
  if (shown !== '' && !shown.endsWith('\n')) shown += '\n';
  return ex.echoCode ? `${shown}${code}\n` : shown;
}

describe('the marker convention', () => {
  it('reads commands, quotes, the exit code and the expected lines; … matches only what it stands for', () => {
    const md = ['x', MARKER, '```console', "$ npx arm3r write '' ; echo $?", 'a … b', '…', '2', '```'].join(
      '\n',
    );
    const [ex] = docExamples(md);
    expect(ex).toEqual({
      line: "npx arm3r write '' ; echo $?",
      argv: ['write', ''],
      echoCode: true,
      expected: ['a … b', '…', '2'],
    });
    const p = outputPattern(ex!.expected);
    expect(p.test('a x y b\n2\n')).toBe(true);
    expect(p.test('a - b\nmore\nlines\n2\n')).toBe(true);
    expect(p.test('a - b\n2\n')).toBe(true);
    expect(p.test('a x y c\n2\n')).toBe(false);
    expect(p.test('a b\n3\n')).toBe(false);
    expect(shellWords(`plan --to "12,10,90" 'a b'c`)).toEqual(['plan', '--to', '12,10,90', 'a bc']);
    expect(() => docExamples([MARKER, '```sh', '```'].join('\n'))).toThrow(/must precede/);
  });
});

describe('docs/cli.md: every marked example runs as written', () => {
  const examples = docExamples(readFileSync(join(ROOT, 'docs/cli.md'), 'utf8'));
  it('has the examples (plan, write, run, flash)', () => {
    const commands = new Set(examples.map((e) => e.argv[0]));
    expect([...commands].sort()).toEqual(['flash', 'plan', 'run', 'write']);
  });
  // The Virtual Arduino runs on simulated time: slow on a busy machine, never different.
  for (const ex of examples) {
    it(`$ ${ex.line}`, { timeout: 600_000 }, async () => {
      const shown = await terminal(ex);
      const pattern = outputPattern(ex.expected);
      if (!pattern.test(shown)) expect(shown).toBe(ex.expected.join('\n') + '\n');
    });
  }
});
