/**
 * Calibration: jog each servo and store its offset in the board's EEPROM.
 *
 * Jog moves one joint by a step from where it is commanded (an `M` move, slew-limited by the
 * firmware). To calibrate joint j: jog it until the link physically points at a known angle (for
 * example straight along the previous link, 0 deg, or square to it, 90 deg), type that angle and
 * press "Here it is": the offset becomes
 *
 *   offset' = offset + 100 * (theta_true - theta_commanded)      (0.01 degree)
 *
 * so that the same pulse now means theta_true (docs/protocol.md 5.4: u = dir * (theta - offset/100)),
 * written to the board (Connection.calibration.write: `$C j offset' dir uspd center`) and followed
 * by a move to theta_true, which keeps the servo where it is. "Save" stores everything
 * (calibration.save: `$S`); "Read" lists the board's values (calibration.read: `$C`).
 */
import type { JointVector } from '../../src/arm';
import type { CalibrationAccess } from '../../src/connection/types';
import type { JointCalibration } from '../../src/protocol';
import type { App } from '../state/app';
import { parseField } from '../../src/app/fields';
import { fixed, h, numberInput, R2D, D2R, setDisabled, setText } from './dom';

type Cal = { -readonly [K in keyof JointCalibration]: JointCalibration[K] };

const STEPS = [-5, -1, -0.1, 0.1, 1, 5];

export function calibrationPanel(app: App): HTMLElement {
  const root = h('div', { class: 'calibration' });
  const msg = h('p', { class: 'msg', id: 'cal-msg', role: 'status' });
  const cals: (Cal | null)[] = [null, null, null];
  const rows: { now: HTMLElement; off: HTMLElement; ref: HTMLInputElement; buttons: HTMLButtonElement[] }[] =
    [];

  const say = (text: string, bad = false) => {
    msg.textContent = text;
    msg.className = `msg ${bad ? 'msg-bad' : 'msg-ok'}`;
  };
  /** The calibration of a board (a serial link); the simulated arm has no servos to calibrate. */
  const link = (): CalibrationAccess | null =>
    app.connection?.serial && app.connection.calibration ? app.connection.calibration : null;
  const commanded = (): JointVector | null => app.state.link.commanded;

  /** Runs one calibration call; its refusal is said in the panel. */
  const act = async <T>(call: (c: CalibrationAccess) => Promise<T>): Promise<{ value: T } | null> => {
    const l = link();
    if (!l) {
      say('Connect to a board first (Serial link panel).', true);
      return null;
    }
    try {
      return { value: await call(l) };
    } catch (e) {
      say(e instanceof Error ? e.message : String(e), true);
      return null;
    }
  };

  const read = async () => {
    const got = await act((c) => c.read());
    if (!got) return;
    for (const c of got.value)
      cals[c.joint - 1] = { offset: c.offset, dir: c.dir, uspd: c.uspd, center: c.center };
    render();
    say('Read the calibration from the board.');
  };

  const jog = (j: number, stepDeg: number) => {
    const c = commanded();
    if (!c) return say('Connect to a board first (Serial link panel).', true);
    const q = [...c] as [number, number, number];
    q[j] = q[j]! + stepDeg * D2R;
    const [lo, hi] = app.state.arm.limits[j]!;
    q[j] = Math.min(hi, Math.max(lo, q[j]!));
    app.moveJoints(q).catch((e: unknown) => say(String(e), true));
  };

  const setHere = async (j: number) => {
    const c = commanded();
    const cal = cals[j];
    if (!c) return say('Connect to a board first (Serial link panel).', true);
    if (!cal) return say('Read the calibration first (Read from board).', true);
    const read = parseField(rows[j]!.ref.value, {
      label: `The true angle of joint ${j + 1}`,
      unit: 'deg',
      what: 'the angle it really has now (for example 90)',
    });
    if (!read.ok) return say(`${read.message}.`, true);
    const ref = read.value;
    const delta = ref - c[j]! * R2D;
    if (Math.abs(delta) > 30)
      return say(
        `That is ${fixed(delta, 1)} deg from the command; jog closer first (at most 30 deg apart).`,
        true,
      );
    const offset = Math.round(cal.offset + 100 * delta);
    if (offset < -18000 || offset > 18000)
      return say(`The offset would be ${offset}, outside -18000..18000.`, true);
    const ok = await act((c) => c.write((j + 1) as 1 | 2 | 3, { ...cal, offset }));
    if (!ok) return;
    cal.offset = offset;
    const q = [...c] as [number, number, number];
    q[j] = ref * D2R;
    await app.moveJoints(q);
    render();
    say(`Joint ${j + 1}: offset ${offset} (0.01 deg). Press Save to keep it after a reset.`);
  };

  for (let j = 0; j < 3; j++) {
    const now = h('span', { class: 'cal-now', id: `cal-now-${j + 1}` });
    const off = h('span', { class: 'cal-off', id: `cal-off-${j + 1}` });
    const ref = numberInput({
      step: '0.1',
      id: `cal-ref-${j + 1}`,
      'aria-label': `True angle of joint ${j + 1} (deg)`,
      placeholder: 'deg',
    });
    const buttons = STEPS.map((s) => {
      const b = h(
        'button',
        { type: 'button', class: 'cal-jog', 'aria-label': `Jog joint ${j + 1} by ${s} deg` },
        (s > 0 ? '+' : '') + String(s),
      );
      b.addEventListener('click', () => jog(j, s));
      return b;
    });
    const here = h('button', { type: 'button', id: `cal-set-${j + 1}` }, 'Here it is');
    here.addEventListener('click', () => void setHere(j));
    buttons.push(here);
    rows.push({ now, off, ref, buttons });
    root.append(
      h(
        'fieldset',
        { class: 'cal-joint' },
        h('legend', {}, `Joint ${j + 1}`, ' ', now),
        h('div', { class: 'cal-jogs' }, ...buttons.slice(0, STEPS.length)),
        h('div', { class: 'row' }, h('label', { for: ref.id }, 'It really is'), ref, here),
        off,
      ),
    );
  }
  const readBtn = h('button', { type: 'button', id: 'cal-read' }, 'Read from board');
  const save = h('button', { type: 'button', class: 'primary', id: 'cal-save' }, 'Save to EEPROM');
  const defaults = h('button', { type: 'button', id: 'cal-defaults' }, 'Defaults');
  readBtn.addEventListener('click', () => void read());
  save.addEventListener('click', async () => {
    if (await act((c) => c.save())) say('Saved in the board’s EEPROM: it is restored at every start.');
  });
  defaults.addEventListener('click', async () => {
    if (await act((c) => c.restore())) {
      await read();
      say('Defaults restored in the board (not saved: press Save to keep them).');
    }
  });
  root.append(h('div', { class: 'row' }, readBtn, save, defaults), msg);

  const render = () => {
    const on = !!link() && app.state.link.state !== 'disconnected';
    const c = commanded();
    rows.forEach((r, j) => {
      setText(r.now, c && on ? `${fixed(c[j]! * R2D, 2)}°` : '');
      const cal = cals[j];
      setText(
        r.off,
        cal
          ? `offset ${cal.offset}, direction ${cal.dir}, ${cal.uspd / 100} µs/deg, centre ${cal.center} µs`
          : '',
      );
      for (const b of r.buttons) setDisabled(b, !on);
    });
    for (const b of [readBtn, save, defaults]) setDisabled(b, !on);
    if (!on && !msg.textContent) {
      msg.textContent = 'Connect to a board (Serial link panel) to jog and calibrate its servos.';
      msg.className = 'msg msg-note';
    }
  };
  render();
  app.store.subscribe((s, prev) => {
    if (s.link !== prev.link) render();
  });
  return root;
}
