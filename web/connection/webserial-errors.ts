/**
 * Web Serial's failures in words that say what to do: no Web Serial in this browser, no port
 * chosen, the chooser refused, a port left open, a port busy in another tab or program (and Linux's
 * `dialout` group).
 */

/** Why this browser cannot use Web Serial, or null when it can. */
export function webSerialUnavailable(): string | null {
  if (typeof navigator !== 'undefined' && 'serial' in navigator && navigator.serial) {
    if (typeof window !== 'undefined' && window.isSecureContext === false)
      return 'Web Serial needs a secure page: open Arm3R over https:// or from localhost.';
    return null;
  }
  return NO_WEB_SERIAL;
}

/**
 * Where Web Serial is missing: which browsers have it (by what they ship, not by the device: a
 * tablet user is told Chrome on Android works, with a USB OTG cable), and that everything but the
 * real arm works here. The page decides by feature detection only (`'serial' in navigator`).
 */
export const NO_WEB_SERIAL =
  'This browser has no Web Serial API, so it cannot reach an Arduino over USB. Chrome and Edge have it on Windows, macOS, Linux and ChromeOS, and Chrome on Android tablets and phones (with a USB OTG cable); Firefox and Safari do not. The simulated arm and the Virtual Arduino work in every browser, this one too.';

/**
 * The Serial link panel's checkbox that lists every port (web/panels/serial-port.ts), as it reads:
 * the no-port message names it by these words, so the two cannot drift apart.
 */
export const SHOW_ALL_PORTS_LABEL = 'List every serial port (not only Arduinos and USB-serial adapters)';

export const errName = (e: unknown): string =>
  e instanceof Error || e instanceof DOMException ? e.name : '';

/**
 * A plain-words message for a failure to choose or open a port. `showAll`: the chooser listed
 * every port (else only Arduinos and USB-serial chips, see PORT_FILTERS).
 */
export function describeOpenError(e: unknown, showAll = true): string {
  const name = errName(e);
  const raw = e instanceof Error || e instanceof DOMException ? e.message : String(e);
  switch (name) {
    case 'NotFoundError':
      return (
        'No port was chosen. Click Connect and pick the Arduino in the list (it may be called “Arduino Mega 2560”, “USB Serial” or “USB2.0-Serial”); if it is not listed, check the cable (some USB cables only charge)' +
        (showAll ? '.' : `, or tick “${SHOW_ALL_PORTS_LABEL}” under Connect and click Connect again.`)
      );
    case 'SecurityError':
      return 'The browser refused to show the port list: it only does so right after a click on Connect, and not inside an embedded frame. Click Connect again.';
    case 'InvalidStateError':
      return 'This port is still open from an earlier connection that did not close, and closing it failed. Unplug the board’s USB cable, plug it back in and connect again (or reload the page).';
    case 'NetworkError':
      return (
        'The port could not be opened. Another program or tab is probably using it: close the Arduino IDE’s Serial Monitor, other serial terminals and any other Arm3R tab, then connect again. ' +
        'On Linux, your user must also be allowed to use serial ports: run “sudo usermod -aG dialout $USER”, then log out and back in.'
      );
    default:
      return `The port could not be opened (${raw || name || 'unknown error'}).`;
  }
}
