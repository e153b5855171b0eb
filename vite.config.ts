import { defineConfig } from 'vite';
import { SECURITY_HEADERS } from './tools/security-headers';

// The page lives in web/; the pure library in src/ is imported from it.
export default defineConfig({
  root: 'web',
  base: './',
  publicDir: 'public',
  build: {
    outDir: '../dist',
    emptyOutDir: true,
    target: 'es2022',
    sourcemap: true,
  },
  server: { host: '127.0.0.1', port: 5173, strictPort: false },
  // The headers a host should send (docs/hosting.md), so the previewed page runs under them.
  preview: { host: '127.0.0.1', port: 4173, strictPort: true, headers: { ...SECURITY_HEADERS } },
});
