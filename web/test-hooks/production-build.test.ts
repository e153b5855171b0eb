/**
 * The production build carries no test hooks: main.ts installs them behind
 * `import.meta.env.MODE === 'e2e'`, and this builds the page as `npm run build` does (in memory)
 * and looks for them in every emitted script. The e2e suite, built with --mode e2e, is what
 * shows the hooks are there when they should be.
 */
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
