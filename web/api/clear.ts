/**
 * Waiting for an E-STOP to clear: clearFault() resolves when the link has sent the clear, and a
 * board says it is cleared in its next status report, so clear() resolves on that report.
 */
import type { App } from '../state/app';

/** How long clear() waits for the link's report (a backstop against a silent link, not a speed check). */
export const CLEAR_BACKSTOP_MS = 60_000;

/** Resolves once the link no longer reports the E-STOP (or a fault); rejects past the backstop. */
export function untilCleared(app: App): Promise<void> {
  const c = app.connection;
  const latched = () => {
    const s = c?.status().state;
    return s === 'stopped' || s === 'fault';
  };
  if (!c || !latched()) return Promise.resolve();
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      off();
      reject(new Error(`The E-STOP did not clear: ${c.status().message ?? 'the link still reports it'}.`));
    }, CLEAR_BACKSTOP_MS);
    const off = c.subscribe(() => {
      if (latched()) return;
      clearTimeout(timer);
      off();
      resolve();
    });
  });
}
