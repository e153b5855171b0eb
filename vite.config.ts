import { defineConfig, type Plugin } from 'vite';
import { VitePWA } from 'vite-plugin-pwa';
import { SECURITY_HEADERS } from './tools/security-headers';
import { PWA_OPTIONS } from './tools/pwa';
import { e2eNextVersion } from './tools/e2e-next-version';

const PAGE_ENTRY = 'src="./main.ts"';

/**
 * The e2e build (`vite build --mode e2e`, playwright.config.ts) loads the page through its own
 * entry module, web/test-hooks/entry.ts (the page, then the test hooks), instead of main.ts: the
 * hooks come only through that module, so the production build, whose entry is main.ts, has none.
 */
function e2eEntry(): Plugin {
  return {
    name: 'arm3r-e2e-entry',
    apply: (_config, env) => env.mode === 'e2e',
    transformIndexHtml: {
      order: 'pre',
      handler(html) {
        if (!html.includes(PAGE_ENTRY))
          throw new Error(`web/index.html no longer loads the page by ${PAGE_ENTRY}`);
        return html.replace(PAGE_ENTRY, 'src="./test-hooks/entry.ts"');
      },
    },
  };
}

// The page lives in web/; the pure library in src/ is imported from it.
export default defineConfig({
  root: 'web',
  base: './',
  publicDir: 'public',
  // Installable and offline after one visit (tools/pwa.ts says what and why).
  plugins: [e2eEntry(), VitePWA(PWA_OPTIONS), e2eNextVersion()],
  build: {
    outDir: '../dist',
    emptyOutDir: true,
    target: 'es2022',
    // No source maps in dist/: it is what a school copies to its web server or a USB stick, and the
    // maps (5.6 MB, 4.3 MB of it for the main chunk) would more than double what every student's
    // browser may fetch, for no reader (the source is this repository; `npm run dev` has maps).
    // A debugging build: `npx vite build --sourcemap`. Checked by scripts/build-config.test.ts.
    sourcemap: false,
  },
  server: { host: '127.0.0.1', port: 5173, strictPort: false },
  // The headers a host should send (docs/hosting.md), so the previewed page runs under them.
  preview: { host: '127.0.0.1', port: 4173, strictPort: true, headers: { ...SECURITY_HEADERS } },
});
