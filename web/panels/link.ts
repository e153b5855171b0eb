/**
 * The connection bar (top of the page): which link drives the arm (the simulated arm by default;
 * others register in web/state/connections.ts), its state, its last message, E-stop and clear.
 * Where the browser has no Web Serial it says so, and why, in place of the serial link.
 */
import { connectionEntries, onConnectionsChanged, webSerialNote } from '../state/connections';
import type { App } from '../state/app';
import { h } from './dom';

export function linkBar(app: App, host: HTMLElement): void {
  const select = h('select', { id: 'link-select' });
  const connectBtn = h('button', { type: 'button', id: 'link-connect' }, 'Connect');
  const pill = h('span', { class: 'pill', id: 'link-state', role: 'status', 'aria-live': 'polite' });
  const message = h('span', { class: 'link-msg', id: 'link-msg' });
  const note = h('span', { class: 'link-note', id: 'link-note' });
  const estop = h(
    'button',
    { type: 'button', class: 'estop', id: 'link-estop', title: 'Stop the arm now (Esc)' },
    'E-STOP',
  );
  const clear = h('button', { type: 'button', id: 'link-clear', hidden: true }, 'Clear e-stop');
  host.append(
    note,
    h('label', { for: select.id }, 'Connection'),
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
      ...connectionEntries().map((e) => {
        const why = e.unavailable?.() ?? null;
        return h(
          'option',
          { value: e.id, disabled: why !== null, title: why ?? undefined, selected: e.id === current },
          why ? `${e.label} (not available)` : e.label,
        );
      }),
    );
    const missing = webSerialNote();
    note.textContent = missing ?? '';
    note.hidden = !missing;
  };

  select.addEventListener('change', () => {
    app.connect(select.value).catch((e: unknown) => app.reportError(e));
  });
  connectBtn.addEventListener('click', () => {
    const task = app.state.link.state === 'disconnected' ? app.connect(select.value) : app.disconnect();
    task.catch((e: unknown) => app.reportError(e));
  });
  estop.addEventListener('click', () => app.stop());
  clear.addEventListener('click', () => app.clearFault().catch((e: unknown) => app.reportError(e)));
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Escape') app.stop();
  });

  const render = () => {
    const l = app.state.link;
    pill.dataset.state = l.state;
    pill.textContent = l.state;
    message.textContent = l.message ?? '';
    connectBtn.textContent = l.state === 'disconnected' ? 'Connect' : 'Disconnect';
    clear.hidden = l.state !== 'stopped' && l.state !== 'fault';
    if (select.value !== app.state.connectionId && app.state.connectionId)
      select.value = app.state.connectionId;
  };
  fillMenu();
  render();
  onConnectionsChanged(fillMenu);
  app.store.subscribe((s, prev) => {
    if (
      s.link.state !== prev.link.state ||
      s.link.message !== prev.link.message ||
      s.connectionId !== prev.connectionId
    )
      render();
  });
}
