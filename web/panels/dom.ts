/** Small DOM helpers for the panels: elements with text and attributes, never HTML strings. */
import { numberIn } from '../../src/app/fields';

type Attrs = Record<string, string | number | boolean | undefined>;

/** Create an element; attributes set with setAttribute (boolean true = present), children as nodes or text. */
export function h<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attrs: Attrs = {},
  ...children: (Node | string | null | undefined | false)[]
): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === false) continue;
    if (k === 'class') e.className = String(v);
    else e.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children) if (c !== null && c !== undefined && c !== false) e.append(c);
  return e;
}

let nextId = 0;
/** A unique id for label/for pairs. */
export function uid(prefix: string): string {
  return `${prefix}-${++nextId}`;
}

const LABELABLE = 'input:not([type=hidden]), select, textarea, button, meter, output, progress';

/**
 * A labelled field: <div class="field"><label for>text</label>element</div>. When the element is
 * a wrapper (a form, a row), the label names the first control inside it.
 */
export function field(label: string, input: HTMLElement, hint?: string): HTMLDivElement {
  const target = input.matches(LABELABLE) ? input : (input.querySelector<HTMLElement>(LABELABLE) ?? input);
  if (!target.id) target.id = uid('f');
  return h(
    'div',
    { class: 'field' },
    h('label', { for: target.id }, label),
    input,
    hint ? h('span', { class: 'msg msg-note' }, hint) : null,
  );
}

/**
 * A number field: a text input (class "num") read by src/app/fields.ts, the page's one reading of
 * numbers. Not <input type=number>: there the browser reads the text in its own locale and hands
 * the page only its result, so "12,5" typed in an English-locale Chrome arrived as 125, silently;
 * as text, the page sees what was typed and reads a decimal comma or says why it cannot.
 * inputmode="decimal" keeps the numeric keyboard on phones and tablets, and the arrow keys step
 * the value by `step` within `min`..`max` as a number input's do.
 */
export function numberInput(attrs: Attrs = {}): HTMLInputElement {
  const { step, min, max, class: cls, ...rest } = attrs;
  const input = h('input', {
    type: 'text',
    inputmode: 'decimal',
    autocomplete: 'off',
    spellcheck: 'false',
    class: cls ? `num ${String(cls)}` : 'num',
    ...rest,
  });
  // Kept as data attributes: a text input has no step, min or max of its own.
  if (step !== undefined && step !== 'any') input.dataset.step = String(step);
  if (min !== undefined) input.dataset.min = String(min);
  if (max !== undefined) input.dataset.max = String(max);
  input.addEventListener('keydown', (e) => {
    if ((e.key !== 'ArrowUp' && e.key !== 'ArrowDown') || e.altKey || e.ctrlKey || e.metaKey) return;
    const v = numberIn(input.value);
    if (!Number.isFinite(v)) return;
    e.preventDefault();
    const by = Number(input.dataset.step ?? 1);
    const lo = Number(input.dataset.min ?? -Infinity);
    const hi = Number(input.dataset.max ?? Infinity);
    // Round to the step's decimals: 0.1 + 0.2 shows 0.3, not 0.30000000000000004.
    const decimals = (String(by).split('.')[1] ?? '').length;
    const next = Math.min(hi, Math.max(lo, v + (e.key === 'ArrowUp' ? by : -by)));
    input.value = String(+next.toFixed(decimals));
    input.dispatchEvent(new Event('input', { bubbles: true }));
    input.dispatchEvent(new Event('change', { bubbles: true }));
  });
  return input;
}

/** A radio group shown as a segmented control, inside a fieldset with a legend. */
export function segmented<T extends string>(
  legend: string,
  name: string,
  options: readonly { value: T; label: string }[],
  value: T,
  onChange: (v: T) => void,
): { element: HTMLFieldSetElement; set: (v: T) => void; inputs: HTMLInputElement[] } {
  const inputs: HTMLInputElement[] = [];
  const seg = h('div', { class: 'seg' });
  for (const o of options) {
    const input = h('input', { type: 'radio', name, value: o.value });
    input.checked = o.value === value;
    input.addEventListener('change', () => {
      if (input.checked) onChange(o.value);
    });
    inputs.push(input);
    seg.append(h('label', {}, input, o.label));
  }
  const element = h('fieldset', {}, h('legend', {}, legend), seg);
  return {
    element,
    inputs,
    set: (v) => {
      for (const i of inputs) i.checked = i.value === v;
    },
  };
}

/**
 * Set an element's text, or a control's disabled flag, only when it differs: panels re-render on
 * every status change (5-60 times a second), and each write, even of the same value, invalidates
 * style and layout that the browser then recomputes in that frame.
 */
export function setText(el: Node, text: string): void {
  if (el.textContent !== text) el.textContent = text;
}

export function setDisabled(el: { disabled: boolean }, disabled: boolean): void {
  if (el.disabled !== disabled) el.disabled = disabled;
}

/** Format a number with fixed decimals, "-0.0" shown as "0.0". */
export function fixed(v: number, digits: number): string {
  const s = v.toFixed(digits);
  return /^-0\.?0*$/.test(s) ? s.slice(1) : s;
}

export const R2D = 180 / Math.PI;
export const D2R = Math.PI / 180;
