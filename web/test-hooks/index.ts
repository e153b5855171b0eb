/**
 * Hooks for the end-to-end tests: `window.__arm3r` (the app's state and frame times, ./app.ts),
 * `window.__arm3rVirtual` (the Virtual Arduino, ./virtual-arduino.ts), and the real firmware
 * behind the mocked serial port (./serial-board.ts). main.ts installs them only when the page is
 * built with `vite build --mode e2e` (playwright.config.ts's web server), behind
 * `import.meta.env.MODE === 'e2e'`, which Vite replaces by a constant: the production build drops
 * the call and with it this module (production-build.test.ts looks for them in its scripts).
 */
import { virtualArduino } from '../connection/virtual-arduino';
import { installAppHook, type AppHookDeps } from './app';
import { installSerialBoardHook } from './serial-board';
import { installVirtualArduinoHook } from './virtual-arduino';

export type { FrameRecord } from './app';

export function installTestHooks(deps: AppHookDeps): void {
  installAppHook(deps);
  installVirtualArduinoHook(virtualArduino);
  installSerialBoardHook();
}
