/**
 * The bounds of a writing job, checked before anything is sampled so an oversized drawing is
 * refused in time proportional to its points (milliseconds), not after minutes of planning:
 *
 * | bound | value | why |
 * |---|---|---|
 * | {@link WRITING_MAX_TEXT_CHARS} | 200 characters (UTF-16 code units, as a text box's maxlength counts them) | a name, a date or a short sentence; checked before layout, so a pasted 300,000-character text costs one length comparison. The page's text box, the library, `window.arm3r.write` and `arm3r write` all use this one cap |
 * | {@link WRITING_MAX_STROKES} | 20,000 strokes | every stroke costs a lift, a travel, a dwell and a drop (about 0.7 s): 20,000 is already past the duration cap |
 * | {@link WRITING_MAX_POINTS} | 100,000 vertices | the SVG importer's cap; planning is linear in it after simplification |
 * | {@link WRITING_MAX_INK_CM} | 2,000 cm (20 m) of ink | at the default pen speed of 4 cm/s that alone is 500 s; a page of 2 cm capitals is about 300 cm |
 * | {@link WRITING_MAX_DURATION_S} | 1,800 s (30 minutes) | a class period; 90,001 setpoints at 20 ms (about 10 MB) |
 *
 * The reach check that follows (reach.ts) samples the strokes every 0.1 cm, so under the ink cap
 * it looks at no more than 20,000 + WRITING_MAX_POINTS points, and the tool path's setpoints are
 * capped at WRITING_MAX_DURATION_S as they are made.
 */
import type { Stroke } from './geometry';

export const WRITING_MAX_TEXT_CHARS = 200;
export const WRITING_MAX_STROKES = 20_000;
export const WRITING_MAX_POINTS = 100_000;
export const WRITING_MAX_INK_CM = 2_000;
export const WRITING_MAX_DURATION_S = 1_800;

/**
 * Null when the text is within {@link WRITING_MAX_TEXT_CHARS}, else the refusal, in the page's
 * words. O(1): only the length is read.
 */
export function textTooLong(text: string): string | null {
  return text.length > WRITING_MAX_TEXT_CHARS
    ? `the text is ${text.length} characters long; at most ${WRITING_MAX_TEXT_CHARS} can be written`
    : null;
}

/** What the duration lower bound needs from the tool path options. */
export interface DrawingPace {
  /** Pen lift or drop, s. */
  readonly settle: number;
  /** Wait before each drop, s. */
  readonly dwell: number;
  /** Pen speed cap while drawing, cm/s. */
  readonly penSpeed: number;
}

export type DrawingCheck =
  { readonly ok: true; readonly inkCm: number } | { readonly ok: false; readonly message: string };

const f1 = (v: number) => (+v.toFixed(1)).toString();
const lengthText = (cm: number) =>
  cm >= 100_000 ? `${f1(cm / 100_000)} km` : cm >= 100 ? `${f1(cm / 100)} m` : `${f1(cm)} cm`;

/**
 * Checks the strokes (finite points, already validated) against the caps, and the job's shortest
 * possible duration (every lift, dwell and drop, and the ink at the pen speed cap) against
 * WRITING_MAX_DURATION_S. O(points); nothing is sampled.
 */
export function checkDrawing(strokes: readonly Stroke[], t: DrawingPace): DrawingCheck {
  if (strokes.length > WRITING_MAX_STROKES)
    return {
      ok: false,
      message: `the drawing has ${strokes.length} strokes; at most ${WRITING_MAX_STROKES} can be written in one job`,
    };
  let points = 0;
  for (const s of strokes) points += s.points.length;
  if (points > WRITING_MAX_POINTS)
    return {
      ok: false,
      message: `the drawing has ${points} points; at most ${WRITING_MAX_POINTS} can be written in one job (simplify it)`,
    };
  let inkCm = 0;
  for (const s of strokes)
    for (let i = 1; i < s.points.length; i++)
      inkCm += Math.hypot(s.points[i]![0] - s.points[i - 1]![0], s.points[i]![1] - s.points[i - 1]![1]);
  if (!(inkCm <= WRITING_MAX_INK_CM))
    return {
      ok: false,
      message: `the drawing has ${lengthText(inkCm)} of ink; at most ${lengthText(WRITING_MAX_INK_CM)} (${WRITING_MAX_INK_CM} cm) can be written in one job`,
    };
  const shortest = t.settle + strokes.length * (t.dwell + 2 * t.settle) + inkCm / t.penSpeed;
  if (shortest > WRITING_MAX_DURATION_S)
    return {
      ok: false,
      message:
        `the job would take at least ${Math.ceil(shortest)} s (${strokes.length} pen lifts and drops, ` +
        `${lengthText(inkCm)} of ink at ${t.penSpeed} cm/s); at most ${WRITING_MAX_DURATION_S} s (30 minutes) is allowed`,
    };
  return { ok: true, inkCm };
}
