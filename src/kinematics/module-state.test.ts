/**
 * No hidden module state in kinematics, arm and trajectory: every scratch record belongs to an
 * explicit object (ArmSolver, an IkBranches the caller passes, a path's own record), so two
 * callers never share working memory. What may stay at module level is fixed data (frozen
 * constants, functions) and the identity-keyed memos of pure checks over immutable objects (a
 * WeakMap or WeakSet: no caller can tell they are there).
 */
import { readFileSync, readdirSync } from 'node:fs';
import { join, relative } from 'node:path';
import ts from 'typescript';
import { describe, expect, it } from 'vitest';

const ROOT = join(__dirname, '..', '..');
const DIRS = ['src/kinematics', 'src/arm', 'src/trajectory'];
const MEMOS = new Set(['WeakMap', 'WeakSet']);

/** `file:line name` of every module-level `let`/`var`, and of every `const` made with `new` (but a memo). */
function moduleState(root: string, dirs: readonly string[]): string[] {
  const found: string[] = [];
  for (const dir of dirs) {
    for (const name of readdirSync(join(root, dir))) {
      if (!name.endsWith('.ts') || name.endsWith('.test.ts')) continue;
      const path = join(root, dir, name);
      const src = ts.createSourceFile(path, readFileSync(path, 'utf8'), ts.ScriptTarget.Latest, true);
      for (const st of src.statements) {
        if (!ts.isVariableStatement(st)) continue;
        const mutable = !(st.declarationList.flags & ts.NodeFlags.Const);
        for (const d of st.declarationList.declarations) {
          const init = d.initializer;
          const made =
            init !== undefined &&
            ts.isNewExpression(init) &&
            !(ts.isIdentifier(init.expression) && MEMOS.has(init.expression.text));
          if (mutable || made) {
            const line = src.getLineAndCharacterOfPosition(d.getStart()).line + 1;
            found.push(`${relative(root, path)}:${line} ${d.name.getText()}`);
          }
        }
      }
    }
  }
  return found;
}

/** Files outside src/kinematics that import its private modules (the IK engine, the chain's numbers). */
function privateImports(root: string): string[] {
  const found: string[] = [];
  const walk = (dir: string) => {
    for (const e of readdirSync(join(root, dir), { withFileTypes: true })) {
      const rel = join(dir, e.name);
      if (e.isDirectory()) {
        if (rel !== join('src', 'kinematics')) walk(rel);
      } else if (e.name.endsWith('.ts') && !e.name.endsWith('.test.ts')) {
        const text = readFileSync(join(root, rel), 'utf8');
        for (const m of text.matchAll(/from '[./]*kinematics\/(branches|params)'/g))
          found.push(`${rel} ${m[1]}`);
      }
    }
  };
  walk('src');
  return found;
}

describe('no hidden module state', () => {
  it('kinematics, arm and trajectory keep no mutable module-level caches or scratch records', () => {
    expect(moduleState(ROOT, DIRS)).toEqual([]);
  });

  it('what is private to kinematics stays inside it: the IK engine and the chain numbers', () => {
    expect(privateImports(ROOT)).toEqual([]);
  });
});
