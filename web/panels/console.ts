/**
 * The serial console: type a protocol line (as in the Arduino IDE's Serial Monitor, without line
 * numbers or checksums: the link adds them), send it, and see the replies. Optionally every line
 * on the wire, both ways, status reports included.
 */
import type { App } from '../state/app';
import { commandBody, getLimits, info, move } from '../../src/protocol';
import { field, h } from './dom';

const MAX_LOG = 300;

export function consolePanel(app: App): HTMLElement {
  const root = h('div', { class: 'console' });
  const log = h('ol', {
    class: 'console-log',
    id: 'console-log',
    'aria-live': 'polite',
    'aria-label': 'Console log',
  });
  const input = h('input', {
    type: 'text',
    id: 'console-input',
    autocomplete: 'off',
    spellcheck: 'false',
    placeholder: `${[info(), getLimits(), move([9000, -9000, 9000])].map(commandBody).join(', ')} …`,
    maxlength: 64,
  });
  const send = h('button', { type: 'button', id: 'console-send' }, 'Send');
  const all = h('input', { type: 'checkbox', id: 'console-all' });
  const hint = h('p', { class: 'msg msg-note', id: 'console-msg' });
  const form = h('form', { class: 'console-form' }, input, send);
  root.append(
    log,
    field('Line', form),
    h(
      'label',
      { class: 'console-all' },
      all,
      ' show all traffic (with line numbers, checksums and status reports)',
    ),
    hint,
  );

  const add = (kind: 'out' | 'in' | 'err' | 'wire', text: string) => {
    const li = h(
      'li',
      { class: `console-${kind}` },
      (kind === 'out' ? '> ' : kind === 'wire' ? '' : '< ') + text,
    );
    log.append(li);
    while (log.childElementCount > MAX_LOG) log.firstElementChild?.remove();
    log.scrollTop = log.scrollHeight;
  };

  const history: string[] = [];
  let hi = 0;
  const submit = async () => {
    const raw = app.connection?.serial ? app.connection.raw : undefined;
    const text = input.value;
    if (!raw) {
      hint.textContent = 'Connect to a board (USB cable) first: the console talks to its firmware.';
      return;
    }
    hint.textContent = '';
    add('out', text.trim());
    history.push(text);
    hi = history.length;
    input.value = '';
    try {
      for (const line of await raw(text)) add(line.startsWith('error') ? 'err' : 'in', line);
    } catch (e) {
      add('err', e instanceof Error ? e.message : String(e));
    }
  };
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    void submit();
  });
  send.addEventListener('click', () => void submit());
  input.addEventListener('keydown', (e) => {
    if (e.key === 'ArrowUp' && hi > 0) input.value = history[--hi]!;
    else if (e.key === 'ArrowDown' && hi < history.length) input.value = history[++hi] ?? '';
  });

  let unhook: (() => void) | null = null;
  let hooked: unknown = null;
  const hook = () => {
    const link = app.connection?.serial ?? null;
    if (link === hooked) return;
    unhook?.();
    unhook = null;
    hooked = link;
    if (link)
      unhook = link.onTraffic((dir, text) => {
        if (all.checked) add('wire', `${dir === 'out' ? '>>' : '<<'} ${text}`);
      });
    const on = !!link;
    input.disabled = !on;
    send.disabled = !on;
    hint.textContent = on ? '' : 'Connect to a board (USB cable) to use the console.';
  };
  hook();
  app.store.subscribe((s, prev) => {
    if (s.connectionId !== prev.connectionId || s.link.state !== prev.link.state) hook();
  });
  return root;
}
