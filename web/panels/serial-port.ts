/**
 * The port part of the Serial link panel: which board (a list when the page may use several,
 * identical ones numbered), Connect/Disconnect, Choose another port… (the browser's list, with
 * "List every serial port" to drop its Arduino/USB-serial filter), Identify (resets the board
 * picked, so its LED blinks: which of two alike is which) and Reset board (a DTR pulse for a hung
 * board). The rules are in web/connection/serial-ports.ts.
 */
import type { App } from '../state/app';
import { identifyPort, WEBSERIAL_ID } from '../connection/webserial';
import { portName, serialPorts } from '../connection/serial-ports';
import { SHOW_ALL_PORTS_LABEL, webSerialUnavailable } from '../connection/webserial-errors';
import { h, setDisabled, setText } from './dom';

export interface PortControls {
  readonly element: HTMLElement;
  render(): void;
}

/** The panel's port controls; `unplugged()` says whether the board in use was unplugged. */
export function portControls(app: App, unplugged: () => boolean): PortControls {
  const text = h('p', { class: 'serial-port', id: 'serial-port' });
  const select = h('select', { id: 'serial-ports' });
  const selectRow = h('div', { class: 'field' }, h('label', { for: 'serial-ports' }, 'Board'), select);
  const connect = h('button', { type: 'button', class: 'primary', id: 'serial-connect' }, 'Connect');
  const choose = h('button', { type: 'button', id: 'serial-choose' }, 'Choose another port…');
  const identify = h(
    'button',
    { type: 'button', id: 'serial-identify', title: 'Resets the board chosen: watch which one’s LED blinks' },
    'Identify',
  );
  const reset = h(
    'button',
    {
      type: 'button',
      id: 'serial-reset',
      title: 'A DTR pulse, as the Arduino IDE resets the board: for a board that hangs',
    },
    'Reset board',
  );
  const showAll = h('input', { type: 'checkbox', id: 'serial-show-all' });
  const showAllRow = h('label', { class: 'serial-show-all' }, showAll, ` ${SHOW_ALL_PORTS_LABEL}`);
  const element = h(
    'div',
    { class: 'serial-ports' },
    text,
    selectRow,
    h('div', { class: 'row' }, connect, choose, identify, reset),
    showAllRow,
  );

  const unavailable = webSerialUnavailable();
  if (unavailable) for (const b of [connect, choose, identify, reset, showAll, select]) b.disabled = true;

  /** The Web Serial link in use (its serial details), or null. */
  const mine = () => {
    const c = app.connection;
    return c?.kind === 'webserial' ? (c.serial ?? null) : null;
  };
  const fail = (e: unknown) => app.reportError(e);

  const act = (forceChoose: boolean) => {
    const link = mine();
    if (link && !forceChoose && app.state.link.state !== 'disconnected') {
      app.disconnect().catch(fail);
      return;
    }
    serialPorts.chooseNext = forceChoose;
    app.connect(WEBSERIAL_ID).catch(fail);
  };
  connect.addEventListener('click', () => act(false));
  choose.addEventListener('click', () => act(true));
  showAll.addEventListener('change', () => (serialPorts.showAll = showAll.checked));
  select.addEventListener('change', () => {
    const c = select.value === '' ? undefined : serialPorts.choices()[Number(select.value)];
    serialPorts.select(c ? c.port : null);
  });
  identify.addEventListener('click', () => {
    const p = serialPorts.selected;
    if (p) identifyPort(p).catch(fail);
  });
  reset.addEventListener('click', () => {
    const link = mine();
    if (link) link.resetBoard().catch(fail);
  });

  let optionsKey = '';
  const render = () => {
    const link = mine();
    const s = app.state.link;
    const on = !!link && s.state !== 'disconnected';
    const opening = !!link && s.state === 'connecting';
    const choices = serialPorts.choices();
    const sel = serialPorts.selected;
    const picked = choices.find((c) => c.port === sel) ?? null;

    // The list: rebuilt only when the ports change. Several and none picked: a blank first entry.
    const key = choices.map((c) => c.label).join('|') + (sel ? '' : '|none');
    if (key !== optionsKey) {
      optionsKey = key;
      select.replaceChildren(
        ...(sel ? [] : [h('option', { value: '' }, choices.length > 1 ? 'Choose a board…' : '–')]),
        ...choices.map((c, i) => h('option', { value: String(i) }, c.label)),
      );
    }
    const want = picked ? String(choices.indexOf(picked)) : '';
    if (select.value !== want) select.value = want;
    selectRow.hidden = choices.length < 2;

    setText(
      text,
      opening && !sel
        ? 'Choose the Arduino in the browser’s list of serial ports…'
        : opening
          ? `Opening ${portName(sel!.getInfo())}: waiting for the board to start (about 1 s)…`
          : serialPorts.notice
            ? serialPorts.notice
            : unplugged() && serialPorts.lastUnplugged
              ? `${portName(serialPorts.lastInfo)} was unplugged: plug it back in and the page reconnects by itself.`
              : choices.length === 0
                ? 'No port allowed yet: Connect shows the browser’s list of serial ports.'
                : !sel
                  ? `This page may use ${choices.length} serial ports: choose the board in the list, then Connect.`
                  : choices.length > 1
                    ? ''
                    : on
                      ? `Port: ${picked!.label}`
                      : `Port: ${picked!.label} (allowed): Connect opens it without asking.`,
    );
    if (unavailable) return;
    // One button for the port: Connect, Connecting… while the chooser or the board's start-up
    // is awaited, Disconnect once it is open.
    setText(connect, opening ? 'Connecting…' : on ? 'Disconnect' : 'Connect');
    setDisabled(connect, opening || (!on && !sel && choices.length > 1));
    setDisabled(choose, on);
    identify.hidden = !picked || picked.alike === 0;
    setDisabled(identify, on || !picked);
    // Reset board works through the open port, or opens it (the link chosen, not connected).
    setDisabled(reset, !link || opening || !link.canReset);
    setDisabled(select, on || opening);
  };
  serialPorts.onChange(render);
  return { element, render };
}
