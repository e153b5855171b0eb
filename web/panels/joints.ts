/**
 * Joint panel: a slider and a number box per joint, in degrees, within the joint's limits; the
 * pen pose of the slider values (forward kinematics) shown live; Home. Moving a slider drives the
 * arm there (it follows at the servos' speed); when the arm moves on its own (a planned move) the
 * controls follow its commanded angles, except the one being edited.
 */
import type { JointVector } from '../../src/arm';
import { parseField } from '../../src/app/fields';
import { forward } from '../../src/kinematics';
import type { App } from '../state/app';
import { D2R, fixed, h, numberInput, R2D } from './dom';

export function jointsPanel(app: App): HTMLElement {
  const root = h('div', { role: 'group', 'aria-label': 'Joint angles' });
  const sliders: HTMLInputElement[] = [];
  const boxes: HTMLInputElement[] = [];
  const limitTexts: HTMLSpanElement[][] = [];
  let editing = -1; // the joint whose slider is being dragged
  const values = [...app.state.q];

  for (let j = 0; j < 3; j++) {
    const slider = h('input', {
      type: 'range',
      id: `joint-${j + 1}-slider`,
      step: '0.1',
      'aria-label': `θ${j + 1} slider (deg)`,
    });
    const box = numberInput({ id: `joint-${j + 1}`, step: '0.1', 'aria-describedby': 'joints-msg' });
    const lo = h('span', {});
    const hi = h('span', {});
    limitTexts.push([lo, hi]);
    sliders.push(slider);
    boxes.push(box);
    root.append(
      h(
        'div',
        { class: 'joint' },
        h('label', { for: box.id }, `θ${j + 1}`),
        slider,
        box,
        h('div', { class: 'limits', 'aria-hidden': 'true' }, lo, h('span', {}, 'deg'), hi),
      ),
    );
    slider.addEventListener('pointerdown', () => (editing = j));
    slider.addEventListener('focus', () => (editing = j));
    slider.addEventListener('blur', () => (editing = -1));
    slider.addEventListener('pointerup', () => (editing = document.activeElement === slider ? j : -1));
    slider.addEventListener('input', () => {
      values[j] = Number(slider.value) * D2R;
      box.value = fixed(Number(slider.value), 1);
      box.setAttribute('aria-invalid', 'false');
      msg.textContent = '';
      readout();
      drive();
    });
    box.addEventListener('change', () => {
      const [min, max] = app.state.arm.limits[j]!;
      const r = parseField(box.value, {
        label: `θ${j + 1}`,
        unit: 'deg',
        what: 'an angle',
        min: +(min * R2D).toFixed(1),
        max: +(max * R2D).toFixed(1),
      });
      if (!r.ok) {
        box.setAttribute('aria-invalid', 'true');
        msg.textContent = r.message + '.';
        return;
      }
      box.setAttribute('aria-invalid', 'false');
      msg.textContent = '';
      values[j] = Math.min(max, Math.max(min, r.value * D2R));
      slider.value = String(r.value);
      readout();
      drive();
    });
  }
  const pen = h('p', { class: 'readout', id: 'pen-readout', 'aria-live': 'polite' });
  const msg = h('p', { class: 'msg msg-bad', id: 'joints-msg', role: 'status' });
  const home = h('button', { type: 'button', id: 'joints-home' }, 'Home');
  root.append(pen, msg, h('div', { class: 'row' }, home));
  home.addEventListener('click', () => {
    msg.textContent = '';
    app.home().catch((e: unknown) => app.reportError(e));
  });

  function drive() {
    app.moveJoints([...values] as unknown as JointVector).catch((e: unknown) => app.reportError(e));
  }

  function readout() {
    try {
      const p = forward(app.state.arm, values as unknown as JointVector);
      pen.textContent = `Pen: x = ${fixed(p.x, 2)} cm, y = ${fixed(p.y, 2)} cm, φ = ${fixed(p.phi * R2D, 1)}°`;
    } catch (e) {
      pen.textContent = e instanceof Error ? e.message : String(e);
    }
  }

  function setLimits() {
    app.state.arm.limits.forEach(([min, max], j) => {
      sliders[j]!.min = String(+(min * R2D).toFixed(1));
      sliders[j]!.max = String(+(max * R2D).toFixed(1));
      boxes[j]!.dataset.min = sliders[j]!.min;
      boxes[j]!.dataset.max = sliders[j]!.max;
      limitTexts[j]![0]!.textContent = `${sliders[j]!.min}°`;
      limitTexts[j]![1]!.textContent = `${sliders[j]!.max}°`;
    });
  }

  /** Follow the arm's commanded angles, except the control being edited. */
  function follow(q: JointVector) {
    for (let j = 0; j < 3; j++) {
      if (j === editing || document.activeElement === boxes[j]) continue;
      values[j] = q[j]!;
      sliders[j]!.value = String(q[j]! * R2D);
      boxes[j]!.value = fixed(q[j]! * R2D, 1);
    }
    readout();
  }

  setLimits();
  follow(app.state.commanded ?? app.state.q);
  app.store.subscribe((s, prev) => {
    if (s.arm !== prev.arm) setLimits();
    // Show what the arm is told (the sliders' own values while editing); the views show both.
    if (s.commanded !== prev.commanded || s.q !== prev.q || s.arm !== prev.arm) follow(s.commanded ?? s.q);
  });
  return root;
}
