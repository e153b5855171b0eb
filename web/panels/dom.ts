/** Small DOM helpers for the panels: elements with text and attributes, never HTML strings. */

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

/** A number input with a step; value shown as text so partial typing is never fought. */
export function numberInput(attrs: Attrs = {}): HTMLInputElement {
  return h('input', { type: 'number', inputmode: 'decimal', step: 'any', ...attrs });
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
