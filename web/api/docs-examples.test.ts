/**
 * The examples of docs/api.md, checked so that they cannot go stale. A block marked with
 *
 *   <!-- api-example -->          a ```js or ```ts block of calls: type-checked (strict) as the
 *                                 body of an async function, against web/public/arm3r-api.d.ts,
 *                                 with `arm3r` the page's global and, for Playwright, `page` and
 *                                 `expect` from @playwright/test;
 *   <!-- api-example: state -->   a ```ts object: type-checked as a `State`;
 *   <!-- api-example: program --> a ```json program: read by the page's own parseProgram
 *                                 (src/program), which must accept it, and type-checked as a
 *                                 `Program`.
 *
 * The TypeScript compiler runs in-process on virtual files (nothing is written); every error is
 * reported with the example's line in docs/api.md.
 */
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import ts from 'typescript';
import { describe, expect, it } from 'vitest';
import { parseProgram } from '../../src/program';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '../..');
const DOC = join(ROOT, 'docs/api.md');

type Kind = 'code' | 'state' | 'program';
interface Example {
  readonly kind: Kind;
  /** The line of docs/api.md the block's first line of code is on (1-based). */
  readonly line: number;
  readonly code: string;
}

function apiExamples(markdown: string): Example[] {
  const lines = markdown.split('\n');
  const out: Example[] = [];
  for (let i = 0; i < lines.length; i++) {
    const m = /^<!-- api-example(?:: (state|program))? -->$/.exec(lines[i]!.trim());
    if (!m) continue;
    const fence = lines[i + 1] ?? '';
    if (!/^```(js|ts|json)$/.test(fence))
      throw new Error(`docs/api.md:${i + 2}: the marker must precede a code block`);
    const end = lines.indexOf('```', i + 2);
    if (end < 0) throw new Error(`docs/api.md:${i + 2}: the block is not closed`);
    out.push({
      kind: (m[1] as Kind | undefined) ?? 'code',
      line: i + 3,
      code: lines.slice(i + 2, end).join('\n'),
    });
    i = end;
  }
  return out;
}

/** Each example as a TypeScript module: a preamble of one line, then the code as written. */
function asModule(ex: Example): string {
  const api = JSON.stringify(join(ROOT, 'web/public/arm3r-api'));
  const preamble =
    `import type { Arm3r, Program, State } from ${api}; import { expect, type Page } from '@playwright/test'; ` +
    `declare const arm3r: Arm3r; declare const page: Page; void expect; void page; void arm3r; `;
  switch (ex.kind) {
    case 'code':
      return `${preamble}export async function example(): Promise<void> {\n${ex.code}\n}\n`;
    case 'state':
      return `${preamble}export const state: State =\n${ex.code};\n`;
    case 'program':
      return `${preamble}export const program: Program =\n${ex.code};\n`;
  }
}

/** Type-checks the modules together; the diagnostics as "docs/api.md:<line>: <message>". */
function typeCheck(examples: readonly Example[]): string[] {
  const options: ts.CompilerOptions = {
    target: ts.ScriptTarget.ES2022,
    module: ts.ModuleKind.ESNext,
    moduleResolution: ts.ModuleResolutionKind.Bundler,
    lib: ['lib.es2022.d.ts', 'lib.dom.d.ts'],
    types: [],
    strict: true,
    noEmit: true,
    skipLibCheck: true,
  };
  const files = new Map(examples.map((ex, k) => [join(ROOT, 'docs', `api-example-${k}.ts`), ex]));
  const host = ts.createCompilerHost(options);
  const { getSourceFile, fileExists, readFile } = host;
  host.fileExists = (f) => files.has(f) || fileExists.call(host, f);
  host.readFile = (f) => (files.has(f) ? asModule(files.get(f)!) : readFile.call(host, f));
  host.getSourceFile = (f, v, ...rest) =>
    files.has(f)
      ? ts.createSourceFile(f, asModule(files.get(f)!), v, true)
      : getSourceFile.call(host, f, v, ...rest);
  const program = ts.createProgram([...files.keys()], options, host);
  return ts.getPreEmitDiagnostics(program).map((d) => {
    const text = ts.flattenDiagnosticMessageText(d.messageText, '\n');
    const ex = d.file && files.get(d.file.fileName);
    if (!ex || d.start === undefined) return text;
    const { line } = d.file!.getLineAndCharacterOfPosition(d.start);
    return `docs/api.md:${ex.line + line - 1}: ${text}`;
  });
}

describe('docs/api.md: the marked examples', () => {
  const examples = apiExamples(readFileSync(DOC, 'utf8'));

  it('are there: calls, the Playwright test, the state and a program', () => {
    expect(examples.map((e) => e.kind).sort()).toEqual(['code', 'code', 'program', 'state']);
  });

  it('type-check against web/public/arm3r-api.d.ts', { timeout: 180_000 }, () => {
    expect(typeCheck(examples)).toEqual([]);
  });

  it('a stale example fails: a call that is not in the API, a state field of the wrong type', () => {
    const bad: Example[] = [
      { kind: 'code', line: 1, code: "await arm3r.moveTo({ x: 12, y: 10 });\nawait arm3r.jump('high');" },
      { kind: 'state', line: 10, code: "{ pen: 'sideways' }" },
    ];
    const errors = typeCheck(bad);
    expect(errors.some((e) => e.startsWith('docs/api.md:1: ') && /phi/.test(e))).toBe(true);
    expect(errors.some((e) => e.startsWith('docs/api.md:2: ') && /jump/.test(e))).toBe(true);
    expect(errors.some((e) => e.startsWith('docs/api.md:10: '))).toBe(true);
  });

  it('the program is one the page reads', () => {
    for (const ex of examples.filter((e) => e.kind === 'program')) {
      const r = parseProgram(ex.code);
      expect(r.ok ? 'ok' : `docs/api.md:${ex.line}: ${r.message}`).toBe('ok');
    }
  });
});
