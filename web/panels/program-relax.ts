/**
 * Teaching by hand on a board: "Relax servos" switches the servos off (Connection.setServosEnabled:
 * on a board the protocol's `$E 0`, no pulses, the queue dropped), so a student moves the arm by
 * hand while the page follows its potentiometers (the board's measured angles); Teach then records
 * that pose. "Servos on" switches them on again: the firmware starts the command at the measured
 * angle (a soft start), so the arm holds where it was left. Whether they are off is the link's word
 * (LinkStatus.servosEnabled, in the App's state). Offered only on a board (a serial link) whose
 * firmware reports potentiometer feedback (the `feedback` capability); the simulated arm has no
 * hands to move it, so the panel says so.
 */
import type { App } from '../state/app';
import { h, setText } from './dom';

export interface RelaxControl {
  readonly element: HTMLElement;
}

const canRelax = (app: App): boolean => {
  const c = app.connection;
  const caps = app.state.link.firmware?.capabilities ?? [];
  return (
    c?.setServosEnabled !== undefined &&
    c.serial !== undefined &&
    caps.includes('feedback') &&
    app.state.link.state !== 'disconnected'
  );
};

export function relaxControl(app: App): RelaxControl {
  const button = h(
    'button',
    { type: 'button', id: 'program-relax', 'aria-pressed': 'false' },
    'Relax servos',
  );
  const note = h('span', { class: 'msg msg-note', id: 'program-relax-note' });
  const element = h('div', { class: 'row program-relax' }, button, note);
  const render = () => {
    const can = canRelax(app);
    const relaxed = can && app.state.link.servosEnabled === false;
    button.hidden = !can;
    button.setAttribute('aria-pressed', String(relaxed));
    setText(button, relaxed ? 'Servos on (hold here)' : 'Relax servos');
    setText(
      note,
      !can
        ? 'With a board connected, Relax servos lets you move the arm by hand, then Teach.'
        : relaxed
          ? 'The servos are off: move the arm by hand, then Teach. Turn them on before running.'
          : 'Relax the servos to move the arm by hand.',
    );
  };

  button.addEventListener('click', async () => {
    const c = app.connection;
    if (!c?.setServosEnabled) return render();
    const on = app.state.link.servosEnabled === false;
    try {
      await c.setServosEnabled(on);
    } catch (e) {
      app.reportError(
        `The servos were not switched ${on ? 'on' : 'off'}: ${e instanceof Error ? e.message : String(e)}`,
      );
    }
    render();
  });

  app.store.subscribe((s, prev) => {
    if (
      s.link.state !== prev.link.state ||
      s.link.firmware !== prev.link.firmware ||
      s.link.servosEnabled !== prev.link.servosEnabled ||
      s.connectionId !== prev.connectionId
    )
      render();
  });
  render();
  return { element };
}
