/**
 * The update and offline bar under the header (web/pwa/controller.ts decides; this only shows).
 * A status region (polite): it never takes the focus from a lesson.
 */
import type { UpdateController, UpdateView } from './controller';

export interface PwaBar {
  /** Says once that the page now works without a network. */
  offlineReady(): void;
}

function button(label: string, id: string, onClick: () => void): HTMLButtonElement {
  const b = document.createElement('button');
  b.type = 'button';
  b.id = id;
  b.textContent = label;
  b.addEventListener('click', onClick);
  return b;
}

export function mountPwaBar(host: HTMLElement, ctrl: UpdateController): PwaBar {
  const text = document.createElement('span');
  text.id = 'pwa-msg';
  const render = (v: UpdateView): void => {
    switch (v.kind) {
      case 'none':
      case 'later':
        host.hidden = true;
        host.replaceChildren();
        return;
      case 'offered':
        text.textContent = 'A new version of Arm3R is ready.';
        host.replaceChildren(
          text,
          button('Reload', 'pwa-reload', () => ctrl.reload()),
          button('Later', 'pwa-later', () => ctrl.later()),
        );
        break;
      case 'waiting':
        text.textContent = `The new version loads when ${v.busyWith} has ended.`;
        host.replaceChildren(
          text,
          button('Later', 'pwa-later', () => ctrl.later()),
        );
        break;
      case 'applying':
        text.textContent = 'Loading the new version…';
        host.replaceChildren(text);
        break;
      default: {
        const never: never = v;
        throw new Error(`unknown update view ${String(never)}`);
      }
    }
    host.hidden = false;
  };
  ctrl.subscribe(render);
  render(ctrl.view);
  return {
    offlineReady() {
      if (ctrl.view.kind !== 'none') return;
      text.textContent = 'Arm3R now works offline: next time it opens without a network.';
      host.replaceChildren(
        text,
        button('OK', 'pwa-ok', () => {
          host.hidden = true;
          host.replaceChildren();
        }),
      );
      host.hidden = false;
    },
  };
}
