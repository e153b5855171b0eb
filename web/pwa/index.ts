/**
 * The service worker's side in the page (tools/pwa.ts builds the worker): registers it once the
 * page is ready (fetched lazily, so the first load neither carries nor waits for it), says once
 * that the page works offline, and offers a new version by the rule of web/pwa/controller.ts.
 *
 * Where service workers are missing or refused (an old browser, a file:// copy, a private window
 * that forbids them, a test that blocks them), the page works as before, online only: nothing is
 * shown and nothing is reported as an error.
 */
import { registerSW } from 'virtual:pwa-register';
import { UpdateController } from './controller';
import { mountPwaBar } from './view';

export interface PwaOptions {
  /** The bar's element (hidden until there is something to say). */
  readonly host: HTMLElement;
  /** What is running that a reload would cut short, or null (controller.ts, case 4). */
  readonly busyWith: () => string | null;
  /** Calls `fn` whenever the page's activity may have changed; returns nothing to undo (the page lives as long as this). */
  readonly watch: (fn: () => void) => void;
}

/** How often an open page asks the server for a new version (a lesson left open all day). */
const CHECK_EVERY_MS = 60 * 60 * 1000;

export function startPwa(opts: PwaOptions): void {
  if (!('serviceWorker' in navigator)) return;
  let update: (reload?: boolean) => Promise<void> = () => Promise.resolve();
  const ctrl = new UpdateController({ busyWith: opts.busyWith, apply: () => update(true) });
  const bar = mountPwaBar(opts.host, ctrl);
  opts.watch(() => ctrl.recheck());
  // Marks for bench/pwa.ts: registration asked, and the precache complete (offline ready).
  performance.mark('arm3r:sw-register');
  update = registerSW({
    immediate: true,
    onNeedRefresh: () => ctrl.offer(),
    onOfflineReady: () => {
      performance.mark('arm3r:offline-ready');
      bar.offlineReady();
    },
    onRegisteredSW: (_url, reg) => {
      if (!reg) return;
      setInterval(() => {
        // Offline, the check fails; it is tried again at the next interval.
        if (navigator.onLine) reg.update().catch(() => undefined);
      }, CHECK_EVERY_MS);
    },
    onRegisterError: () => undefined,
  });
  // An installed app asks the browser to keep its storage (the offline copy, the settings) under
  // storage pressure; a tab does not ask, since some browsers prompt for it.
  if (matchMedia('(display-mode: standalone)').matches)
    void navigator.storage?.persist?.().catch(() => false);
}
