/**
 * Hooks for the end-to-end tests: `window.__arm3r` (the app's state and frame times, ./app.ts),
 * `window.__arm3rWriting` (the Writing panel, ./writing.ts), `window.__arm3rVirtual` (the Virtual
 * Arduino, ./virtual-arduino.ts), and the real firmware behind the mocked serial port
 * (./serial-board.ts). Installed only by the e2e build's entry module (./entry.ts), never
 * imported by the page itself (production-build.test.ts looks for them in its scripts).
 */
import { virtualArduino } from '../connection/virtual-arduino';
import { installAppHook, type AppHookDeps } from './app';
import { installSerialBoardHook } from './serial-board';
import { installVirtualArduinoHook } from './virtual-arduino';
import { installWritingHook } from './writing';
import type { WritingPanelView } from '../panels/writing';

export type { FrameRecord } from './app';

export function installTestHooks(deps: AppHookDeps & { readonly writing: WritingPanelView | null }): void {
  installAppHook(deps);
  if (deps.writing) installWritingHook(deps.app, deps.writing);
  installVirtualArduinoHook(virtualArduino);
  installSerialBoardHook();
}
