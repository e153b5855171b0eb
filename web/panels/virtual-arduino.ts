/**
 * The Virtual Arduino's panel (its entry in the connection menu, "Virtual Arduino (real firmware,
 * no board)", is `virtualArduinoEntry` in web/connection/virtual-arduino.ts): the board's LCD as the
 * firmware draws it, how fast the simulation runs, and the board's reset button and cable (for a
 * classroom demo of what the link does when things go wrong). The serial status, console and
 * calibration panels work with it as with a real board (serial.ts).
 *
 * It says plainly when this computer simulates the board slower than real time (every move then
 * takes longer than planned, by that factor), what the LCD's fields mean, and why the arm is drawn
 * at the board's start pose once connected (its servos start centred, not at the page's home).
 */
import type { App } from '../state/app';
import {
  UNPLUGGED,
  VIRTUAL_ID,
  virtualArduino,
  virtualArduinoUnavailable,
  type VirtualTelemetry,
} from '../connection/virtual-arduino';
import { lcdView } from './lcd';
import { virtualFlashSection } from '../flash/virtual-flash';
import { fixed, h, R2D, setText } from './dom';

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
  const lcdKey = h(
    'p',
    { class: 'va-lcd-key', id: 'va-lcd-key' },
    'Top row: the board’s state (Idle, Run, Hold, Stop, Alarm), Q = free places in its move queue ' +
      '(32 = empty), E = the last error number. Bottom row: the commanded θ1, θ2, θ3 in whole ' +
      'degrees, then the pen: U = up, D = down.',
  );
  const figures = h('p', { class: 'va-figures', id: 'va-figures' });
  const slow = h('p', { class: 'msg msg-warn', id: 'va-slow', role: 'status' });
  const start = h('p', { class: 'msg msg-note', id: 'va-start' });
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
  const led = h('p', { class: 'va-led', id: 'va-led' });
  root.append(
    hint,
    h('div', { class: 'row' }, use),
    lcd.root,
    lcdKey,
    start,
    slow,
    figures,
    led,
    h('div', { class: 'row' }, reset, unplug),
    virtualFlashSection(app, VIRTUAL_ID),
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
    lcdKey.hidden = !virtualArduino.running;
    if (!on) setText(start, '');
    // Pin 13's LED: the bootloader blinks it while it waits, a blink sketch does too.
    setText(led, virtualArduino.running && t ? `LED L (pin 13): ${t.board.led ? 'on' : 'off'}` : '');
    if (!virtualArduino.running || !t) {
      setText(figures, mine ? 'Starting the board…' : 'The board is off.');
      setText(slow, '');
      return;
    }
    const s = t.speed;
    const tm = virtualArduino.timings;
    // The first report comes before a speed window has been measured: say so, not "0.00×".
    const measured = s.realTime > 0 && s.load > 0;
    setText(
      figures,
      (measured
        ? `ATmega2560 at 16 MHz, simulated at ${fixed(s.mhz, 1)} MHz when running ` +
          `(${fixed(s.realTime, 2)}× real time, ${fixed(s.load * 100, 0)}% of the worker)` +
          (s.droppedMs > 0 ? `, fell behind by ${fixed(s.droppedMs, 0)} ms` : '')
        : 'ATmega2560 at 16 MHz; measuring how fast this computer simulates it…') +
        `. Board up ${fixed(t.board.timeS, 0)} s` +
        (tm.startMs !== null ? `, started in ${fixed(tm.startMs, 0)} ms` : '') +
        `. Resets: ${t.board.resets.external}.`,
    );
    setText(slow, measured ? slowText(s.realTime) : '');
  };

  // Once connected, the arm is drawn where the board says it is: its start pose, said once.
  let awaitingStart = false;
  const startPose = (measured: readonly number[]) => {
    const q = measured.map((v) => fixed(v * R2D, 0)).join(', ');
    setText(
      start,
      `The board started its servos centred, at θ = (${q})°, so the arm is drawn there, not at the ` +
        'page’s home (0, 0, 0)°: the page shows where the board says the arm is. Home moves it there.',
    );
  };
  render(null);
  virtualArduino.onTelemetry(render);
  app.store.subscribe((s, prev) => {
    if (s.connectionId !== prev.connectionId || s.link.state !== prev.link.state)
      render(virtualArduino.telemetry);
    // A pulled cable is said once, in full, in the alert bar (the connection bar and the Serial
    // link panel leave out what the alert bar says; the move it ended is not reported again).
    if (
      s.connectionId === VIRTUAL_ID &&
      s.link.state === 'disconnected' &&
      prev.link.state !== 'disconnected' &&
      s.link.message?.includes(UNPLUGGED)
    )
      app.reportError(s.link.message);
    if (s.connectionId === VIRTUAL_ID && s.link.state === 'connecting') awaitingStart = true;
    if (awaitingStart && s.connectionId === VIRTUAL_ID && s.link.state !== 'connecting' && s.link.measured) {
      awaitingStart = false;
      startPose(s.link.measured);
    }
  });
  return root;
}

/**
 * What a simulation slower than real time means for the student, or '' when it keeps up (within
 * 10 %): "0.2× real time: every move takes 5× as long as planned (a 2 s move about 10 s)".
 */
export function slowText(realTime: number): string {
  if (!(realTime > 0) || realTime >= 0.9) return '';
  const k = 1 / realTime;
  const factor = k < 10 ? fixed(k, 1) : fixed(k, 0);
  return (
    `This computer simulates the board at ${fixed(realTime, 2)}× real time: every move takes ` +
    `${factor}× as long as planned (a 2 s move about ${fixed(2 * k, 0)} s), and the status stays ` +
    'true to the board. Closing other programs or tabs speeds it up.'
  );
}

export function mountVirtualArduinoPanel(app: App): void {
  app.mountPanel({ id: 'virtual-arduino', title: 'Virtual Arduino', body: virtualPanel(app), order: 58 });
}
