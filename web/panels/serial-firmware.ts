/**
 * The firmware part of the Serial link panel: the version handshake (src/link/firmware-version.ts).
 * When a serial link opens, the board's banner is compared with the firmware image the page ships:
 * the same, nothing to say; older, said, with Update; newer, the page says it is older; no banner
 * (another sketch, an empty board), Install is offered.
 *
 * Below it, **Install Arm3R firmware** (**Update** when the board's is older) and a student's own
 * .hex, for the board on the USB cable (web/flash/serial-flash.ts). With the Virtual Arduino
 * chosen, its own panel has the same section, so this one is hidden.
 */
import type { App } from '../state/app';
import type { Connection, SerialDetails } from '../../src/connection/types';
import { describeHandshake, handshake, type Handshake } from '../../src/link/firmware-version';
import { shippedFirmware } from '../connection/shipped-firmware';
import { serialFlashSection } from '../flash/serial-flash';
import { VIRTUAL_ID } from '../connection/virtual-arduino';
import { h, setText } from './dom';

export interface FirmwareStatus {
  readonly element: HTMLElement;
  render(): void;
  /** The last handshake of the link shown (null before one, or after the link changed). */
  readonly current: Handshake | null;
}

/** What the link's last open tells: its banner when it opened, else why it was refused. */
function boardSaid(
  connection: Connection,
  link: SerialDetails,
  state: string,
): { key: string; h: (page: Parameters<typeof handshake>[1]) => Handshake } | null {
  const fw = connection.status().firmware;
  if (fw && state !== 'disconnected' && state !== 'connecting')
    return { key: `fw:${fw.name} ${fw.version} ${fw.protocol}`, h: (page) => handshake(fw, page) };
  const f = link.openFailure;
  if (f?.kind === 'protocol' && f.detail.banner)
    return { key: `proto:${f.detail.banner.text}`, h: (page) => handshake(f.detail.banner!, page) };
  if (f?.kind === 'no-banner')
    return {
      key: `none:${(f.detail.heard ?? []).join('|')}`,
      h: () => ({ kind: 'none', heard: f.detail.heard ?? [] }),
    };
  return null;
}

export function firmwareStatus(app: App, onHandshake: () => void = () => undefined): FirmwareStatus {
  const msg = h('p', { class: 'msg msg-note', id: 'serial-fw-msg', role: 'status' });
  const install = serialFlashSection(app);
  const element = h('div', { class: 'serial-firmware', id: 'serial-firmware' }, msg, install.element);
  let shownKey = '';
  let current: Handshake | null = null;
  let link: SerialDetails | null = null;

  const show = (hs: Handshake | null) => {
    current = hs;
    const text = hs ? describeHandshake(hs) : null;
    setText(msg, text ?? '');
    msg.hidden = !text;
    msg.dataset['handshake'] = hs?.kind ?? '';
    install.setInstallLabel(hs?.kind === 'older' ? 'Update Arm3R firmware' : 'Install Arm3R firmware');
    onHandshake();
  };

  const render = () => {
    install.element.hidden = app.state.connectionId === VIRTUAL_ID;
    const c = app.connection;
    const l = c?.serial ?? null;
    if (l !== link) {
      link = l;
      shownKey = '';
      show(null);
    }
    if (!c || !l) return;
    const said = boardSaid(c, l, app.state.link.state);
    const key = said?.key ?? (app.state.link.state === 'connecting' ? 'connecting' : shownKey);
    if (key === shownKey) return;
    shownKey = key;
    if (!said) {
      if (key === 'connecting') show(null);
      return;
    }
    shippedFirmware().then(
      (page) => {
        if (shownKey === key && link === l) show(said.h(page.id));
      },
      (e: unknown) => {
        if (shownKey === key && link === l) show(said.h(null));
        app.reportError(e);
      },
    );
  };
  show(null);
  return {
    element,
    render,
    get current() {
      return current;
    },
  };
}
