/**
 * The production build carries no test hooks: they come only through the e2e build's own entry
 * module (./entry.ts, which vite.config.ts puts in index.html's place of main.ts under --mode
 * e2e), and no page module imports them or sets one. This builds the page as `npm run build` does
 * (in memory) and looks for them in every emitted script, and reads the page's modules for an
 * import of the hooks. The e2e suite, built with --mode e2e, is what shows the hooks are there
 * when they should be.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build, type Rolldown } from 'vite';
import { describe, expect, it } from 'vitest';

/** Strings only the test hooks and the fault-injecting transport contain. */
const TEST_ONLY = ['__arm3r', '__serialMock', 'setNoise', 'noiseStats', 'the fault rate must be'];

async function productionScripts(): Promise<{ name: string; code: string }[]> {
  const out = await build({
    configFile: 'vite.config.ts',
    mode: 'production',
    logLevel: 'silent',
    build: { write: false, sourcemap: false },
  });
  const outputs = (Array.isArray(out) ? out : [out]) as Rolldown.RolldownOutput[];
  return outputs
    .flatMap((o) => o.output)
    .flatMap((f) =>
      f.type === 'chunk'
        ? [{ name: f.fileName, code: f.code }]
        : f.fileName.endsWith('.js')
          ? [{ name: f.fileName, code: String(f.source) }]
          : [],
    );
}

describe('the production build', () => {
  it('has no test hooks and no fault injection', { timeout: 120_000 }, async () => {
    const scripts = await productionScripts();
    expect(scripts.some((s) => s.name.includes('virtual-arduino.worker'))).toBe(true);
    expect(scripts.some((s) => s.code.includes('Virtual Arduino'))).toBe(true);
    for (const s of scripts)
      for (const word of TEST_ONLY) expect(s.code.includes(word), `${word} in ${s.name}`).toBe(false);
  });
});

const WEB = fileURLToPath(new URL('..', import.meta.url));

/** The page's own modules: web/**\/*.ts but the hooks, the tests and the type declarations. */
function pageModules(dir = WEB): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const path = join(dir, e.name);
    if (e.isDirectory()) return e.name === 'test-hooks' ? [] : pageModules(path);
    return e.name.endsWith('.ts') && !e.name.endsWith('.test.ts') && !e.name.endsWith('.d.ts') ? [path] : [];
  });
}

describe('the test hooks', () => {
  it('come only through the e2e entry module: no page module imports them or sets one', () => {
    const modules = pageModules();
    expect(modules.map((m) => relative(WEB, m))).toContain('main.ts');
    for (const m of modules) {
      const code = readFileSync(m, 'utf8');
      expect(
        /from\s+'[./]*(?:\.\.\/)*test-hooks(?:\/[^']*)?'/.test(code),
        `${relative(WEB, m)} imports the hooks`,
      ).toBe(false);
      expect(
        /window\b[^;]*\.__arm3r\w*\s*=|__arm3r\w*\s*=\s*Object\.freeze/.test(code),
        `${relative(WEB, m)} sets a hook`,
      ).toBe(false);
    }
    const html = readFileSync(join(WEB, 'index.html'), 'utf8');
    expect(html).toContain('src="./main.ts"');
    const entry = readFileSync(join(WEB, 'test-hooks', 'entry.ts'), 'utf8');
    expect(entry).toMatch(/from '\.\.\/main'/);
  });
});
