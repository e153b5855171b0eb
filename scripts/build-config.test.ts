/** What `npm run build` puts in dist/, from the configuration Vite resolves for a production build. */
import { resolveConfig } from 'vite';
import { describe, expect, it } from 'vitest';

describe('the production build (vite.config.ts)', () => {
  it('ships no source maps: neither files in dist/ nor references to them', async () => {
    const config = await resolveConfig(
      { configFile: 'vite.config.ts', logLevel: 'silent' },
      'build',
      'production',
    );
    expect(config.build.sourcemap).toBe(false);
    expect(config.build.outDir).toMatch(/dist$/);
  });
});
