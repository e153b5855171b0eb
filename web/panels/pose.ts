/**
 * Pose panel: x, y (cm), phi (deg), the elbow choice, Go. The target is solved with IK as the
 * fields change; an unreachable or out-of-limits pose says why next to the fields and Go moves
 * nothing. The fields follow the target when it is set elsewhere (dragging in the top view).
 */
import { parseFields, type FieldSpec } from '../../src/app/fields';
import { ELBOW_PREFERENCES, type ElbowPreference } from '../../src/kinematics';
import type { App } from '../state/app';
import { D2R, fixed, h, numberInput, R2D, field } from './dom';

const ELBOW_LABELS: Record<ElbowPreference, string> = {
  nearest: 'nearest to now',
  up: 'elbow up (θ2 < 0)',
  down: 'elbow down (θ2 > 0)',
};

const SPECS: Record<'x' | 'y' | 'phi', FieldSpec> = {
  x: { label: 'x', unit: 'cm', what: 'a position' },
  y: { label: 'y', unit: 'cm', what: 'a position' },
  phi: { label: 'φ', unit: 'deg', what: 'an angle' },
};

export function posePanel(app: App): HTMLElement {
  const inputs = {
    x: numberInput({ id: 'pose-x', step: '0.1', 'aria-describedby': 'pose-msg' }),
    y: numberInput({ id: 'pose-y', step: '0.1', 'aria-describedby': 'pose-msg' }),
    phi: numberInput({ id: 'pose-phi', step: '1', 'aria-describedby': 'pose-msg' }),
  };
  const elbow = h(
    'select',
    { id: 'pose-elbow' },
    ...ELBOW_PREFERENCES.map((value) => h('option', { value }, ELBOW_LABELS[value])),
  );
  const go = h('button', { type: 'submit', class: 'primary', id: 'pose-go' }, 'Go');
  const msg = h('p', { class: 'msg', id: 'pose-msg', role: 'status', 'aria-live': 'polite' });
  const ik = h('p', { class: 'readout', id: 'pose-ik', 'aria-live': 'off' });
  const form = h(
    'form',
    { 'aria-label': 'Target pose', novalidate: true },
    h(
      'div',
      { class: 'row' },
      field('x (cm)', inputs.x),
      field('y (cm)', inputs.y),
      field('φ (deg)', inputs.phi),
    ),
    h('div', { class: 'row' }, field('Elbow', elbow), go),
    msg,
    ik,
  );

  const read = () => parseFields({ x: inputs.x.value, y: inputs.y.value, phi: inputs.phi.value }, SPECS);

  const showFieldErrors = (errors: Partial<Record<'x' | 'y' | 'phi', string>>) => {
    for (const k of ['x', 'y', 'phi'] as const)
      inputs[k].setAttribute('aria-invalid', String(Boolean(errors[k])));
  };

  const render = () => {
    const s = app.state;
    const r = read();
    if (!r.ok) return; // field messages stay until fixed
    showFieldErrors({});
    if (s.targetCheck.ok) {
      msg.className = 'msg msg-ok';
      msg.textContent = 'Reachable.';
      const q = s.targetCheck.q;
      ik.textContent = `IK: θ = (${q.map((v) => fixed(v * R2D, 1)).join(', ')})° · elbow ${q[1] < 0 ? 'up' : 'down'}`;
      ik.hidden = false;
    } else {
      msg.className = 'msg msg-bad';
      msg.textContent = `Cannot go there: ${s.targetCheck.message}.`;
      ik.hidden = true;
    }
  };

  const fill = () => {
    const t = app.state.target;
    const active = document.activeElement;
    if (active !== inputs.x) inputs.x.value = fixed(t.x, 2);
    if (active !== inputs.y) inputs.y.value = fixed(t.y, 2);
    if (active !== inputs.phi) inputs.phi.value = fixed(t.phi * R2D, 1);
  };

  const onInput = () => {
    const r = read();
    if (!r.ok) {
      showFieldErrors(r.errors);
      msg.className = 'msg msg-bad';
      msg.textContent = r.messages.join('; ') + '.';
      ik.hidden = true;
      return;
    }
    app.setTarget({ x: r.values.x, y: r.values.y, phi: r.values.phi * D2R });
  };
  for (const i of Object.values(inputs)) i.addEventListener('input', onInput);
  elbow.addEventListener('change', () => app.setElbow(elbow.value as ElbowPreference));

  form.addEventListener('submit', (e) => {
    e.preventDefault();
    const r = read();
    if (!r.ok) {
      onInput();
      return;
    }
    const check = app.setTarget(
      { x: r.values.x, y: r.values.y, phi: r.values.phi * D2R },
      { preview: false },
    );
    if (!check.ok) {
      render();
      return;
    }
    app.go().catch((err: unknown) => app.reportError(err));
  });

  fill();
  render();
  app.store.subscribe((s, prev) => {
    if (s.target !== prev.target) fill();
    if (s.target !== prev.target || s.targetCheck !== prev.targetCheck) render();
    if (s.elbow !== prev.elbow) elbow.value = s.elbow;
  });
  return form;
}
