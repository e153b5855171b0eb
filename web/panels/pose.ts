/**
 * Pose panel: x, y (cm), phi (deg), the elbow choice, Go. The target is solved with IK as the
 * fields change; an unreachable or out-of-limits pose says why next to the fields and Go moves
 * nothing. The fields follow the target when it is set elsewhere (dragging in the top view).
 *
 * The elbow menu offers only the branches the arm's θ2 range allows (elbow down is θ2 > 0, up
 * θ2 < 0; the paper's θ2 in [-120, 0]° allows only up): an impossible one is disabled and the note
 * under the menu says why. A chosen branch is honoured or refused with why, never swapped for the
 * other, and the message changes with the choice.
 */
import { parseFields, type FieldSpec } from '../../src/app/fields';
import { ELBOW_PREFERENCES, elbowsInRange, type ElbowPreference } from '../../src/kinematics';
import { PAPER } from '../../src/arm';
import { presetIdOf } from '../../src/settings';
import type { PlanFailure } from '../../src/app/plan';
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
  const elbowOptions = Object.fromEntries(
    ELBOW_PREFERENCES.map((value) => [value, h('option', { value }, ELBOW_LABELS[value])]),
  ) as Record<ElbowPreference, HTMLOptionElement>;
  const elbow = h(
    'select',
    { id: 'pose-elbow', 'aria-describedby': 'pose-elbow-note pose-msg' },
    ...ELBOW_PREFERENCES.map((value) => elbowOptions[value]),
  );
  const elbowNote = h('p', { class: 'msg msg-note', id: 'pose-elbow-note' });
  const go = h(
    'button',
    { type: 'submit', class: 'primary', id: 'pose-go', 'aria-describedby': 'pose-msg' },
    'Go',
  );
  // The trajectory panel's Stretch to fit, offered where Go is pressed (App.stretchToFit).
  const stretch = h(
    'button',
    { type: 'button', id: 'pose-stretch', hidden: true, 'aria-describedby': 'pose-msg' },
    'Stretch to fit',
  );
  const msg = h('p', { class: 'msg', id: 'pose-msg', role: 'status', 'aria-live': 'polite' });
  const ik = h('p', { class: 'readout', id: 'pose-ik', 'aria-live': 'off' });
  // The arm the pose is solved for: a saved or example arm solves the same pose differently.
  const armLine = h('p', { class: 'msg msg-note', id: 'pose-arm' });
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
    h('div', { class: 'row' }, field('Elbow', elbow), go, stretch),
    elbowNote,
    msg,
    ik,
    armLine,
  );

  const read = () => parseFields({ x: inputs.x.value, y: inputs.y.value, phi: inputs.phi.value }, SPECS);

  const showFieldErrors = (errors: Partial<Record<'x' | 'y' | 'phi', string>>) => {
    for (const k of ['x', 'y', 'phi'] as const)
      inputs[k].setAttribute('aria-invalid', String(Boolean(errors[k])));
  };

  /** Which branches this arm's θ2 range allows: the others disabled, and why, under the menu. */
  const renderElbows = () => {
    const arm = app.state.arm;
    const allowed = elbowsInRange(arm);
    const [lo, hi] = arm.limits[1].map((v) => fixed(v * R2D, 0));
    elbowOptions.up.disabled = !allowed.up;
    elbowOptions.down.disabled = !allowed.down;
    const only = !allowed.down ? 'up' : !allowed.up ? 'down' : null;
    elbowNote.textContent = only
      ? `Elbow ${only === 'up' ? 'down needs θ2 > 0°' : 'up needs θ2 < 0°'}; this arm's θ2 is in [${lo}, ${hi}]°, so it goes elbow ${only}.`
      : '';
  };

  const renderArm = () => {
    const arm = app.state.arm;
    const a = arm.links.map((v) => String(+v.toFixed(2))).join(', ');
    armLine.textContent =
      `Arm: ${arm.name}, a = (${a}) cm` +
      (presetIdOf(arm) === 'paper'
        ? '.'
        : `; not the default “${PAPER.name}” (Settings changes it; it is kept in this browser).`);
  };

  const render = () => {
    const s = app.state;
    const r = read();
    if (!r.ok) return; // field messages stay until fixed
    showFieldErrors({});
    const chosen = s.elbow;
    // A reachable pose whose move cannot be planned (a duration or profile the servos cannot
    // follow, a cruise speed out of range, a line that cannot be followed): Go would do nothing,
    // so it says why here, next to Go, not only at the trajectory panel's field below.
    const failure = s.targetCheck.ok ? s.planFailure : null;
    stretch.hidden = failure?.shortest === undefined;
    if (s.targetCheck.ok) {
      const q = s.targetCheck.q;
      const branch = q[1] < 0 ? 'up' : 'down';
      const reachable = chosen === 'nearest' ? 'Reachable' : `Reachable elbow ${branch}, as chosen`;
      msg.className = failure ? 'msg msg-bad' : 'msg msg-ok';
      msg.textContent = failure
        ? `${reachable}, but Go cannot move there: ${goWhy(failure)}`
        : `${reachable}.`;
      ik.textContent = `IK: θ = (${q.map((v) => fixed(v * R2D, 1)).join(', ')})° · elbow ${branch}`;
      ik.hidden = false;
      elbow.setAttribute('aria-invalid', 'false');
    } else {
      msg.className = 'msg msg-bad';
      const allowed = elbowsInRange(s.arm);
      const impossible = chosen !== 'nearest' && !allowed[chosen];
      msg.textContent = impossible
        ? `Cannot go there elbow ${chosen}: this arm's θ2 range has no elbow-${chosen} pose; choose “nearest to now” or elbow ${chosen === 'up' ? 'down' : 'up'}.`
        : `Cannot go there: ${s.targetCheck.message}.`;
      // The elbow is what is wrong when the pose is reachable on the other branch.
      const otherOk =
        chosen !== 'nearest' && /^(elbow (up|down) would need|no elbow-)/.test(s.targetCheck.message);
      elbow.setAttribute('aria-invalid', String(impossible || otherOk));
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

  stretch.addEventListener('click', () => {
    app.stretchToFit();
    go.focus();
  });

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
  renderElbows();
  renderArm();
  render();
  app.store.subscribe((s, prev) => {
    if (s.target !== prev.target) fill();
    if (s.target !== prev.target || s.targetCheck !== prev.targetCheck || s.planFailure !== prev.planFailure)
      render();
    if (s.elbow !== prev.elbow) elbow.value = s.elbow;
    if (s.arm !== prev.arm) {
      renderElbows();
      renderArm();
    }
    if (s.elbow !== prev.elbow || s.arm !== prev.arm) render();
  });
  return form;
}

/** Where each plan failure is changed: the trajectory panel's fields, by their labels. */
const FIELD_NAMES: Record<string, string> = {
  duration: 'the Trajectory panel’s Duration',
  V: 'the Trajectory panel’s Cruise speed V',
};

/** Why Go cannot move, with the control that changes it (and what Stretch to fit would set). */
function goWhy(f: PlanFailure): string {
  const where = f.field ? FIELD_NAMES[f.field] : undefined;
  const fix =
    f.shortest !== undefined
      ? ` Stretch to fit sets ${FIELD_NAMES.duration} to ${+f.shortest.toFixed(2)} s.`
      : where
        ? ` Change ${where}.`
        : '';
  return `${f.message}.${fix}`;
}
