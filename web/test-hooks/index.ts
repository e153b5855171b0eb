/**
 * Hooks for the end-to-end tests, on `window`: `__arm3r` (the app's state and frame times, ./app.ts)
 * and `__arm3rVirtual` (the Virtual Arduino, ./virtual-arduino.ts). main.ts installs them only
 * when the page is built with `vite build --mode e2e` (playwright.config.ts's web server), behind
 * `import.meta.env.MODE === 'e2e'`, which Vite replaces by a constant: the production build drops
 * the call and with it this module (checked by grepping dist/ for `__arm3r`).
 */
import { virtualArduino } from '../connection/virtual-arduino';
import { installAppHook, type AppHookDeps } from './app';
import { installVirtualArduinoHook } from './virtual-arduino';

export type { FrameRecord } from './app';

export function installTestHooks(deps: AppHookDeps): void {
  installAppHook(deps);
  installVirtualArduinoHook(virtualArduino);
}
