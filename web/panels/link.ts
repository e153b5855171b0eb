/**
 * The connection bar (top of the page, one row at every width): which link drives the arm, as one
 * menu (the simulated arm by default; web/main.ts lists the others; choosing one
 * connects it), its state, its last message, E-STOP and "Clear e-stop". Connecting and
 * disconnecting a particular link (a USB port, the Virtual Arduino) is done in that link's own
 * panel, next to what it concerns; the bar offers "Connect" only when nothing is connected.
 *
 * A message already shown in the page's alert bar (an E-stop, a port that was not chosen) is not
 * repeated here. Where the browser has no Web Serial it says so, and why, in place of the link.
 */
import { NO_WEB_SERIAL } from '../connection/webserial-errors';
import type { App } from '../state/app';
import { h, setText } from './dom';

export function linkBar(app: App, host: HTMLElement): void {
  const select = h('select', { id: 'link-select', class: 'link-select' });
  const connectBtn = h(
    'button',
    { type: 'button', id: 'link-connect', hidden: true, title: 'Connect the link chosen in the menu' },
    'Connect',
  );
  const pill = h('span', { class: 'pill', id: 'link-state', role: 'status', 'aria-live': 'polite' });
  const message = h('span', { class: 'link-msg', id: 'link-msg' });
  const note = h('span', { class: 'link-note visually-hidden', id: 'link-note' });
  const estop = h(
    'button',
    { type: 'button', class: 'estop', id: 'link-estop', title: 'Stop the arm now (Esc)' },
    'E-STOP',
  );
  const clear = h('button', { type: 'button', id: 'link-clear', hidden: true }, 'Clear e-stop');
  host.append(
    note,
    h('label', { for: select.id, class: 'link-label' }, 'Connection'),
    select,
    connectBtn,
    pill,
    message,
    clear,
    estop,
  );

  const fillMenu = () => {
    const current = app.state.connectionId;
    select.replaceChildren(
      ...app.connections.map((e) => {
        const why = e.unavailable?.() ?? null;
        return h(
          'option',
          { value: e.id, disabled: why !== null, title: why ?? undefined, selected: e.id === current },
          why ? `${e.label} (not available)` : e.label,
        );
      }),
    );
    // The reason Web Serial is missing: read out with the menu, and on the menu's tooltip.
    const missing = 'serial' in navigator ? null : NO_WEB_SERIAL;
    note.textContent = missing ?? '';
    note.hidden = !missing;
    if (missing) select.setAttribute('aria-describedby', note.id);
    else select.removeAttribute('aria-describedby');
    select.title = missing ?? '';
  };

  select.addEventListener('change', () => {
    app.connect(select.value).catch((e: unknown) => app.reportError(e));
  });
  connectBtn.addEventListener('click', () => {
    app.connect(select.value).catch((e: unknown) => app.reportError(e));
  });
  estop.addEventListener('click', () => app.stop());
  clear.addEventListener('click', () => app.clearFault().catch((e: unknown) => app.reportError(e)));
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Escape') app.stop();
  });

  const render = () => {
    const l = app.state.link;
    pill.dataset.state = l.state;
    setText(pill, l.state);
    // Shown once: a message the alert bar already carries is not repeated in the bar.
    const text = l.message && !app.state.errors.includes(l.message) ? l.message : '';
    setText(message, text);
    message.title = text;
    connectBtn.hidden = l.state !== 'disconnected';
    clear.hidden = l.state !== 'stopped' && l.state !== 'fault';
    if (select.value !== app.state.connectionId && app.state.connectionId)
      select.value = app.state.connectionId;
  };
  fillMenu();
  render();
  app.store.subscribe((s, prev) => {
    if (
      s.link.state !== prev.link.state ||
      s.link.message !== prev.link.message ||
      s.connectionId !== prev.connectionId ||
      s.errors !== prev.errors
    )
      render();
  });
}
