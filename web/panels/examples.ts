/**
 * Paper examples panel: one click reproduces each of the paper's figures.
 *
 * - Figs 6-9 (profiles): drawn here, position / velocity / acceleration against time in the
 *   paper's abstract units (not degrees), with the numbers a student reads off each curve.
 * - Figs 10, 11, 13 (poses): the arm is driven to the figure's joint angles.
 * - Figs 14-15 (moves): the arm goes home, then plays the planned move to the goal; the page's
 *   plots show it.
 * A figure drawn with another arm (Figs 11, 13-15) switches the page's arm, which is saved in this
 * browser like any arm chosen in Settings: the figure's view says so, with what changed and a
 * button back to the arm that was in use. What a figure shows is scrolled into view.
 * The data is src/examples; text is set with textContent only.
 */
import uPlot from 'uplot';
import { toDeg, type ArmModel, type JointVector } from '../../src/arm';
import {
  EXAMPLES,
  exampleSettings,
  profileCurves,
  type Example,
  type MoveExample,
  type PoseExample,
  type ProfileCurve,
  type ProfileExample,
} from '../../src/examples';
import { forward, solve } from '../../src/kinematics';
import type { App } from '../state/app';
import { fixed, h } from './dom';
import { applySettings } from '../../src/settings';

const CURVE_COLORS = ['#2563eb', '#dc2626', '#059669'];

const jointsText = (q: readonly number[]) => q.map((v, j) => `θ${j + 1} = ${fixed(toDeg(v), 1)}°`).join(', ');
const penText = (x: number, y: number, phi: number) =>
  `x = ${fixed(x, 2)} cm, y = ${fixed(y, 2)} cm, φ = ${fixed(toDeg(phi), 1)}°`;

/** A small number for the abstract-unit read-outs: 4 significant digits. */
const sig = (v: number) => (Math.abs(v) < 1e-12 ? '0' : String(+v.toPrecision(4)));

const BLEND_FILLS = ['rgba(37, 99, 235, 0.10)', 'rgba(220, 38, 38, 0.10)', 'rgba(5, 150, 105, 0.10)'];

/** Shades each LSPB curve's accel and decel blends in its own colour, as the page's plots do. */
function shadeBlends(u: uPlot, curves: readonly ProfileCurve[]): void {
  const ctx = u.ctx;
  const { top, height } = u.bbox;
  curves.forEach((c, i) => {
    for (const ph of c.traj.phases ?? []) {
      if (ph.name !== 'accel' && ph.name !== 'decel') continue;
      const x0 = u.valToPos(ph.t0, 'x', true);
      const x1 = u.valToPos(ph.t1, 'x', true);
      ctx.fillStyle = BLEND_FILLS[i % BLEND_FILLS.length]!;
      ctx.fillRect(x0, top, x1 - x0, height);
    }
  });
}

function profileView(ex: ProfileExample, width: number): HTMLElement {
  const curves = profileCurves(ex);
  const box = h('div', { class: 'example-profile', id: 'example-profile' });
  const kinds = [
    { key: 'q', title: 'Position' },
    { key: 'qd', title: 'Velocity (per s)' },
    { key: 'qdd', title: 'Acceleration (per s²)' },
  ] as const;
  for (const k of kinds) {
    const fig = h('figure', {
      class: 'example-plot',
      'data-kind': k.key,
      'aria-label': `${k.title} against time for ${ex.figure}`,
    });
    box.append(fig);
    const data: uPlot.AlignedData = [curves[0]!.traj.t, ...curves.map((c) => c.traj[k.key])];
    new uPlot(
      {
        width,
        height: 120,
        title: k.title,
        legend: { show: true, live: false },
        cursor: { show: false },
        scales: { x: { time: false } },
        axes: [
          { label: 't (s)', labelSize: 14, size: 30, font: '11px system-ui', labelFont: '11px system-ui' },
          { size: 52, font: '11px system-ui' },
        ],
        series: [
          { label: 't (s)' },
          ...curves.map((c, i) => ({ label: c.label, stroke: CURVE_COLORS[i], width: 2 })),
        ],
        hooks: { drawClear: [(u: uPlot) => shadeBlends(u, curves)] },
      },
      data,
      fig,
    );
  }
  const table = h(
    'table',
    { class: 'example-facts', id: 'example-facts' },
    h(
      'thead',
      {},
      h(
        'tr',
        {},
        h('th', { scope: 'col' }, 'curve'),
        ...curves.map((c) => h('th', { scope: 'col' }, c.label)),
      ),
    ),
  );
  const rows: [string, (i: number) => string][] = [
    ['start velocity', (i) => sig(curves[i]!.facts.startVelocity)],
    [
      'peak velocity',
      (i) => `${sig(curves[i]!.facts.peakVelocity)} at t = ${sig(curves[i]!.facts.peakVelocityAt)} s`,
    ],
    ['peak acceleration', (i) => sig(curves[i]!.facts.peakAcceleration)],
    ['highest position', (i) => sig(curves[i]!.facts.maxPosition)],
    ['end position', (i) => sig(curves[i]!.facts.endPosition)],
  ];
  if (ex.profile === 'lspb') {
    rows.push(['cruise velocity V', (i) => sig(curves[i]!.facts.cruiseVelocity ?? NaN)]);
    rows.push(['blend time tb', (i) => `${sig(curves[i]!.facts.blendTime ?? NaN)} s`]);
  }
  const body = h('tbody');
  for (const [label, cell] of rows)
    body.append(h('tr', {}, h('th', { scope: 'row' }, label), ...curves.map((_, i) => h('td', {}, cell(i)))));
  table.append(body);
  box.append(
    table,
    h(
      'p',
      { class: 'msg msg-note' },
      'Abstract units, as the paper: positions from q0 = 0 to qf = 1.' +
        (ex.profile === 'lspb' ? ' Shaded: each curve’s blends (accelerating, decelerating).' : ''),
    ),
  );
  return box;
}

/** Drive the arm to joint angles q with a planned joint move and wait until it is there. */
async function driveTo(app: App, q: JointVector): Promise<void> {
  const s = app.state;
  if (q.every((v, j) => Math.abs(v - s.q[j]!) < 1e-4)) return;
  const r = await app.planJoints(q, { ...s.settings, profile: 'quintic', duration: 'auto' });
  if (!r.ok) throw new Error(r.message);
  const run = await app.play({ kind: 'example', label: 'Driving to the example’s start' });
  if (!run.ok) throw new Error(run.message);
}

/**
 * Switch to the example's arm. When the joints are outside the new arm's limits (Fig 11's
 * theta2 = 60 deg, then a reversed-servo arm), first drive home with the arm they are valid for.
 */
async function switchArm(app: App, arm: ArmModel): Promise<void> {
  if (app.state.arm === arm) return;
  const outside = app.state.q.some((v, j) => v < arm.limits[j]![0] - 1e-9 || v > arm.limits[j]![1] + 1e-9);
  if (outside) await driveTo(app, arm.home);
  app.setArm(arm);
}

/** "a3 = 10 cm (was 1), θ2 in [-165, 0]° (was [-120, 0]°)": what differs between two arms. */
export function armDifference(from: ArmModel, to: ArmModel): string {
  const parts: string[] = [];
  const cm = (v: number) => String(+v.toFixed(2));
  const range = (r: readonly [number, number]) => `[${fixed(toDeg(r[0]), 0)}, ${fixed(toDeg(r[1]), 0)}]°`;
  to.links.forEach((a, i) => {
    if (a !== from.links[i]) parts.push(`a${i + 1} = ${cm(a)} cm (was ${cm(from.links[i]!)})`);
  });
  to.limits.forEach((r, j) => {
    const o = from.limits[j]!;
    if (r[0] !== o[0] || r[1] !== o[1]) parts.push(`θ${j + 1} in ${range(r)} (was ${range(o)})`);
  });
  return parts.length ? parts.join(', ') : 'the same links and limits';
}

/** The panel's body, built when the panel is first opened (web/main.ts mounts it lazily). */
export function examplesPanel(app: App): HTMLElement {
  const root = h('div', { class: 'examples' });
  root.append(
    h('p', { class: 'msg msg-note' }, 'One click reproduces a figure of the paper, to compare with it.'),
  );
  const list = h('div', { class: 'example-list', role: 'group', 'aria-label': 'Paper figures' });
  const view = h('section', { class: 'example-view', id: 'example-view', 'aria-live': 'polite' });
  root.append(list, view);
  const buttons: HTMLButtonElement[] = [];
  let busy = false;
  /** The read-out of where the arm is now, kept live after a pose or move example. */
  let live: HTMLElement | null = null;
  const showNow = () => {
    if (!live || !live.isConnected) return;
    const q = app.state.q;
    const p = forward(app.state.arm, q);
    live.textContent = `Now: ${jointsText(q)}; pen ${penText(p.x, p.y, p.phi)}`;
  };
  app.store.subscribe((s, prev) => {
    if (s.q !== prev.q) showNow();
  });

  for (const ex of EXAMPLES) {
    const b = h(
      'button',
      { type: 'button', class: 'example-button', 'data-example': ex.id, id: `example-${ex.id}` },
      h('span', { class: 'example-fig' }, ex.figure.replace('Figure', 'Fig.')),
      h('span', {}, ex.title),
    );
    b.addEventListener('click', () => {
      void load(ex);
    });
    buttons.push(b);
    list.append(b);
  }

  function header(ex: Example): HTMLElement[] {
    return [
      h('h3', {}, `${ex.figure}: ${ex.title}`),
      h('p', { class: 'example-caption' }, `Paper: “${ex.caption}”`),
      h('p', { class: 'msg msg-note' }, ex.note),
    ];
  }

  async function load(ex: Example): Promise<void> {
    if (busy) return;
    for (const b of buttons) b.setAttribute('aria-pressed', String(b.dataset.example === ex.id));
    view.dataset.example = ex.id;
    view.dataset.state = 'loading';
    live = null;
    if (ex.kind === 'profile') {
      view.replaceChildren(...header(ex));
      view.append(profileView(ex, Math.max(240, Math.min(320, view.clientWidth || 300))));
      view.dataset.state = 'done';
      // The plots are drawn under the list of figures: bring them into sight.
      view.scrollIntoView({ block: 'start' });
      return;
    }
    busy = true;
    for (const b of buttons) b.disabled = true;
    const status = h('p', { class: 'readout', id: 'example-status', role: 'status' }, 'Moving…');
    const expected = h('p', { class: 'readout', id: 'example-expected' });
    const got = h('p', { class: 'readout', id: 'example-readout' });
    const before = app.state.arm;
    view.replaceChildren(
      ...header(ex),
      h('p', { class: 'msg' }, `Arm: ${ex.arm.name}`),
      ...[armNotice(before, ex.arm)].filter((n) => n !== null),
      expected,
      status,
      got,
    );
    view.scrollIntoView({ block: 'nearest' });
    try {
      if (ex.kind === 'pose') await loadPose(ex, expected);
      else await loadMove(ex, expected, status);
      status.textContent = 'Done: the arm is there.';
      live = got;
      showNow();
      view.dataset.state = 'done';
    } catch (e) {
      status.textContent = `Could not load: ${e instanceof Error ? e.message : String(e)}`;
      status.className = 'msg msg-bad';
      view.dataset.state = 'error';
    } finally {
      busy = false;
      for (const b of buttons) b.disabled = false;
    }
  }

  /**
   * Where a figure needs another arm: what changes, that it is saved like any arm, and a button
   * back to the arm in use before (it drives home first when the joints are outside its limits).
   */
  function armNotice(before: ArmModel, arm: ArmModel): HTMLElement | null {
    if (before === arm) return null;
    const back = h('button', { type: 'button', id: 'example-arm-back' }, `Back to “${before.name}”`);
    const note = h(
      'p',
      { class: 'msg msg-warn', id: 'example-arm-note', role: 'status' },
      `This figure uses the arm “${arm.name}”: ${armDifference(before, arm)}. The page now uses it ` +
        'and keeps it in this browser (Settings) until you choose another. ',
      back,
    );
    back.addEventListener('click', () => {
      if (busy) return;
      busy = true;
      back.disabled = true;
      switchArm(app, before)
        .then(() => {
          note.textContent = `Back to “${before.name}”.`;
        })
        .catch((e: unknown) => app.reportError(e))
        .finally(() => {
          busy = false;
        });
    });
    return note;
  }

  async function loadPose(ex: PoseExample, expected: HTMLElement): Promise<void> {
    const p = forward(ex.arm, ex.q);
    expected.textContent = `Figure: ${jointsText(ex.q)}; pen ${penText(p.x, p.y, p.phi)}`;
    await switchArm(app, ex.arm);
    await driveTo(app, ex.q);
    app.setTarget(p, { preview: false });
  }

  async function loadMove(ex: MoveExample, expected: HTMLElement, status: HTMLElement): Promise<void> {
    const ik = solve(ex.arm, ex.move.target, {
      current: ex.move.start ?? ex.arm.home,
      prefer: ex.move.elbow,
    });
    const t = ex.move.target;
    expected.textContent = `Goal: pen ${penText(t.x, t.y, t.phi)}${ik.ok ? `; IK (elbow ${ik.solution.elbow}): ${jointsText(ik.q)}` : ''}`;
    await switchArm(app, ex.arm);
    if (ex.move.start) {
      status.textContent = 'Going home first…';
      await driveTo(app, ex.move.start);
    }
    await applySettings(app, exampleSettings(ex), false);
    status.textContent = `Moving to the goal (${ex.move.duration === 'auto' ? 'fastest' : `${ex.move.duration} s`} ${ex.move.profile})…`;
    const r = await app.go({ kind: 'example', label: `${ex.figure}: ${ex.title}` });
    if (!r.ok) throw new Error(r.message);
  }

  return root;
}
