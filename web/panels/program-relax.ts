/**
 * Teaching by hand on a board: "Relax servos" sends the protocol's `$E 0` (no pulses: the servos
 * go limp, the queue is dropped), so a student moves the arm by hand while the page follows its
 * potentiometers (the board's measured angles); Teach then records that pose. "Servos on" sends
 * `$E 1`: the firmware starts the command at the measured angle (a soft start), so the arm holds
 * where it was left. Offered only on a link that talks the protocol (`raw`) to firmware that
 * reports potentiometer feedback (the `feedback` capability); the simulated arm has no hands to
 * move it, so the panel says so.
 */
import type { App } from '../state/app';
import { h, setText } from './dom';

export interface RelaxControl {
  readonly element: HTMLElement;
}

const canRelax = (app: App): boolean => {
  const c = app.connection;
  const caps = app.state.link.firmware?.capabilities ?? [];
  return Boolean(c?.raw) && caps.includes('feedback') && app.state.link.state !== 'disconnected';
};

export function relaxControl(app: App): RelaxControl {
  const button = h(
    'button',
    { type: 'button', id: 'program-relax', 'aria-pressed': 'false' },
    'Relax servos',
  );
  const note = h('span', { class: 'msg msg-note', id: 'program-relax-note' });
  const element = h('div', { class: 'row program-relax' }, button, note);
  let relaxed = false;

  const render = () => {
    const can = canRelax(app);
    button.hidden = !can;
    if (!can) relaxed = false;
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
    const raw = app.connection?.raw;
    if (!raw) return render();
    const want = !relaxed;
    try {
      const reply = await raw(want ? '$E 0' : '$E 1');
      const last = reply[reply.length - 1] ?? '';
      if (!last.startsWith('ok')) throw new Error(`the board answered “${last.slice(0, 60)}”`);
      relaxed = want;
    } catch (e) {
      app.reportError(
        `The servos were not switched ${want ? 'off' : 'on'}: ${e instanceof Error ? e.message : String(e)}`,
      );
    }
    render();
  });

  app.store.subscribe((s, prev) => {
    if (
      s.link.state !== prev.link.state ||
      s.link.firmware !== prev.link.firmware ||
      s.connectionId !== prev.connectionId
    )
      render();
  });
  render();
  return { element };
}
