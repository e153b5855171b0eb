/**
 * The Program panel's step editor: a small form for one step, its fields depending on the kind
 * (a pose, joint angles, via points, the pen, a wait, text to write; a move's elbow, profile and
 * duration). What is typed is read into a plain step object and checked by src/program's own
 * validator (parseStep), so the panel and a file refuse the same things with the same words; the
 * field the message names is marked invalid.
 */
import { ELBOW_PREFERENCES } from '../../src/kinematics/elbow';
import { PROFILES } from '../../src/trajectory/profiles';
import { PROGRAM_FONTS, type Step } from '../../src/program/types';
import { parseStep } from '../../src/program/validate';
import { readNumber } from '../../src/app/fields';
import { field, h, numberInput } from './dom';

export interface StepForm {
  readonly element: HTMLFormElement;
  /** The step typed, or why not (the field's input is marked invalid). */
  read(): { ok: true; step: Step } | { ok: false; message: string };
}

/** A typed number as a number (the page's one reading, fields.ts); anything else as typed (the validator says what is wrong). */
function numberOf(text: string): number | string | undefined {
  if (text.trim() === '') return undefined;
  const r = readNumber(text);
  return r.ok ? r.value : text;
}

const fmt = (v: number | undefined) => (v === undefined ? '' : String(v));

/** The fonts as the Writing panel names them. */
const FONT_NAMES: Record<(typeof PROGRAM_FONTS)[number], string> = {
  arm3r: 'Arm3R (capitals, digits)',
  hershey: 'Hershey Simplex (all ASCII)',
};

function select(id: string, options: readonly string[], value: string, labels: Record<string, string> = {}) {
  const s = h('select', { id });
  for (const o of options) s.append(h('option', { value: o }, labels[o] ?? o));
  s.value = value;
  return s;
}

/** The form for `step`; `idPrefix` keeps ids unique (one form is open at a time). */
export function stepForm(step: Step, idPrefix: string): StepForm {
  const form = h('form', { class: 'step-form', 'aria-label': 'Edit the step' });
  /** Inputs by the field name the validator uses in its messages. */
  const inputs = new Map<string, HTMLInputElement | HTMLSelectElement | HTMLTextAreaElement>();
  const add = (
    name: string,
    label: string,
    input: HTMLInputElement | HTMLSelectElement | HTMLTextAreaElement,
    hint?: string,
  ) => {
    inputs.set(name, input);
    form.append(field(label, input, hint));
    return input;
  };
  const num = (name: string, label: string, value: number | undefined, attrs = {}, hint?: string) =>
    add(
      name,
      label,
      numberInput({ id: `${idPrefix}-${name.replace(/\W/g, '')}`, value: fmt(value), ...attrs }),
      hint,
    );
  const read = (name: string) => numberOf(inputs.get(name)?.value ?? '');

  const pose = 'pose' in step ? step.pose : undefined;
  const timed =
    step.kind === 'move' ||
    step.kind === 'line' ||
    step.kind === 'joints' ||
    step.kind === 'via' ||
    step.kind === 'home';
  switch (step.kind) {
    case 'move':
    case 'line':
      num('x', 'x (cm)', pose?.x);
      num('y', 'y (cm)', pose?.y);
      num('φ', 'φ (°)', pose?.phi);
      break;
    case 'joints':
      step.q.forEach((v, j) => num(`θ${j + 1}`, `θ${j + 1} (°)`, v));
      break;
    case 'via': {
      const text = h('textarea', { id: `${idPrefix}-points`, rows: 3, spellcheck: 'false' });
      text.value = step.points.map((p) => `${p.x}, ${p.y}, ${p.phi}`).join('\n');
      add('points', 'Points: x (cm), y (cm), φ (°), one a line', text);
      add('space', 'Space', select(`${idPrefix}-space`, ['joint', 'cartesian'], step.space ?? 'joint'));
      break;
    }
    case 'pen':
      add('pen', 'Pen', select(`${idPrefix}-pen`, ['up', 'down'], step.pen));
      break;
    case 'wait':
      num('seconds', 'Wait (s)', step.seconds, { min: 0 });
      break;
    case 'write': {
      const t = h('input', { type: 'text', id: `${idPrefix}-text`, maxlength: 200, autocomplete: 'off' });
      t.value = step.text;
      add('text', 'Text', t);
      num('x', 'Centre x (cm)', step.x);
      num('y', 'Centre y (cm)', step.y);
      num('letter height', 'Letter height (cm)', step.height);
      add('font', 'Font', select(`${idPrefix}-font`, PROGRAM_FONTS, step.font ?? 'arm3r', FONT_NAMES));
      break;
    }
    case 'home':
      break;
  }
  if (step.kind === 'move' || step.kind === 'line' || step.kind === 'via')
    add('elbow', 'Elbow', select(`${idPrefix}-elbow`, ELBOW_PREFERENCES, step.elbow ?? 'nearest'));
  if (timed) {
    add('profile', 'Profile', select(`${idPrefix}-profile`, PROFILES, step.profile ?? 'quintic'));
    const d = step.duration;
    num(
      'duration',
      'Duration (s)',
      d === 'auto' ? undefined : d,
      { min: 0, placeholder: 'auto' },
      'Empty: as fast as the servos allow.',
    );
  }
  const save = h('button', { type: 'submit', class: 'primary' }, 'Save step');
  const cancel = h('button', { type: 'button', class: 'step-cancel' }, 'Cancel');
  form.append(h('div', { class: 'row' }, save, cancel));

  function raw(): Record<string, unknown> {
    const o: Record<string, unknown> = { kind: step.kind };
    const opt = (key: string, name: string) => {
      const v = read(name);
      if (v !== undefined) o[key] = v;
    };
    switch (step.kind) {
      case 'move':
      case 'line':
        o.pose = { x: read('x'), y: read('y'), phi: read('φ') };
        break;
      case 'joints':
        o.q = [read('θ1'), read('θ2'), read('θ3')];
        break;
      case 'via':
        o.points = inputs
          .get('points')!
          .value.split('\n')
          .filter((l) => l.trim() !== '')
          .slice(0, 51)
          .map((line) => {
            const [x, y, phi, ...more] = line.split(/[,;\s]+/).filter((t) => t !== '');
            return more.length
              ? line.slice(0, 40)
              : { x: numberOf(x ?? ''), y: numberOf(y ?? ''), phi: numberOf(phi ?? '') };
          });
        o.space = inputs.get('space')!.value;
        break;
      case 'pen':
        o.pen = inputs.get('pen')!.value;
        break;
      case 'wait':
        o.seconds = read('seconds');
        break;
      case 'write':
        o.text = inputs.get('text')!.value;
        opt('x', 'x');
        opt('y', 'y');
        opt('height', 'letter height');
        o.font = inputs.get('font')!.value;
        break;
      case 'home':
        break;
    }
    if (inputs.has('elbow') && inputs.get('elbow')!.value !== 'nearest') o.elbow = inputs.get('elbow')!.value;
    if (timed) {
      o.profile = inputs.get('profile')!.value;
      const d = inputs.get('duration')!.value.trim();
      if (d !== '' && d !== 'auto') o.duration = numberOf(d);
    }
    return o;
  }

  return {
    element: form,
    read() {
      for (const i of inputs.values()) i.removeAttribute('aria-invalid');
      const r = parseStep(raw());
      if (r.ok) return r;
      // "point 2 x" names the points box; other fields are their own input.
      const name = r.field?.startsWith('point') ? 'points' : r.field;
      const bad = name ? inputs.get(name) : undefined;
      bad?.setAttribute('aria-invalid', 'true');
      bad?.focus();
      return { ok: false, message: r.message };
    },
  };
}
