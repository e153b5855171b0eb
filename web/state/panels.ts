/**
 * Panel registrations: functions that build a panel once the App exists. Modules that add panels
 * (examples, explain, settings) call registerPanel(fn) at import time, or the page's global
 * `window.arm3r.registerPanel(fn)` later; fn(app) usually calls app.mountPanel({...}).
 */
import type { App } from './app';

type PanelFactory = (app: App) => void;

const factories: PanelFactory[] = [];
let current: App | null = null;

export function registerPanel(fn: PanelFactory): void {
  if (current) run(fn, current);
  else factories.push(fn);
}

export function runPanelRegistrations(app: App): void {
  current = app;
  for (const fn of factories.splice(0)) run(fn, app);
  (window as unknown as { arm3r: { registerPanel: typeof registerPanel } }).arm3r = Object.freeze({
    registerPanel,
  });
}

function run(fn: PanelFactory, app: App): void {
  try {
    fn(app);
  } catch (e) {
    app.reportError(e);
  }
}
