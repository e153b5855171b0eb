/**
 * Via points: a list of pen poses the arm passes through, in order (the last is the goal). Each
 * point can be edited, moved up or down, or removed; "Add target" appends the current target;
 * "Plan via points" plans the path from the current pose and "Run" plays it.
 */
import type { Pose } from '../../src/arm';
import { parseFields, type FieldSpec } from '../../src/app/fields';
import type { App } from '../state/app';
import { D2R, fixed, h, numberInput, R2D } from './dom';

const SPECS: Record<'x' | 'y' | 'phi', FieldSpec> = {
  x: { label: 'x', unit: 'cm', what: 'a position' },
  y: { label: 'y', unit: 'cm', what: 'a position' },
  phi: { label: 'φ', unit: 'deg', what: 'an angle' },
};

export function viasPanel(app: App): HTMLElement {
  const list = h('ol', { class: 'vias', id: 'vias-list', 'aria-label': 'Via points' });
  const empty = h(
    'p',
    { class: 'msg msg-note', id: 'vias-empty' },
    'No via points. Set a target, then “Add target”.',
  );
  const add = h('button', { type: 'button', id: 'vias-add' }, 'Add target');
  const plan = h('button', { type: 'button', id: 'vias-plan' }, 'Plan via points');
  const run = h('button', { type: 'button', class: 'primary', id: 'vias-run' }, 'Run');
  const clear = h('button', { type: 'button', id: 'vias-clear' }, 'Clear');
  const msg = h('p', { class: 'msg msg-bad', id: 'vias-msg', role: 'status', 'aria-live': 'polite' });
  const note = h(
    'p',
    { class: 'msg msg-note' },
    'Uses the trajectory panel’s space and timing. Joint space: straight joint segments with smooth blends; Cartesian: straight pen segments. Blends pass near, not through, the inner points.',
  );
  const root = h('div', {}, list, empty, h('div', { class: 'row' }, add, plan, run, clear), msg, note);

  const set = (vias: readonly Pose[]) => app.setVias(vias);

  add.addEventListener('click', () => {
    const t = app.state.target;
    set([...app.state.vias, { ...t }]);
  });
  clear.addEventListener('click', () => set([]));
  const doPlan = async () => {
    const r = await app.planVias();
    msg.textContent = r.ok ? '' : `Cannot plan: ${r.message}.`;
    return r.ok;
  };
  plan.addEventListener('click', () => void doPlan());
  run.addEventListener('click', () => {
    doPlan()
      .then((ok) => (ok ? app.play() : null))
      .catch((e: unknown) => app.reportError(e));
  });

  function render() {
    const vias = app.state.vias;
    list.replaceChildren(
      ...vias.map((p, i) => {
        const inputs = {
          x: numberInput({ step: '0.1', 'aria-label': `via ${i + 1} x (cm)`, value: fixed(p.x, 2) }),
          y: numberInput({ step: '0.1', 'aria-label': `via ${i + 1} y (cm)`, value: fixed(p.y, 2) }),
          phi: numberInput({ step: '1', 'aria-label': `via ${i + 1} φ (deg)`, value: fixed(p.phi * R2D, 1) }),
        };
        const onChange = () => {
          const r = parseFields({ x: inputs.x.value, y: inputs.y.value, phi: inputs.phi.value }, SPECS);
          for (const k of ['x', 'y', 'phi'] as const)
            inputs[k].setAttribute('aria-invalid', String(!r.ok && Boolean(r.errors[k])));
          if (!r.ok) {
            msg.textContent = `Via point ${i + 1}: ${r.messages.join('; ')}.`;
            return;
          }
          msg.textContent = '';
          const next = [...app.state.vias];
          next[i] = { x: r.values.x, y: r.values.y, phi: r.values.phi * D2R };
          set(next);
        };
        for (const inp of Object.values(inputs)) inp.addEventListener('change', onChange);
        const move = (d: number) => {
          const next = [...app.state.vias];
          const j = i + d;
          if (j < 0 || j >= next.length) return;
          [next[i], next[j]] = [next[j]!, next[i]!];
          set(next);
          // Keep focus on the moved point's button.
          requestAnimationFrame(() =>
            list.children[j]?.querySelector<HTMLButtonElement>(d < 0 ? '.up' : '.down')?.focus(),
          );
        };
        const up = h(
          'button',
          { type: 'button', class: 'up', 'aria-label': `Move via ${i + 1} up`, disabled: i === 0 },
          '↑',
        );
        const down = h(
          'button',
          {
            type: 'button',
            class: 'down',
            'aria-label': `Move via ${i + 1} down`,
            disabled: i === vias.length - 1,
          },
          '↓',
        );
        const del = h('button', { type: 'button', class: 'del', 'aria-label': `Remove via ${i + 1}` }, '✕');
        up.addEventListener('click', () => move(-1));
        down.addEventListener('click', () => move(1));
        del.addEventListener('click', () => set(app.state.vias.filter((_, k) => k !== i)));
        return h(
          'li',
          {},
          h('span', { class: 'num' }, String(i + 1)),
          inputs.x,
          inputs.y,
          inputs.phi,
          up,
          down,
          del,
        );
      }),
    );
    empty.hidden = vias.length > 0;
    plan.disabled = run.disabled = clear.disabled = vias.length === 0;
  }
  render();
  app.store.subscribe((s, prev) => {
    if (s.vias !== prev.vias) render();
  });
  return root;
}
