/**
 * The writing job builder: what the Writing panel (or a script) asks for, in; the strokes, the
 * area they are placed in, and the plan with its pen segments, out. Plain data both ways, so it
 * runs the same in the page's planning worker, in a test and in a script:
 *
 *   const b = buildWriting(PAPER, { source: { kind: 'text', text: '42' }, area: { x: 0, y: 17, angle: 0,
 *     letterHeight: 2 }, phi: 'auto', corners: 'blend', start: q });
 *   if (b.ok) await app.run(writingJob(b.plan, 'Writing “42”'));   // else b.message (and b.reach)
 *
 * Units: cm, rad. The area is `width` (default 18 cm) along the baseline and two letter heights
 * across it; an SVG drawing is fitted into it keeping its aspect ratio.
 */
import type { ArmModel, JointVector } from '../arm/model';
import { InputError, describeValue } from '../errors';
import { FONTS, type FontId } from './font';
import type { Stroke } from './geometry';
import { layoutText, type WritingArea } from './layout';
import type { ReachReport } from './reach';
import { fitStrokes, parseSvg } from './svg';
import { planWriting, type WritingPlan } from './toolpath';

/** What to write: text in a font (default ours), an SVG document, or strokes already parsed (cm, y up). */
export type WritingSource =
  | { readonly kind: 'text'; readonly text: string; readonly font?: FontId }
  | { readonly kind: 'svg'; readonly svg: string }
  | { readonly kind: 'strokes'; readonly strokes: readonly Stroke[] };

export interface WritingRequest {
  readonly source: WritingSource;
  /** Centre (cm), baseline direction (rad), letter height (cm); width along the baseline (cm, default 18). */
  readonly area: {
    readonly x: number;
    readonly y: number;
    readonly angle: number;
    readonly letterHeight: number;
    readonly width?: number;
  };
  /** The pen's orientation (rad), or 'auto': the one keeping the joints farthest from their limits. */
  readonly phi: number | 'auto';
  readonly corners: 'blend' | 'stop';
  /** Where the arm is when the job starts (rad). */
  readonly start: JointVector;
}

export type WritingBuild =
  | {
      readonly ok: true;
      /** The strokes as planned (cm). */
      readonly strokes: readonly Stroke[];
      /** The area shown around them. */
      readonly area: WritingArea;
      /** The plan (setpoints, pen segments, times, ink length). */
      readonly plan: WritingPlan;
    }
  | {
      readonly ok: false;
      /** Why nothing can be written, in plain words. */
      readonly message: string;
      readonly strokes: readonly Stroke[];
      readonly area: WritingArea | null;
      /** The reach check, when that is what failed (which strokes are out). */
      readonly reach: ReachReport | null;
    };

export const DEFAULT_WIDTH_CM = 18;

const messageOf = (e: unknown) => (e instanceof Error ? e.message : String(e));

/** The area the strokes are placed in: `width` along the baseline, two letter heights across. */
export function writingArea(a: WritingRequest['area']): WritingArea {
  return {
    x: a.x,
    y: a.y,
    angle: a.angle,
    width: a.width ?? DEFAULT_WIDTH_CM,
    height: Math.max(a.letterHeight * 2, 1),
  };
}

/** The strokes of the source placed in the area (cm). @throws InputError on a bad source. */
export function placeStrokes(source: WritingSource, area: WritingArea, letterHeight: number): Stroke[] {
  const fit = { ...area, height: letterHeight * 2 };
  // A request from a script or from another thread is not checked by the compiler.
  const kind: unknown = source !== null && typeof source === 'object' ? source.kind : undefined;
  if (kind !== 'text' && kind !== 'svg' && kind !== 'strokes')
    throw new InputError(
      `the source must be text, an SVG drawing or strokes, got ${
        kind === undefined ? describeValue(source) : `kind ${describeValue(kind)}`
      }`,
      'source',
    );
  switch (source.kind) {
    case 'text': {
      const font = source.font ?? 'arm3r';
      if (!Object.hasOwn(FONTS, font))
        throw new InputError(
          `font must be one of ${Object.keys(FONTS).join(', ')}, got ${describeValue(font)}`,
          'font',
        );
      return layoutText(source.text, fit, { charHeight: letterHeight }, FONTS[font]).strokes;
    }
    case 'svg':
      return fitStrokes(parseSvg(source.svg), fit);
    case 'strokes':
      return fitStrokes(source.strokes, fit);
  }
}

/**
 * Builds a writing job: places the strokes, checks them against the arm's reach and limits, and
 * plans it. Never throws: a bad request comes back as { ok: false, message }.
 */
export function buildWriting(
  arm: ArmModel,
  req: WritingRequest,
  onProgress?: (strokesDone: number, strokes: number) => void,
): WritingBuild {
  let area: WritingArea | null = null;
  let strokes: Stroke[] = [];
  try {
    if (req === null || typeof req !== 'object' || req.area === null || typeof req.area !== 'object')
      throw new InputError(
        `a writing request must be {source, area: {x, y, angle, letterHeight}, phi, corners, start}, got ${describeValue(req)}`,
        'request',
      );
    area = writingArea(req.area);
    strokes = placeStrokes(req.source, area, req.area.letterHeight);
  } catch (e) {
    return { ok: false, message: messageOf(e), strokes, area, reach: null };
  }
  if (strokes.length === 0)
    return {
      ok: false,
      message:
        req.source.kind === 'text'
          ? 'Nothing to write: type some text.'
          : 'Nothing to draw: the drawing has no lines.',
      strokes,
      area,
      reach: null,
    };
  try {
    const r = planWriting(arm, strokes, {
      corners: req.corners,
      start: req.start,
      phi: req.phi,
      ...(onProgress ? { onProgress } : {}),
    });
    if (r.ok) return { ok: true, strokes: r.strokes, area, plan: r };
    return { ok: false, message: r.message, strokes, area, reach: r.reach ?? null };
  } catch (e) {
    return { ok: false, message: messageOf(e), strokes, area, reach: null };
  }
}

export { writingJob } from './job-spec';
