/**
 * Flashing a real Mega over Web Serial, through the same FlashController and flashImage as the
 * Virtual Arduino (web/flash/virtual-flash.ts): the page's link lets go of the port, the port is
 * opened raw at 115200 baud (opening resets a Mega: DTR), the flasher resets the board into its
 * bootloader with a DTR/RTS pulse through `SerialPort.setSignals` when it needs to, writes and
 * verifies on the wall clock (webSerialTiming.flashClock); then the page connects and checks the banner
 * (web/flash/reconnect.ts).
 */
import type { App } from '../state/app';
import { openSerialTransport, pulseReset, WEBSERIAL_ID, webSerialTiming } from '../connection/webserial';
import { realClock } from '../../src/clock';
import { serialPorts } from '../connection/serial-ports';
import { shippedFirmware } from '../connection/shipped-firmware';
import { webSerialUnavailable } from '../connection/webserial-errors';
import { FlashController, type FlashTarget } from './controller';
import { flashSection, type FlashSection } from './panel';
import { reconnectAfterFlash } from './reconnect';
import { VIRTUAL_SLACK_MS } from './virtual-flash';

/** Flashes over Web Serial (one at a time, whichever port). */
export const serialFlash = new FlashController();

/** The board on the USB cable as a FlashTarget. */
export function serialFlashTarget(app: App): FlashTarget {
  let wasConnected = false;
  let port: SerialPort | null = null;
  // The wall clock, except in the e2e build, where the mocked port has a board simulated in a
  // worker behind it (web/test-hooks/serial-board.ts) and the flasher runs on its reported time;
  // that board answers at its slices' ends, as the Virtual Arduino does, so it gets the same allowance.
  const clock = webSerialTiming.flashClock;
  return {
    label: 'the board on the USB cable',
    clock,
    ...(clock !== realClock ? { slackMs: VIRTUAL_SLACK_MS } : {}),
    open: async () => {
      wasConnected = app.state.connectionId === WEBSERIAL_ID && app.state.link.state !== 'disconnected';
      if (wasConnected) await app.disconnect();
      port = await serialPorts.pick();
      const transport = await openSerialTransport(port);
      serialPorts.used(port);
      return transport;
    },
    reset: async () => {
      if (port) await pulseReset(port);
    },
    finish: (result, job) => reconnectAfterFlash(app, WEBSERIAL_ID, result, job, wasConnected),
  };
}

/** The serial panel's Install / Update section (ids serial-install, serial-flash-msg, ...). */
export function serialFlashSection(app: App): FlashSection {
  return flashSection(serialFlash, {
    idPrefix: 'serial',
    target: () => serialFlashTarget(app),
    arm3r: async () => ({ name: 'Arm3R firmware', hex: (await shippedFirmware()).hex }),
    blocked: () => webSerialUnavailable(),
  });
}
