/**
 * Waiting for an E-STOP to clear: clearFault() resolves when the link has sent the clear, and a
 * board says it is cleared in its next status report, so clear() resolves on that report (heard
 * through the App, which follows the link in use).
 */
import type { App } from '../state/app';

/** How long clear() waits for the link's report (a backstop against a silent link, not a speed check). */
export const CLEAR_BACKSTOP_MS = 60_000;

/** Resolves once the link no longer reports the E-STOP (or a fault); rejects past the backstop. */
export function untilCleared(app: App): Promise<void> {
  const latched = () => {
    const s = app.liveLink.state;
    return s === 'stopped' || s === 'fault';
  };
  if (!latched()) return Promise.resolve();
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      off();
      reject(new Error(`The E-STOP did not clear: ${app.liveLink.message ?? 'the link still reports it'}.`));
    }, CLEAR_BACKSTOP_MS);
    const off = app.onLinkStatus(() => {
      if (latched()) return;
      clearTimeout(timer);
      off();
      resolve();
    });
  });
}
