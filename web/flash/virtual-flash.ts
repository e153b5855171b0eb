/**
 * Flashing the Virtual Arduino exactly as a real board: its port is opened raw (the page's link
 * lets go of it first), the flasher resets it into the Mega's real bootloader by DTR, and writes
 * through it (web/flash/controller.ts, src/flash). After Arm3R firmware is installed the page
 * connects to it, as after plugging in a board.
 */
import type { App } from '../state/app';
import { virtualArduino } from '../connection/virtual-arduino';
import { shippedFirmware } from '../connection/shipped-firmware';
import { FlashController, type FlashTarget } from './controller';
import { flashSection } from './panel';
import { programOutputView } from './program-output-view';
import { reconnectAfterFlash } from './reconnect';

/**
 * The latency allowance per exchange, in board time. The worker runs the board in slices of up to
 * 100 ms of board time on a busy machine and posts the board's bytes at a slice's end; a request
 * that arrives mid-slice is delivered at its end, so an answer can reach the page two slices
 * after its request, plus the page's own 50 ms.
 */
export const VIRTUAL_SLACK_MS = 250;

/** The Virtual Arduino's flashes (one board, one controller). */
export const virtualFlash = new FlashController();

export function virtualFlashSection(app: App, connectionId: string): HTMLElement {
  let wasConnected = false;
  const output = programOutputView('va');
  const target = (): FlashTarget => ({
    label: 'the Virtual Arduino',
    open: async () => {
      output.clear();
      wasConnected = app.state.connectionId === connectionId && app.state.link.state !== 'disconnected';
      if (wasConnected) await app.disconnect();
      return virtualArduino.openTransport();
    },
    reset: () => virtualArduino.pulseDtr(),
    clock: virtualArduino.flashClock,
    slackMs: VIRTUAL_SLACK_MS,
    finish: async (result, job) => {
      if (result.ok) virtualArduino.rememberProgram(job.arm3r ? 'arm3r' : 'other');
      // A student's own program: show what it prints (nothing else would, until a connection's
      // error quoted it).
      if (result.ok && !job.arm3r) output.watch(job.name, await virtualArduino.openTransport());
      return reconnectAfterFlash(app, connectionId, result, job, wasConnected);
    },
  });
  const section = flashSection(virtualFlash, {
    idPrefix: 'va',
    target,
    arm3r: async () => ({ name: 'Arm3R firmware', hex: (await shippedFirmware()).hex }),
  });
  const erase = document.createElement('button');
  erase.type = 'button';
  erase.id = 'va-erase';
  erase.textContent = 'Erase its program';
  erase.title = 'Switch the board off and back on with only its bootloader, as a Mega comes from the shop';
  erase.addEventListener('click', () => {
    if (virtualFlash.busy) return;
    const on = app.state.connectionId === connectionId && app.state.link.state !== 'disconnected';
    (on ? app.disconnect() : Promise.resolve())
      .then(() => virtualArduino.eraseProgram())
      .catch((e: unknown) => app.reportError(e));
  });
  virtualFlash.subscribe((s) => (erase.disabled = s.kind === 'running'));
  section.actions.append(erase);
  section.element.append(output.element);
  return section.element;
}
