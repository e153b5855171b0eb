/**
 * The e2e preview's stand-in for a new deployment (e2e/offline.spec.ts): with the cookie
 * `arm3r-next-version=1`, `sw.js` is served with one more line, so the browser's update check
 * sees a new service worker, exactly as after `npm run build` of a new version. The cookie is the
 * test's own browser context's, so no other test sees a second version. Only in `--mode e2e`
 * (vite.config.ts); the production preview and dist/ have nothing of it.
 */
import type { Plugin } from 'vite';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

export const NEXT_VERSION_COOKIE = 'arm3r-next-version';

export function e2eNextVersion(): Plugin {
  return {
    name: 'arm3r-e2e-next-version',
    apply: (_config, env) => env.mode === 'e2e',
    configurePreviewServer(server) {
      const outDir = join(server.config.root, server.config.build.outDir);
      server.middlewares.use((req, res, next) => {
        const path = (req.url ?? '').split('?')[0];
        if (!path?.endsWith('/sw.js') || !(req.headers.cookie ?? '').includes(`${NEXT_VERSION_COOKIE}=1`)) {
          next();
          return;
        }
        const body = `${readFileSync(join(outDir, 'sw.js'), 'utf8')}\n// the next version\n`;
        res.setHeader('Content-Type', 'text/javascript');
        res.setHeader('Cache-Control', 'no-cache');
        res.end(body);
      });
    },
  };
}
