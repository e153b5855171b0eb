/**
 * The serial link in the page (its entry in the connection menu, "USB cable (Web Serial)", is
 * `webSerialEntry` in web/connection/webserial.ts): the Serial panel (port, Connect/Disconnect,
 * firmware version, state, queue level, feedback angles against the commanded ones, line
 * statistics). The console and calibration panels are in
 * console.ts and calibration.ts; all three work with any SerialLinkConnection (Web Serial now,
 * the Virtual Arduino later).
 *
 * At load it asks getPorts() for a port the user allowed before (Connect then opens it without the
 * chooser); when the board that was unplugged while connected comes back (a `connect` event with
 * the same USB ids) it reconnects, from a safe state: a new session, nothing resumed.
 */
import type { App } from '../state/app';
import {
  portName,
  serialLink,
  serialPorts,
  webSerialUnavailable,
  WEBSERIAL_ID,
} from '../connection/webserial';
import { consolePanel } from './console';
import { calibrationPanel } from './calibration';
import { fixed, h, R2D, setDisabled, setText } from './dom';

export { WEBSERIAL_ID };

function serialPanel(app: App): HTMLElement {
  const root = h('div', { class: 'serial', id: 'serial-panel' });
  const portText = h('p', { class: 'serial-port', id: 'serial-port' });
  const connect = h('button', { type: 'button', class: 'primary', id: 'serial-connect' }, 'Connect');
  const choose = h('button', { type: 'button', id: 'serial-choose' }, 'Choose another port…');
  const msg = h('p', { class: 'msg msg-note', id: 'serial-msg', role: 'status' });
  const dl = h('dl', { class: 'serial-status', id: 'serial-status' });
  const joints = h('table', { class: 'serial-joints', id: 'serial-joints' });
  const stats = h('p', { class: 'serial-stats', id: 'serial-stats' });
  root.append(portText, h('div', { class: 'row' }, connect, choose), msg, dl, joints, stats);

  const unavailable = webSerialUnavailable();
  if (unavailable) {
    connect.disabled = true;
    choose.disabled = true;
    msg.textContent = unavailable;
  }

  const act = (forceChoose: boolean) => {
    const link = serialLink(app);
    if (link && link.kind === 'webserial' && !forceChoose && app.state.link.state !== 'disconnected') {
      app.disconnect().catch((e: unknown) => app.reportError(e));
      return;
    }
    serialPorts.chooseNext = forceChoose;
    app.connect(WEBSERIAL_ID).catch((e: unknown) => app.reportError(e));
  };
  connect.addEventListener('click', () => act(false));
  choose.addEventListener('click', () => act(true));

  const row = (k: string, v: string, id: string) => [h('dt', {}, k), h('dd', { id }, v)];
  const deg = (rad: number | undefined) => (rad === undefined ? '–' : fixed(rad * R2D, 2));

  const render = () => {
    const link = serialLink(app);
    const s = app.state.link;
    const on = !!link && s.state !== 'disconnected';
    const p = serialPorts.preferred;
    const mine = link?.kind === 'webserial';
    const opening = mine && s.state === 'connecting';
    setText(
      portText,
      opening && !p
        ? 'Choose the Arduino in the browser’s list of serial ports…'
        : opening
          ? `Opening ${portName(p!.getInfo())}: waiting for the board to start (about 2 s)…`
          : !p
            ? 'No port allowed yet: Connect shows the browser’s list of serial ports.'
            : !serialPorts.present
              ? `Port: ${portName(p.getInfo())} (unplugged): plug it back in${wasUnplugged ? ' and the page reconnects by itself' : ''}.`
              : `Port: ${portName(p.getInfo())}${on ? '' : ' (allowed): Connect opens it without asking.'}`,
    );
    if (!unavailable) {
      // One button for the port: Connect, Connecting… while the chooser or the board's start-up
      // is awaited, Disconnect once it is open.
      setText(connect, opening ? 'Connecting…' : on && mine ? 'Disconnect' : 'Connect');
      setDisabled(connect, opening);
      setDisabled(choose, on && mine);
    }
    const fw = on ? s.firmware : null;
    const report = on ? link!.lastReport : null;
    const texts = [
      fw ? `${fw.name} ${fw.version} (protocol ${fw.protocol})` : '–',
      on ? s.state : 'not connected',
      s.queueFree !== null && on ? `${32 - s.queueFree} queued, ${s.queueFree} free of 32` : '–',
      report ? `${report.r} of ${link!.banner?.caps['rx'] ?? 128} bytes free` : '–',
    ] as const;
    const c = on ? s.commanded : null;
    const m = on ? s.measured : null;
    // Rebuilt only when something shown changed (an idle or simulated link changes nothing).
    const key = [...texts, ...[0, 1, 2].flatMap((j) => [deg(c?.[j]), deg(m?.[j])])].join('|');
    if (key !== shownKey) {
      shownKey = key;
      dl.replaceChildren(
        ...row('Firmware', texts[0], 'serial-fw'),
        ...row('State', texts[1], 'serial-state'),
        ...row('Queue', texts[2], 'serial-queue'),
        ...row('Receive buffer', texts[3], 'serial-rx'),
      );
      renderJoints(c, m);
    }
    const st = link?.stats;
    setText(
      stats,
      st
        ? `Lines sent ${st.linesSent}, rejected ${st.rejected}, resent ${st.resent}; replies dropped (bad CRC) ${st.corrupt}; unanswered ${link!.session?.unansweredBytes ?? 0} bytes`
        : '',
    );
    if (!unavailable) setText(msg, link && s.message ? s.message : '');
  };
  let shownKey = '';
  const renderJoints = (c: readonly number[] | null, m: readonly number[] | null) => {
    joints.replaceChildren(
      h('caption', {}, 'Joint angles (deg)'),
      h(
        'tr',
        {},
        h('td', {}),
        h('th', { scope: 'col' }, 'command'),
        h('th', { scope: 'col' }, 'feedback'),
        h('th', { scope: 'col' }, 'error'),
      ),
      ...[0, 1, 2].map((j) =>
        h(
          'tr',
          {},
          h('th', { scope: 'row' }, `θ${j + 1}`),
          h('td', { id: `serial-c${j + 1}` }, deg(c?.[j])),
          h('td', { id: `serial-f${j + 1}` }, deg(m?.[j])),
          h('td', {}, c && m ? fixed((m[j]! - c[j]!) * R2D, 2) : '–'),
        ),
      ),
    );
  };
  render();
  serialPorts.onChange(render);
  // The link reports at 5 Hz; redraw at once on a change of state or message, else at most 10 times a second.
  let last = 0;
  let trailing: ReturnType<typeof setTimeout> | null = null;
  app.store.subscribe((s, prev) => {
    if (s.link === prev.link && s.connectionId === prev.connectionId) return;
    const now = performance.now();
    const urgent =
      s.link.state !== prev.link.state ||
      s.link.message !== prev.link.message ||
      s.connectionId !== prev.connectionId;
    if (urgent || now - last > 100) {
      last = now;
      render();
    } else if (!trailing) {
      trailing = setTimeout(() => {
        trailing = null;
        last = performance.now();
        render();
      }, 100);
    }
  });
  return root;
}

let wasUnplugged = false;

/** The Serial link, console and calibration panels, and reconnecting a replugged board. */
export function mountSerialPanels(app: App): void {
  // Remember an unplug while connected, and reconnect when the same board comes back. (Subscribed
  // before the panel so the panel's text already knows when it redraws.)
  app.store.subscribe((s, prev) => {
    if (
      prev.link.state !== 'disconnected' &&
      s.link.state === 'disconnected' &&
      s.connectionId === WEBSERIAL_ID &&
      /unplugged/.test(s.link.message ?? '')
    )
      wasUnplugged = true;
  });
  serialPorts.onReplug(() => {
    if (!wasUnplugged || app.state.connectionId !== WEBSERIAL_ID || app.state.link.state !== 'disconnected')
      return;
    wasUnplugged = false;
    app.connect(WEBSERIAL_ID).catch((e: unknown) => app.reportError(e));
  });
  void serialPorts.start();
  app.mountPanel({ id: 'serial', title: 'Serial link', body: serialPanel(app), order: 60 });
  app.mountPanel({ id: 'console', title: 'Serial console', body: consolePanel(app), order: 61, open: false });
  app.mountPanel({
    id: 'calibration',
    title: 'Calibration',
    body: calibrationPanel(app),
    order: 62,
    open: false,
  });
}
