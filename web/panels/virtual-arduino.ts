/**
 * The Virtual Arduino's panel (its entry in the connection menu, "Virtual Arduino (real firmware,
 * no board)", is `virtualArduinoEntry` in web/connection/virtual-arduino.ts): the board's LCD as the
 * firmware draws it, how fast the simulation runs, and the board's reset button and cable (for a
 * classroom demo of what the link does when things go wrong). The serial status, console and
 * calibration panels work with it as with a real board (serial.ts).
 */
import type { App } from '../state/app';
import {
  VIRTUAL_ID,
  virtualArduino,
  virtualArduinoUnavailable,
  type VirtualTelemetry,
} from '../connection/virtual-arduino';
import { lcdView } from './lcd';
import { fixed, h } from './dom';

export { VIRTUAL_ID };

function virtualPanel(app: App): HTMLElement {
  const root = h('div', { class: 'virtual-arduino', id: 'va-panel' });
  const hint = h(
    'p',
    { class: 'va-hint', id: 'va-hint' },
    'No board? The Virtual Arduino runs this project’s own firmware, byte for byte, on a simulated Mega 2560 and arm inside the page.',
  );
  const use = h('button', { type: 'button', class: 'primary', id: 'va-connect' }, 'Use the Virtual Arduino');
  const lcd = lcdView();
  const figures = h('p', { class: 'va-figures', id: 'va-figures' });
  const reset = h(
    'button',
    { type: 'button', id: 'va-reset', title: 'Press the board’s reset button' },
    'Reset button',
  );
  const unplug = h(
    'button',
    { type: 'button', id: 'va-unplug', title: 'Pull the USB cable out (the board keeps running)' },
    'Pull the cable',
  );
  root.append(
    hint,
    h('div', { class: 'row' }, use),
    lcd.root,
    figures,
    h('div', { class: 'row' }, reset, unplug),
  );

  const why = virtualArduinoUnavailable();
  if (why) {
    use.disabled = true;
    hint.textContent = why;
  }
  use.addEventListener('click', () => {
    const on = app.state.connectionId === VIRTUAL_ID && app.state.link.state !== 'disconnected';
    (on ? app.disconnect() : app.connect(VIRTUAL_ID)).catch((e: unknown) => app.reportError(e));
  });
  reset.addEventListener('click', () => virtualArduino.pressReset());
  unplug.addEventListener('click', () => virtualArduino.unplug());

  const render = (t: VirtualTelemetry | null) => {
    const mine = app.state.connectionId === VIRTUAL_ID;
    const on = mine && app.state.link.state !== 'disconnected';
    use.textContent = on
      ? 'Disconnect'
      : mine && virtualArduino.running
        ? 'Connect again'
        : 'Use the Virtual Arduino';
    hint.hidden = mine;
    reset.disabled = !virtualArduino.running;
    unplug.disabled = !on;
    lcd.show(virtualArduino.running && t ? t.board.lcd : null, t?.board.backlight ?? false);
    if (!virtualArduino.running || !t) {
      figures.textContent = mine ? 'Starting the board…' : 'The board is off.';
      return;
    }
    const s = t.speed;
    const tm = virtualArduino.timings;
    figures.textContent =
      `ATmega2560 at 16 MHz, simulated at ${fixed(s.mhz, 1)} MHz when running ` +
      `(${fixed(s.realTime, 2)}× real time, ${fixed(s.load * 100, 0)}% of the worker)` +
      (s.droppedMs > 0 ? `, fell behind by ${fixed(s.droppedMs, 0)} ms` : '') +
      `. Board up ${fixed(t.board.timeS, 0)} s` +
      (tm.startMs !== null ? `, started in ${fixed(tm.startMs, 0)} ms` : '') +
      `. Resets: ${t.board.resets.external}.`;
  };
  render(null);
  virtualArduino.onTelemetry(render);
  app.store.subscribe((s, prev) => {
    if (s.connectionId !== prev.connectionId || s.link.state !== prev.link.state)
      render(virtualArduino.telemetry);
  });
  return root;
}

export function mountVirtualArduinoPanel(app: App): void {
  app.mountPanel({ id: 'virtual-arduino', title: 'Virtual Arduino', body: virtualPanel(app), order: 58 });
}
