/**
 * Installs `window.arm3r`, the page's scripting API (./arm3r.ts; types in
 * web/public/arm3r-api.d.ts; docs/api.md). In every build: it is a feature, not a test hook.
 */
import type { App } from '../state/app';
import { createArm3r } from './arm3r';

export { API_VERSION } from './arm3r';

export function installArm3r(app: App, started: Promise<unknown>): void {
  Object.defineProperty(window, 'arm3r', {
    value: createArm3r(app, started),
    enumerable: true,
    writable: false,
    configurable: false,
  });
}
