/**
 * Writing panel: type text (or import a simple SVG), see it previewed in the writing area (strokes
 * solid, pen-up moves dashed, strokes out of reach in red), the estimated writing time, and Write:
 * the plan is streamed through the current Connection with progress and time left, pause, resume
 * and abort. Where the pen was down the arm leaves an ink trail, drawn in this panel's preview and
 * over the page's top view (a transparent canvas on top of it, mapped with View2D.toScreen).
 * Export SVG saves the job's strokes. All planning is in src/writing; this file only wires it.
 */
import { parseField, parseFields, type FieldSpec } from '../../src/app/fields';
import type { ArmModel, JointVector } from '../../src/arm';
import { forwardInto } from '../../src/kinematics';
import type { LinkStatus } from '../../src/connection/types';
import {
  DEFAULT_AREA,
  DEFAULT_STYLE,
  FONTS,
  boundsOf,
  fitStrokes,
  layoutText,
  parseSvg,
  planWriting,
  toSvg,
  type FontId,
  type ReachReport,
  type Stroke,
  type WritingArea,
  type WritingPlan,
} from '../../src/writing';
import type { App } from '../state/app';
import { D2R, field, fixed, h, numberInput, R2D } from './dom';

/** What the panel needs of the top view: its host element and the cm -> canvas pixel mapping. */
export interface WritingView {
  readonly canvas: HTMLCanvasElement;
  toScreen(x: number, y: number): { px: number; py: number };
}

type Pt = { x: number; y: number };

const SPECS: Record<'height' | 'x' | 'y' | 'angle', FieldSpec> = {
  height: { label: 'letter height', unit: 'cm', what: 'a height', min: 0.1, max: 20 },
  x: { label: 'x', unit: 'cm', what: 'a position' },
  y: { label: 'y', unit: 'cm', what: 'a position' },
  angle: { label: 'angle', unit: 'deg', what: 'an angle' },
};

const COLORS = { ink: '#0f172a', stroke: '#2563eb', bad: '#dc2626', travel: '#94a3b8', area: '#16a34a' };

interface Job {
  strokes: Stroke[];
  area: WritingArea;
  plan: WritingPlan | null;
  reach: ReachReport | null;
  message: string | null;
}

/** Builds the panel and mounts it (order 40), with the ink overlay on the top view. */
export function writingPanel(app: App, view: WritingView | null): void {
  const text = h('textarea', {
    id: 'writing-text',
    rows: 2,
    spellcheck: false,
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
  const fontId = (): FontId => (font.value === 'hershey' ? 'hershey' : 'arm3r');
  const inputs = {
    height: numberInput({ id: 'writing-height', step: '0.1', value: String(DEFAULT_STYLE.charHeight) }),
    x: numberInput({ id: 'writing-x', step: '0.5', value: String(DEFAULT_AREA.x) }),
    y: numberInput({ id: 'writing-y', step: '0.5', value: String(DEFAULT_AREA.y) }),
    angle: numberInput({ id: 'writing-angle', step: '5', value: '0' }),
  };
  // The pen's orientation while writing: empty = the phi that keeps the joints farthest from their limits.
  const phiInput = numberInput({ id: 'writing-phi', step: '5', value: '', placeholder: 'auto' });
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
    'aria-label': 'Writing preview: strokes solid, pen-up moves dashed, ink trail dark',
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
  const progress = h('progress', { id: 'writing-progress', max: 1, value: 0 });
  css(progress, { width: '100%' });
  const left = h('span', { class: 'msg msg-note', id: 'writing-left' });
  const exportBtn = h('button', { type: 'button', id: 'writing-export' }, 'Export SVG');
  const importInput = h('input', {
    type: 'file',
    accept: '.svg,image/svg+xml',
    id: 'writing-import',
  });
  css(importInput, { maxWidth: '100%' });
  const useText = h('button', { type: 'button', id: 'writing-use-text', hidden: true }, 'Back to text');
  const body = h(
    'div',
    {},
    field('Text (capitals, digits, . , - + : / ? ! ( ) \' " =; or any ASCII in Hershey)', text),
    field('Font', font),
    h(
      'div',
      { class: 'row' },
      field('Letter height (cm)', inputs.height),
      field('Angle (deg)', inputs.angle),
    ),
    h('div', { class: 'row' }, field('Area centre x (cm)', inputs.x), field('y (cm)', inputs.y)),
    h('div', { class: 'row' }, field('Pen angle φ (deg; empty: auto)', phiInput), field('Corners', corners)),
    preview,
    info,
    msg,
    h('div', { class: 'row' }, write, pause, abort),
    progress,
    left,
    h('div', { class: 'row' }, exportBtn, useText),
    field('Import SVG (lines, polylines, paths; fitted into the area)', importInput),
  );
  app.mountPanel({ id: 'writing', title: 'Writing', body, order: 40 });

  let svgStrokes: Stroke[] | null = null;
  let job: Job | null = null;
  let ink: Pt[][] = [];
  let running: AbortController | null = null;
  let held = false;

  // ------------------------------------------------------------------ planning
  function area(): WritingArea | string {
    const r = parseFields(
      { height: inputs.height.value, x: inputs.x.value, y: inputs.y.value, angle: inputs.angle.value },
      SPECS,
    );
    for (const k of Object.keys(inputs) as (keyof typeof inputs)[])
      inputs[k].setAttribute('aria-invalid', String(!r.ok && Boolean(r.errors[k])));
    if (!r.ok) return r.messages.join('; ');
    return {
      ...DEFAULT_AREA,
      x: r.values.x,
      y: r.values.y,
      angle: r.values.angle * D2R,
      height: r.values.height,
    };
  }

  /** The pen angle: 'auto' when the field is empty, else radians; or why the text is not an angle. */
  function penPhi(): { ok: true; phi: number | 'auto' } | { ok: false; message: string } {
    const bad = (message: string) => {
      phiInput.setAttribute('aria-invalid', 'true');
      return { ok: false as const, message };
    };
    phiInput.setAttribute('aria-invalid', 'false');
    if (phiInput.validity.badInput)
      return bad('pen angle φ must be an angle in deg from -180 to 180, or empty for auto');
    if (phiInput.value.trim() === '') return { ok: true, phi: 'auto' };
    const r = parseField(phiInput.value, {
      label: 'pen angle φ',
      unit: 'deg',
      what: 'an angle',
      min: -180,
      max: 180,
    });
    return r.ok ? { ok: true, phi: r.value * D2R } : bad(r.message);
  }

  function startQ(): JointVector {
    return app.state.link.commanded ?? app.state.q;
  }

  function replan(): void {
    if (running) return;
    const a = area();
    if (typeof a === 'string') {
      job = null;
      show(`${a}.`);
      return;
    }
    let strokes: Stroke[];
    try {
      if (svgStrokes)
        strokes = fitStrokes(svgStrokes, { ...a, width: DEFAULT_AREA.width, height: a.height * 2 });
      else
        strokes = layoutText(
          text.value,
          { ...a, width: DEFAULT_AREA.width, height: a.height * 2 },
          { charHeight: a.height },
          FONTS[fontId()],
        ).strokes;
    } catch (e) {
      job = null;
      show(e instanceof Error ? e.message : String(e));
      return;
    }
    const shownArea = { ...a, width: DEFAULT_AREA.width, height: Math.max(a.height * 2, 1) };
    if (strokes.length === 0) {
      job = {
        strokes,
        area: shownArea,
        plan: null,
        reach: null,
        message: 'Nothing to write: type some text.',
      };
      show(job.message);
      return;
    }
    let plan: WritingPlan | null = null;
    let message: string | null = null;
    let reach: ReachReport | null = null;
    const pen = penPhi();
    if (!pen.ok) {
      job = { strokes, area: shownArea, plan: null, reach: null, message: `${pen.message}.` };
      show(job.message);
      return;
    }
    try {
      const r = planWriting(app.state.arm, strokes, {
        corners: corners.value === 'stop' ? 'stop' : 'blend',
        start: startQ(),
        phi: pen.phi,
      });
      if (r.ok) plan = r;
      else {
        message = r.message;
        reach = r.reach ?? null;
      }
    } catch (e) {
      message = e instanceof Error ? e.message : String(e);
    }
    job = { strokes: plan ? plan.strokes : strokes, area: shownArea, plan, reach, message };
    show(message);
  }

  function show(message: string | null): void {
    msg.textContent = message ? `Cannot write this: ${message}` : '';
    const p = job?.plan;
    info.textContent = p
      ? `Estimated writing time ${fixed(p.durationS, 1)} s (${fixed(p.drawS, 1)} s drawing), ` +
        `${p.strokes.length} strokes, ${fixed(p.inkCm, 1)} cm of ink, pen at φ = ${fixed(p.phi * R2D, 1)}°.`
      : '';
    write.disabled = !p || running !== null;
    exportBtn.disabled = !job || job.strokes.length === 0;
    drawAll();
  }

  let timer: ReturnType<typeof setTimeout> | null = null;
  const soon = () => {
    if (timer) clearTimeout(timer);
    timer = setTimeout(() => {
      timer = null;
      replan();
    }, 150);
  };
  text.addEventListener('input', () => {
    svgStrokes = null;
    useText.hidden = true;
    soon();
  });
  for (const i of Object.values(inputs)) i.addEventListener('input', soon);
  phiInput.addEventListener('input', soon);
  corners.addEventListener('change', replan);
  font.addEventListener('change', () => {
    text.style.textTransform = fontId() === 'arm3r' ? 'uppercase' : 'none';
    replan();
  });
  useText.addEventListener('click', () => {
    svgStrokes = null;
    useText.hidden = true;
    replan();
  });
  app.store.subscribe((s, prev) => {
    if (s.arm !== prev.arm) replan();
  });

  // ------------------------------------------------------------------ SVG
  importInput.addEventListener('change', async () => {
    const f = importInput.files?.[0];
    if (!f) return;
    try {
      if (f.size > 1_000_000) throw new Error(`the file is ${f.size} bytes; at most 1000000 are allowed`);
      svgStrokes = parseSvg(await f.text());
      useText.hidden = false;
      replan();
    } catch (e) {
      svgStrokes = null;
      show(e instanceof Error ? e.message : String(e));
    }
    importInput.value = '';
  });
  exportBtn.addEventListener('click', () => {
    if (!job) return;
    const svg = toSvg(job.strokes, { title: svgStrokes ? 'Arm3R drawing' : `Arm3R: ${text.value}` });
    const url = URL.createObjectURL(new Blob([svg], { type: 'image/svg+xml' }));
    const a = h('a', { href: url, download: 'arm3r-writing.svg' });
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  });

  // ------------------------------------------------------------------ writing
  write.addEventListener('click', async () => {
    replan();
    const conn = app.connection;
    const p = job?.plan;
    if (!p) return;
    if (!conn || app.state.link.state !== 'idle') {
      show(`the arm is ${app.state.link.state}: connect it and wait until it is idle`);
      return;
    }
    running = new AbortController();
    held = false;
    ink = [];
    write.disabled = true;
    pause.disabled = false;
    abort.disabled = false;
    pause.textContent = 'Pause';
    progress.value = 0;
    const fk = new Float64Array(3);
    let penWas: LinkStatus['pen'] = 'up';
    const arm: ArmModel = app.state.arm;
    const unsubscribe = conn.subscribe((st) => {
      if (st.pen === 'down' && st.measured) {
        forwardInto(arm, st.measured, fk);
        if (penWas !== 'down' || ink.length === 0) ink.push([]);
        const line = ink[ink.length - 1]!;
        const last = line[line.length - 1];
        if (!last || Math.abs(last.x - fk[0]!) > 1e-4 || Math.abs(last.y - fk[1]!) > 1e-4)
          line.push({ x: fk[0]!, y: fk[1]! });
        inkDirty = true;
      }
      penWas = st.pen;
    });
    const t0 = performance.now();
    try {
      const r = await conn.run(p.plan, {
        signal: running.signal,
        onProgress: (pr) => {
          progress.value = pr.done / pr.total;
          left.textContent = `${pr.done} of ${pr.total} setpoints, ${fixed((pr.total - pr.done) * p.plan.periodS, 1)} s left`;
        },
      });
      const aborted = !r.completed && running.signal.aborted;
      if (aborted && conn.status().state !== 'disconnected') {
        // Abort: the arm holds where it is; lift the pen so it does not bleed into the paper.
        await conn.setPen('up');
      }
      left.textContent = r.completed
        ? `Written in ${fixed((performance.now() - t0) / 1000, 1)} s (planned ${fixed(p.durationS, 1)} s).`
        : aborted
          ? `Aborted at ${fixed(progress.value * 100, 0)} %: the arm holds there with the pen lifted.`
          : `Stopped: ${r.reason ?? 'not completed'}.`;
      if (r.completed) progress.value = 1;
    } catch (e) {
      app.reportError(e);
    } finally {
      unsubscribe();
      running = null;
      pause.disabled = true;
      abort.disabled = true;
      pause.textContent = 'Pause';
      replan();
    }
  });
  pause.addEventListener('click', () => {
    const conn = app.connection;
    if (!conn || !running) return;
    if (held) conn.resume();
    else conn.hold();
    held = !held;
    pause.textContent = held ? 'Resume' : 'Pause';
  });
  abort.addEventListener('click', () => running?.abort());

  // ------------------------------------------------------------------ drawing
  const overlay = view ? makeOverlay(view.canvas) : null;
  let inkDirty = false;
  let lastMap = '';

  function drawJob(
    ctx: CanvasRenderingContext2D,
    map: (x: number, y: number) => { px: number; py: number },
    pxPerCm: number,
  ): void {
    if (!job) return;
    const bad = new Set(job.reach?.badStrokes ?? []);
    const a = job.area;
    const c = Math.cos(a.angle),
      s = Math.sin(a.angle);
    const corner = (u: number, v: number) => map(a.x + u * c - v * s, a.y + u * s + v * c);
    ctx.setLineDash([4, 3]);
    ctx.strokeStyle = COLORS.area;
    ctx.lineWidth = 1;
    ctx.beginPath();
    const hw = a.width / 2,
      hh = a.height / 2;
    [corner(-hw, -hh), corner(hw, -hh), corner(hw, hh), corner(-hw, hh)].forEach((p, i) =>
      i ? ctx.lineTo(p.px, p.py) : ctx.moveTo(p.px, p.py),
    );
    ctx.closePath();
    ctx.stroke();
    // Pen-up travel, dashed: from each stroke's end to the next stroke's start.
    ctx.strokeStyle = COLORS.travel;
    ctx.beginPath();
    for (let i = 1; i < job.strokes.length; i++) {
      const e = job.strokes[i - 1]!.points.at(-1)!,
        b = job.strokes[i]!.points[0]!;
      const p = map(e[0], e[1]),
        q = map(b[0], b[1]);
      ctx.moveTo(p.px, p.py);
      ctx.lineTo(q.px, q.py);
    }
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    ctx.lineWidth = Math.max(1.5, 0.05 * pxPerCm);
    job.strokes.forEach((st, i) => {
      ctx.strokeStyle = bad.has(i) ? COLORS.bad : COLORS.stroke;
      ctx.globalAlpha = ink.length ? 0.35 : 1;
      ctx.beginPath();
      st.points.forEach(([x, y], k) => {
        const p = map(x, y);
        if (k) ctx.lineTo(p.px, p.py);
        else ctx.moveTo(p.px, p.py);
      });
      if (st.points.length === 1)
        ctx.lineTo(map(st.points[0]![0], st.points[0]![1]).px + 0.01, map(0, st.points[0]![1]).py);
      ctx.stroke();
    });
    ctx.globalAlpha = 1;
    // The ink trail: where the pen was down.
    ctx.strokeStyle = COLORS.ink;
    ctx.lineWidth = Math.max(1.5, 0.06 * pxPerCm);
    for (const line of ink) {
      ctx.beginPath();
      line.forEach((pt, k) => {
        const p = map(pt.x, pt.y);
        if (k) ctx.lineTo(p.px, p.py);
        else ctx.moveTo(p.px, p.py);
      });
      if (line.length === 1)
        ctx.lineTo(map(line[0]!.x, line[0]!.y).px + 0.01, map(line[0]!.x, line[0]!.y).py);
      ctx.stroke();
    }
  }

  function drawPreview(): void {
    const ctx = preview.getContext('2d');
    if (!ctx) return;
    const w = preview.width,
      hgt = preview.height;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, w, hgt);
    if (!job) return;
    const b = boundsOf(job.strokes);
    const a = job.area;
    // Fit the area (and any stroke outside it) into the canvas.
    const pts = [
      ...(b
        ? [
            { x: b.minX, y: b.minY },
            { x: b.maxX, y: b.maxY },
          ]
        : []),
      { x: a.x - a.width / 2, y: a.y - a.height / 2 },
      { x: a.x + a.width / 2, y: a.y + a.height / 2 },
    ];
    const minX = Math.min(...pts.map((p) => p.x)),
      maxX = Math.max(...pts.map((p) => p.x));
    const minY = Math.min(...pts.map((p) => p.y)),
      maxY = Math.max(...pts.map((p) => p.y));
    const k = Math.min((w - 12) / Math.max(maxX - minX, 1e-3), (hgt - 12) / Math.max(maxY - minY, 1e-3));
    const ox = w / 2 - ((minX + maxX) / 2) * k,
      oy = hgt / 2 + ((minY + maxY) / 2) * k;
    drawJob(ctx, (x, y) => ({ px: ox + x * k, py: oy - y * k }), k);
  }

  function drawOverlay(): void {
    if (!overlay || !view) return;
    const { canvas, ctx } = overlay;
    const host = view.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = host.clientWidth,
      hgt = host.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(hgt * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(hgt * dpr);
    }
    canvas.style.left = `${host.offsetLeft}px`;
    canvas.style.top = `${host.offsetTop}px`;
    canvas.style.width = `${w}px`;
    canvas.style.height = `${hgt}px`;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const o = view.toScreen(0, 0),
      u = view.toScreen(1, 0);
    drawJob(ctx, (x, y) => view.toScreen(x, y), u.px - o.px);
  }

  function drawAll(): void {
    drawPreview();
    drawOverlay();
  }

  // Redraw when the ink grows (at most once a frame) or the top view re-fits or resizes.
  const loop = () => {
    if (view) {
      const o = view.toScreen(0, 0),
        u = view.toScreen(1, 0);
      const key = `${o.px},${o.py},${u.px},${view.canvas.clientWidth},${view.canvas.clientHeight}`;
      if (key !== lastMap) {
        lastMap = key;
        drawOverlay();
      }
    }
    if (inkDirty) {
      inkDirty = false;
      drawAll();
    }
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);

  // Test hook (read-only, e2e build only: see web/test-hooks/): the ink trail (cm) and the job's strokes.
  if (import.meta.env.MODE === 'e2e')
    (window as unknown as { __arm3rWriting?: unknown }).__arm3rWriting = Object.freeze({
      ink: () => ink.map((l) => l.map((p) => [p.x, p.y])),
      strokes: () => job?.strokes.map((s) => s.points.map((p) => [p[0], p[1]])) ?? [],
      plan: () =>
        job?.plan ? { durationS: job.plan.durationS, setpoints: job.plan.plan.setpoints.length } : null,
    });

  replan();
}

function makeOverlay(
  under: HTMLCanvasElement,
): { canvas: HTMLCanvasElement; ctx: CanvasRenderingContext2D } | null {
  const parent = under.parentElement;
  if (!parent) return null;
  const canvas = h('canvas', {
    id: 'writing-ink',
    'aria-hidden': 'true',
  });
  css(canvas, { position: 'absolute', pointerEvents: 'none', left: '0', top: '0' });
  if (getComputedStyle(parent).position === 'static') parent.style.position = 'relative';
  under.after(canvas); // above the view's canvas, below its legend and other overlays
  const ctx = canvas.getContext('2d');
  return ctx ? { canvas, ctx } : null;
}

/** Inline styles through the CSSOM (the page's CSP forbids style attributes). */
function css(el: HTMLElement, props: Partial<CSSStyleDeclaration>): void {
  Object.assign(el.style, props);
}
