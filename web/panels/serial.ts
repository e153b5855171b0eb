/**
 * The serial link in the page (its entry in the connection menu, "USB cable (Web Serial)", is
 * `webSerialEntry` in web/connection/webserial.ts): the Serial panel, made of the port controls
 * (serial-port.ts: which board, Connect/Disconnect, Identify, Reset board), the firmware's version
 * against the page's (serial-firmware.ts), and the link's state, queue level, feedback angles
 * against the commanded ones and line statistics (here). The console and calibration panels are in
 * console.ts and calibration.ts; all of them work with any link to a board over a byte line (Web
 * Serial or the Virtual Arduino: Connection.serial).
 *
 * At load it asks getPorts() for the ports the user allowed before (one: Connect opens it without
 * the chooser; several: the user picks); when the board that was unplugged while connected comes
 * back (a `connect` event with the same USB ids, and no other allowed port alike) it reconnects,
 * from a safe state: a new session, nothing resumed.
 */
import type { App } from '../state/app';
import { WEBSERIAL_ID } from '../connection/webserial';
import { serialPorts } from '../connection/serial-ports';
import { VIRTUAL_ID } from '../connection/virtual-arduino';
import { webSerialUnavailable } from '../connection/webserial-errors';
import { portControls } from './serial-port';
import { firmwareStatus } from './serial-firmware';
import { consolePanel } from './console';
import { calibrationPanel } from './calibration';
import { fixed, h, R2D, setText } from './dom';

export { WEBSERIAL_ID };

function serialPanel(app: App): HTMLElement {
  const root = h('div', { class: 'serial', id: 'serial-panel' });
  const port = portControls(app, () => wasUnplugged);
  const firmware = firmwareStatus(app);
  const msg = h('p', { class: 'msg msg-note', id: 'serial-msg', role: 'status' });
  const dl = h('dl', { class: 'serial-status', id: 'serial-status' });
  const joints = h('table', { class: 'serial-joints', id: 'serial-joints' });
  const stats = h('p', { class: 'serial-stats', id: 'serial-stats' });
  root.append(port.element, msg, firmware.element, dl, joints, stats);

  const unavailable = webSerialUnavailable();
  if (unavailable) msg.textContent = unavailable;

  const row = (k: string, v: string, id: string) => [h('dt', {}, k), h('dd', { id }, v)];
  const deg = (rad: number | undefined) => (rad === undefined ? '–' : fixed(rad * R2D, 2));

  const render = () => {
    port.render();
    firmware.render();
    const link = app.connection?.serial ?? null;
    const s = app.state.link;
    const on = !!link && s.state !== 'disconnected';
    const fw = on ? s.firmware : null;
    const report = on ? link!.lastReport : null;
    const texts = [
      fw ? `${fw.name} ${fw.version} (protocol ${fw.protocol})` : '–',
      on ? s.state : 'not connected',
      s.queueFree !== null && on
        ? `${link!.queueSize - s.queueFree} queued, ${s.queueFree} free of ${link!.queueSize}`
        : '–',
      report ? `${report.r} of ${link!.rxBytes} bytes free` : '–',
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
        ? `Lines sent ${st.linesSent}, rejected ${st.rejected}, resent ${st.resent}; replies dropped (bad CRC) ${st.corrupt}; unanswered ${link!.unansweredBytes} bytes`
        : '',
    );
    // The Virtual Arduino's pulled cable is said in the alert bar (its panel reports it), not
    // again here; a real board's messages stay here, next to its Connect.
    const said =
      app.state.connectionId === VIRTUAL_ID && s.message !== null && app.state.errors.includes(s.message);
    if (!unavailable) setText(msg, link && s.message && !said ? s.message : '');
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
    if (s.link === prev.link && s.connectionId === prev.connectionId && s.errors === prev.errors) return;
    const now = performance.now();
    const urgent =
      s.errors !== prev.errors ||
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
