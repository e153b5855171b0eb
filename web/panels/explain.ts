/**
 * "How it was computed" panel: the inverse kinematics of the paper's eqs (13)-(23) for the target
 * with the numbers filled in (wrist point, cos theta2, both branches, the chosen one and why), and
 * the DH table and matrices of eqs (2)-(8) for the current joint angles. The working is computed in
 * src/explain; this file only lays it out (textContent only). It redraws only while open, at most
 * a few times a second while the arm moves.
 */
import { toDeg } from '../../src/arm';
import {
  degText,
  explainForward,
  explainInverse,
  num,
  type BranchExplanation,
  type NamedMatrix,
  type Step,
} from '../../src/explain';
import type { App } from '../state/app';
import { h } from './dom';

const REDRAW_MS = 250;

function stepItem(s: Step): HTMLLIElement {
  return h(
    'li',
    { class: 'step' },
    h('span', { class: 'step-eq' }, s.eq ? `(${s.eq})` : ''),
    h(
      'div',
      { class: 'step-body' },
      h('div', { class: 'step-label' }, s.label),
      h('div', { class: 'step-formula' }, s.formula),
      s.kind === 'check'
        ? h('div', { class: 'step-numbers' }, `${s.substituted}: `, h('strong', {}, s.result))
        : h('div', { class: 'step-numbers' }, `= ${s.substituted} = `, h('strong', {}, s.result)),
      s.note ? h('div', { class: 'step-note' }, s.note) : null,
    ),
  );
}

function branchView(b: BranchExplanation): HTMLElement {
  const title = `Elbow ${b.elbow}${b.singular ? ' (singular)' : ''}${b.chosen ? ': chosen' : ''}${
    b.withinLimits ? '' : ': outside the limits'
  }`;
  return h(
    'section',
    {
      class: `branch${b.chosen ? ' branch-chosen' : ''}${b.withinLimits ? '' : ' branch-out'}`,
      'data-elbow': b.elbow,
      'aria-label': title,
    },
    h('h4', {}, title),
    h('ol', { class: 'steps' }, ...b.steps.map(stepItem)),
    h('p', { class: 'readout' }, `θ = (${b.q.map((v) => degText(v)).join(', ')})`),
  );
}

function matrixView(m: NamedMatrix): HTMLElement {
  const table = h('table', { class: 'matrix', 'aria-label': `${m.name}, eq ${m.eq}` });
  for (const row of m.rows) table.append(h('tr', {}, ...row.map((v) => h('td', {}, num(v, 4)))));
  return h(
    'figure',
    { class: 'matrix-box', 'data-eq': m.eq },
    h('figcaption', {}, h('strong', {}, m.name), ` (${m.eq}) ${m.label}`),
    table,
  );
}

function explainPanel(app: App): { body: HTMLElement; redraw: () => void } {
  const body = h('div', { class: 'explain' });
  const ik = h('section', { class: 'explain-ik', id: 'explain-ik', 'aria-label': 'Inverse kinematics' });
  const fk = h('section', { class: 'explain-fk', id: 'explain-fk', 'aria-label': 'Forward kinematics' });
  body.append(
    h('p', { class: 'msg msg-note' }, 'The paper’s equations with this pose’s numbers, to check by hand.'),
    ik,
    fk,
  );

  function drawIk(): void {
    const s = app.state;
    const t = s.target;
    try {
      const e = explainInverse(s.arm, t, { current: s.q, prefer: s.elbow });
      ik.replaceChildren(
        h(
          'h3',
          {},
          `Inverse kinematics of the target (${num(t.x, 2)} cm, ${num(t.y, 2)} cm, ${degText(t.phi, 1)})`,
        ),
        h(
          'p',
          { class: 'msg msg-note' },
          `a1 = ${s.arm.links[0]} cm, a2 = ${s.arm.links[1]} cm, a3 = ${s.arm.links[2]} cm`,
        ),
        h('ol', { class: 'steps' }, ...e.common.map(stepItem)),
        ...e.branches.map(branchView),
        h('p', { class: `readout ${e.chosen ? '' : 'msg-bad'}`, id: 'explain-why' }, e.why),
      );
    } catch (err) {
      ik.replaceChildren(h('p', { class: 'msg msg-bad' }, err instanceof Error ? err.message : String(err)));
    }
  }

  function drawFk(): void {
    const s = app.state;
    try {
      const f = explainForward(s.arm, s.q);
      const dh = h(
        'table',
        { class: 'dh', id: 'explain-dh' },
        h('caption', {}, 'DH parameters (Table 1) with the current θ'),
        h('tr', {}, ...['link', 'α', 'a (cm)', 'd (cm)', 'θ'].map((c) => h('th', { scope: 'col' }, c))),
        ...f.dh.map((r) =>
          h(
            'tr',
            {},
            h('td', {}, String(r.link)),
            h('td', {}, `${num(toDeg(r.alpha), 0)}°`),
            h('td', {}, num(r.a, 2)),
            h('td', {}, num(r.d, 2)),
            h('td', {}, degText(r.theta)),
          ),
        ),
      );
      fk.replaceChildren(
        h('h3', {}, `Forward kinematics of the current joints (${f.q.map((v) => degText(v, 1)).join(', ')})`),
        dh,
        ...f.chain.map(matrixView),
        h(
          'p',
          { class: 'readout', id: 'explain-fk-pose' },
          `From ⁰T_tool (eqs 10-12): x = ${num(f.pose.x, 2)} cm, y = ${num(f.pose.y, 2)} cm, φ = ${degText(f.pose.phi, 1)}`,
        ),
        h(
          'details',
          { class: 'explain-links' },
          h('summary', {}, 'The standard DH link transforms A1, A2, A3 (eq 2) give the same ⁰T_tool'),
          ...f.links.map(matrixView),
        ),
      );
    } catch (err) {
      fk.replaceChildren(h('p', { class: 'msg msg-bad' }, err instanceof Error ? err.message : String(err)));
    }
  }

  let timer: ReturnType<typeof setTimeout> | null = null;
  let lastDraw = 0;
  const isOpen = () => (body.closest('details') as HTMLDetailsElement | null)?.open ?? true;
  function redraw(): void {
    if (!isOpen()) return;
    if (timer) clearTimeout(timer);
    timer = null;
    lastDraw = performance.now();
    drawIk();
    drawFk();
    // Its cost, for the page's frame budget (read with performance.getEntriesByName).
    performance.measure('arm3r:explain-redraw', { start: lastDraw });
  }
  /** Redraw now if it has been a while, else once at the end of the interval. */
  function soon(): void {
    if (!isOpen() || timer) return;
    const wait = REDRAW_MS - (performance.now() - lastDraw);
    if (wait <= 0) redraw();
    else timer = setTimeout(redraw, wait);
  }
  app.store.subscribe((s, prev) => {
    // Dragging the target or a move changes these every frame: redraw a few times a second.
    if (s.arm !== prev.arm || s.target !== prev.target || s.elbow !== prev.elbow || s.q !== prev.q) soon();
  });
  return { body, redraw };
}

/** The panel's body, built when the panel is first opened (web/main.ts mounts it lazily). */
export function explainBody(app: App, details: HTMLDetailsElement): HTMLElement {
  const { body, redraw } = explainPanel(app);
  details.addEventListener('toggle', () => {
    if (details.open) redraw();
  });
  queueMicrotask(redraw);
  return body;
}
