/**
 * Writing panel: a form. Type text (or import a simple SVG), see it previewed in the writing area
 * (strokes solid, pen-up moves dashed, strokes out of reach in red), the estimated writing time,
 * and Write. The job is built in the planning worker (web/state/planner.ts, src/writing/job.ts)
 * and run by the App like every other job (app.run): progress, time left, Pause / Resume and
 * Abort act on it there. The ink is the App's (state.ink), drawn by web/views/ink.ts over the
 * top view and in this panel's preview. Export SVG saves the job's strokes. Nothing is planned
 * (and the planner's code is not loaded) until the panel is first used.
 */
import { parseField, parseFields, type FieldSpec } from '../../src/app/fields';
import { fractionDone, isActive, type JobStatus } from '../../src/app/job';
import type { JointVector } from '../../src/arm';
import { DEFAULT_AREA, DEFAULT_STYLE } from '../../src/writing/defaults';
import type { FontId } from '../../src/writing/font';
import type { WritingBuild, WritingRequest } from '../../src/writing/job';
import { writingJob } from '../../src/writing/job-spec';
import { WRITING_MAX_TEXT_CHARS, textTooLong } from '../../src/writing/limits';
import { reachSentence } from '../../src/writing/messages';
import type { PlannerRequest } from '../../src/writing/planner-service';
import type { App } from '../state/app';
import { WritingPlanner } from '../state/planner';
import { InkPreview, type InkOverlay, type WritingDraft } from '../views/ink';
import { D2R, field, fixed, h, numberInput, R2D } from './dom';

const SPECS: Record<'height' | 'x' | 'y' | 'angle', FieldSpec> = {
  height: { label: 'letter height', unit: 'cm', what: 'a height', min: 0.1, max: 20 },
  x: { label: 'x', unit: 'cm', what: 'a position' },
  y: { label: 'y', unit: 'cm', what: 'a position' },
  angle: { label: 'angle', unit: 'deg', what: 'an angle' },
};

/** Typing waits this long before planning again (ms). */
const REPLAN_DELAY_MS = 150;
/** A plan made from a pose this far (rad) from where the arm is now is made again before writing. */
const START_TOLERANCE_RAD = 1e-4;

/** The form's elements. */
function writingForm() {
  const text = h('textarea', {
    id: 'writing-text',
    rows: 2,
    spellcheck: false,
    // The library's cap (src/writing/limits.ts): the box takes no more, and a paste that would
    // go past it is refused with a message (see the beforeinput listener).
    maxlength: WRITING_MAX_TEXT_CHARS,
    'aria-label': 'Text to write',
  });
  css(text, { width: '100%', font: 'inherit', textTransform: 'uppercase' });
  text.value = '0123456789';
  // Our font (capitals, digits; lower case is written as capitals) or Hershey Simplex (all ASCII).
  const font = h(
    'select',
    { id: 'writing-font' },
    h('option', { value: 'arm3r' }, 'Arm3R (capitals, digits)'),
    h('option', { value: 'hershey' }, 'Hershey Simplex (all ASCII)'),
  );
  const inputs = {
    height: numberInput({ id: 'writing-height', step: '0.1', value: String(DEFAULT_STYLE.charHeight) }),
    x: numberInput({ id: 'writing-x', step: '0.5', value: String(DEFAULT_AREA.x) }),
    y: numberInput({ id: 'writing-y', step: '0.5', value: String(DEFAULT_AREA.y) }),
    angle: numberInput({ id: 'writing-angle', step: '5', value: '0' }),
  };
  // The pen's orientation while writing: empty = the phi that keeps the joints farthest from their limits.
  const phi = numberInput({ id: 'writing-phi', step: '5', value: '', placeholder: 'auto' });
  const corners = h(
    'select',
    { id: 'writing-corners' },
    h('option', { value: 'blend' }, 'blended (≤ 0.1 mm)'),
    h('option', { value: 'stop' }, 'stopped at'),
  );
  const preview = h('canvas', {
    id: 'writing-preview',
    width: 320,
    height: 120,
    role: 'img',
    'aria-label': 'Writing preview: strokes solid, pen-up moves dashed, ink dark (measured: thin orange)',
  });
  css(preview, {
    width: '100%',
    height: 'auto',
    border: '1px solid #cbd5e1',
    borderRadius: '4px',
    background: '#fff',
  });
  const info = h('p', { class: 'msg msg-note', id: 'writing-info', role: 'status', 'aria-live': 'polite' });
  const msg = h('p', { class: 'msg msg-bad', id: 'writing-msg', role: 'alert' });
  const write = h('button', { type: 'button', class: 'primary', id: 'writing-write' }, 'Write');
  const pause = h('button', { type: 'button', id: 'writing-pause', disabled: true }, 'Pause');
  const abort = h('button', { type: 'button', id: 'writing-abort', disabled: true }, 'Abort');
  const stopPlanning = h(
    'button',
    { type: 'button', id: 'writing-stop-planning', hidden: true },
    'Stop planning',
  );
  const progress = h('progress', { id: 'writing-progress', max: 1, value: 0 });
  css(progress, { width: '100%' });
  const left = h('span', { class: 'msg msg-note', id: 'writing-left' });
  const exportBtn = h('button', { type: 'button', id: 'writing-export' }, 'Export SVG');
  const importInput = h('input', { type: 'file', accept: '.svg,image/svg+xml', id: 'writing-import' });
  css(importInput, { maxWidth: '100%' });
  const useText = h('button', { type: 'button', id: 'writing-use-text', hidden: true }, 'Back to text');
  const body = h(
    'div',
    {},
    field(
      `Text (capitals, digits, . , - + : / ? ! ( ) ' " = and accented letters; any ASCII in Hershey; at most ${WRITING_MAX_TEXT_CHARS} characters)`,
      text,
    ),
    field('Font', font),
    h(
      'div',
      { class: 'row' },
      field('Letter height (cm)', inputs.height),
      field('Angle (deg)', inputs.angle),
    ),
    h('div', { class: 'row' }, field('Area centre x (cm)', inputs.x), field('y (cm)', inputs.y)),
    h('div', { class: 'row' }, field('Pen angle φ (deg; empty: auto)', phi), field('Corners', corners)),
    preview,
    info,
    msg,
    h('div', { class: 'row' }, write, pause, abort, stopPlanning),
    progress,
    left,
    h('div', { class: 'row' }, exportBtn, useText),
    field('Import SVG (lines, polylines, paths; fitted into the area)', importInput),
  );
  return {
    body,
    text,
    font,
    inputs,
    phi,
    corners,
    preview,
    info,
    msg,
    write,
    pause,
    abort,
    stopPlanning,
    progress,
    left,
    exportBtn,
    importInput,
    useText,
  };
}

type Form = ReturnType<typeof writingForm>;

const fontId = (f: Form): FontId => (f.font.value === 'hershey' ? 'hershey' : 'arm3r');

/** The area fields, parsed (marking the bad ones), or the message saying what is wrong. */
function readArea(f: Form): WritingRequest['area'] | string {
  const i = f.inputs;
  const r = parseFields({ height: i.height.value, x: i.x.value, y: i.y.value, angle: i.angle.value }, SPECS);
  for (const k of Object.keys(i) as (keyof typeof i)[])
    i[k].setAttribute('aria-invalid', String(!r.ok && Boolean(r.errors[k])));
  if (!r.ok) return `${r.messages.join('; ')}.`;
  return { x: r.values.x, y: r.values.y, angle: r.values.angle * D2R, letterHeight: r.values.height };
}

/** The pen angle: 'auto' when the field is empty, else radians; or why the text is not an angle. */
function readPhi(input: HTMLInputElement): number | 'auto' | { message: string } {
  const bad = (message: string) => {
    input.setAttribute('aria-invalid', 'true');
    return { message: `${message}.` };
  };
  input.setAttribute('aria-invalid', 'false');
  if (input.validity.badInput)
    return bad('pen angle φ must be an angle in deg from -180 to 180, or empty for auto');
  if (input.value.trim() === '') return 'auto';
  const r = parseField(input.value, {
    label: 'pen angle φ',
    unit: 'deg',
    what: 'an angle',
    min: -180,
    max: 180,
  });
  return r.ok ? r.value * D2R : bad(r.message);
}

/** The line under the progress bar for a writing job (wallS: since it started). */
function jobLine(job: JobStatus, wallS: number): string {
  const pct = fixed(fractionDone(job) * 100, 0);
  const periodS = job.periodS ?? 0;
  const plannedS = (job.total - 1) * periodS;
  switch (job.phase) {
    case 'running':
    case 'held':
    case 'aborting':
      return `${job.done} of ${job.total} setpoints, ${fixed((job.total - job.done) * periodS, 1)} s left`;
    case 'done':
      return `Written in ${fixed(wallS, 1)} s (planned ${fixed(plannedS, 1)} s).`;
    case 'aborted':
      return `Aborted at ${pct} %: the arm holds there with the pen lifted.`;
    case 'stopped':
      return `Stopped at ${pct} % by the E-STOP.`;
    case 'failed':
      return `Stopped at ${pct} %.`;
  }
}

/**
 * What the panel has planned, read-only: the e2e build's writing hook reads it
 * (web/test-hooks/writing.ts, `window.__arm3rWriting`); nothing in the page needs it.
 */
export interface WritingPanelView {
  /** The last writing planned (its strokes and plan), or null. */
  readonly build: () => WritingBuild | null;
  /** Whether the planner is planning now. */
  readonly planning: () => boolean;
}

/** Builds the panel and mounts it (order 40); `overlay` draws the draft and ink over the top view. */
export function writingPanel(app: App, overlay: InkOverlay | null): WritingPanelView {
  const f = writingForm();
  app.mountPanel({ id: 'writing', title: 'Writing', body: f.body, order: 40 });
  const planner = new WritingPlanner();
  const preview = new InkPreview(f.preview);

  /** The SVG file drawn instead of the text (the planning worker reads it), or null. */
  let svg: File | null = null;
  /** The last build and the pose it was planned from. */
  let build: WritingBuild | null = null;
  let builtFrom: JointVector | null = null;
  let formMessage: string | null = null;
  /** Whether the panel has been used (the planner is loaded then, see the end). */
  let started = false;
  /** The writing job shown (this panel's or a script's) and when the panel first saw it. */
  let shown: { id: number; t0: number } | null = null;

  const startQ = (): JointVector => app.state.link.commanded ?? app.state.q;

  function request(): PlannerRequest | string {
    // (A script can set the box's value past its maxlength: refused here, before the planner.)
    const tooLong = svg === null ? textTooLong(f.text.value) : null;
    if (tooLong) return `${tooLong}: shorten it.`;
    const area = readArea(f);
    if (typeof area === 'string') return area;
    const phi = readPhi(f.phi);
    if (typeof phi === 'object') return phi.message;
    const source: PlannerRequest['source'] =
      svg !== null ? { kind: 'svg-file', file: svg } : { kind: 'text', text: f.text.value, font: fontId(f) };
    return { source, area, phi, corners: f.corners.value === 'stop' ? 'stop' : 'blend', start: startQ() };
  }

  /** Plans again (in the worker); resolves with the build, or null when superseded or refused. */
  async function replan(): Promise<WritingBuild | null> {
    started = true;
    const req = request();
    if (typeof req === 'string') {
      planner.cancel();
      build = null;
      formMessage = req;
      show();
      return null;
    }
    formMessage = null;
    f.stopPlanning.hidden = false;
    f.write.disabled = true;
    f.info.textContent = 'Planning…';
    const b = await planner.plan(app.state.arm, req, (p) => {
      f.info.textContent = `Planning: ${p.done} of ${p.total} strokes…`;
    });
    if (!b) return null; // a newer request (or Stop planning) took over
    f.stopPlanning.hidden = true;
    build = b;
    builtFrom = req.start;
    show();
    return b;
  }

  /** The draft shown for the current build (one object per build: the views repaint on a new one). */
  let shownDraft: { of: WritingBuild | null; draft: WritingDraft | null } = { of: null, draft: null };
  function draft(): WritingDraft | null {
    if (shownDraft.of !== build) shownDraft = { of: build, draft: makeDraft() };
    return shownDraft.draft;
  }
  function makeDraft(): WritingDraft | null {
    if (!build) return null;
    return {
      strokes: build.strokes,
      area: build.area,
      bad: new Set(build.ok ? [] : (build.reach?.badStrokes ?? [])),
    };
  }

  /** What to do about text out of reach, naming this panel's fields. */
  function reachRemedy(): string {
    const phiFixed = f.phi.value.trim() !== '';
    return (
      'move it with Area centre x and y, or make it smaller with Letter height' +
      (phiFixed ? ', or empty Pen angle φ to let the arm choose it' : '')
    );
  }

  function show(): void {
    const refused = build && !build.ok ? build : null;
    const why =
      formMessage ??
      (refused?.reach && !refused.reach.ok
        ? `${reachSentence(refused.reach, reachRemedy())}.`
        : (refused?.message ?? null));
    f.msg.textContent = pasteNote ?? (why ? `Cannot write this: ${why}` : '');
    const p = build?.ok ? build.plan : null;
    f.info.textContent = p
      ? `Estimated writing time ${fixed(p.durationS, 1)} s (${fixed(p.drawS, 1)} s drawing), ` +
        `${p.strokes.length} strokes, ${fixed(p.inkCm, 1)} cm of ink, pen at φ = ${fixed(p.phi * R2D, 1)}°.`
      : '';
    f.exportBtn.disabled = !build || build.strokes.length === 0;
    renderJob();
    redraw();
  }

  function redraw(): void {
    const d = draft();
    preview.paint(d, app.state.ink);
    overlay?.setDraft(d);
  }

  function renderJob(): void {
    const job = app.state.job;
    const writing = job?.kind === 'writing' ? job : null;
    if (writing && shown?.id !== writing.id) shown = { id: writing.id, t0: performance.now() };
    const running = writing !== null && isActive(writing.phase);
    f.write.disabled = !build?.ok || running || planner.busy;
    f.pause.disabled = !running || writing.phase === 'aborting';
    f.abort.disabled = !running || writing.phase === 'aborting';
    f.pause.textContent = writing?.phase === 'held' ? 'Resume' : 'Pause';
    if (writing && shown) {
      f.progress.value = fractionDone(writing);
      f.left.textContent = jobLine(writing, (performance.now() - shown.t0) / 1000);
    }
  }

  /** Why the last paste or typing into the text box was refused, until the next change. */
  let pasteNote: string | null = null;
  let timer: ReturnType<typeof setTimeout> | null = null;
  const soon = () => {
    if (timer) clearTimeout(timer);
    timer = setTimeout(() => {
      timer = null;
      void replan();
    }, REPLAN_DELAY_MS);
  };
  const backToText = () => {
    svg = null;
    f.useText.hidden = true;
  };
  // The box's maxlength stops typing at the cap, but a paste would be cut short without a word:
  // refuse an insertion that would take the text past the cap, and say so.
  f.text.addEventListener('beforeinput', (ev) => {
    if (!ev.inputType.startsWith('insert')) return;
    const added = ev.data ?? ev.dataTransfer?.getData('text/plain') ?? '';
    const kept = f.text.value.length - Math.abs(f.text.selectionEnd - f.text.selectionStart);
    if (kept + added.length <= WRITING_MAX_TEXT_CHARS) return;
    ev.preventDefault();
    pasteNote =
      `Not added: the text would be ${kept + added.length} characters long; ` +
      `at most ${WRITING_MAX_TEXT_CHARS} can be written.`;
    show();
  });
  f.text.addEventListener('input', () => {
    pasteNote = null;
    backToText();
    soon();
  });
  for (const i of Object.values(f.inputs)) i.addEventListener('input', soon);
  f.phi.addEventListener('input', soon);
  f.corners.addEventListener('change', () => void replan());
  /** Shows the App's font (saved with the settings: a reload or Import JSON brings it back). */
  const showFont = (font: FontId) => {
    f.font.value = font;
    f.text.style.textTransform = font === 'arm3r' ? 'uppercase' : 'none';
  };
  showFont(app.state.writingFont);
  f.font.addEventListener('change', () => app.setWritingFont(fontId(f)));
  f.useText.addEventListener('click', () => {
    backToText();
    void replan();
  });
  f.stopPlanning.addEventListener('click', () => {
    planner.cancel();
    f.stopPlanning.hidden = true;
    build = null;
    formMessage = 'planning was stopped; change the text or a field to plan again.';
    show();
  });

  f.importInput.addEventListener('change', () => {
    const file = f.importInput.files?.[0];
    f.importInput.value = '';
    if (!file) return;
    svg = file;
    f.useText.hidden = false;
    void replan();
  });
  f.exportBtn.addEventListener('click', async () => {
    if (!build) return;
    // The SVG writer is loaded when first used (it is not in the page's main bundle).
    const { toSvg } = await import('../../src/writing/svg');
    const doc = toSvg(build.strokes, { title: svg !== null ? 'Arm3R drawing' : `Arm3R: ${f.text.value}` });
    const url = URL.createObjectURL(new Blob([doc], { type: 'image/svg+xml' }));
    const a = h('a', { href: url, download: 'arm3r-writing.svg' });
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  });

  f.write.addEventListener('click', async () => {
    // A plan made from elsewhere (the arm moved since) is made again from where the arm is, and
    // so is one that a change still waiting for its replan has made stale.
    let b = build;
    const from = builtFrom;
    const q = startQ();
    const pending = timer !== null;
    if (timer) clearTimeout(timer);
    timer = null;
    if (pending || !b?.ok || !from || from.some((v, j) => Math.abs(v - q[j]!) > START_TOLERANCE_RAD))
      b = await replan();
    if (!b?.ok) return;
    const label = svg !== null ? 'Drawing the SVG' : `Writing “${f.text.value}”`;
    await app.run(writingJob(b.plan, label));
  });
  f.pause.addEventListener('click', () => {
    if (app.state.job?.phase === 'held') app.resume();
    else app.hold();
  });
  f.abort.addEventListener('click', () => void app.abort());

  app.store.subscribe((s, prev) => {
    if (s.writingFont !== prev.writingFont) showFont(s.writingFont);
    if ((s.arm !== prev.arm || s.writingFont !== prev.writingFont) && started) void replan();
    if (s.job !== prev.job) renderJob();
    if (s.ink !== prev.ink) {
      preview.paint(draft(), s.ink);
      overlay?.setInk(s.ink);
    }
  });

  // The planner (a worker with the font data, the SVG parser and the planner: about 30 kB) is
  // loaded when the panel is first used, not with the page: until then nothing is planned or
  // drawn over the top view.
  // Not on the Write button itself: its pointerdown (or the focus it brings) would start
  // planning, which disables the button before the click lands, and the first press would write
  // nothing. The click plans and writes (see above).
  const start = (ev: Event) => {
    if (started || (ev.target instanceof Node && f.write.contains(ev.target))) return;
    started = true;
    void replan();
  };
  f.body.addEventListener('focusin', start);
  f.body.addEventListener('pointerdown', start);
  f.info.textContent = 'Click or type here to plan the writing: its time, and a preview in the top view.';
  return { build: () => build, planning: () => planner.busy };
}

/** Inline styles through the CSSOM (the page's CSP forbids style attributes). */
function css(el: HTMLElement, props: Partial<CSSStyleDeclaration>): void {
  Object.assign(el.style, props);
}
