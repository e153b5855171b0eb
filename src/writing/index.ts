/**
 * Writing: text and simple SVG drawings into pen strokes, placed in a writing area the pen can
 * reach, and into a MotionPlan the arm executes (pen-down Cartesian strokes, pen-up joint-space
 * travel, pen lift and drop with settle time), with SVG export of what was drawn.
 *
 *   const layout = layoutText('0123456789', DEFAULT_AREA, DEFAULT_STYLE);
 *   const job = planWriting(PAPER, layout.strokes);        // { ok: true, plan, durationS, ... }
 *   if (job.ok) await connection.run(job.plan);            // or job.message, job.reach.problems
 *
 * Units: cm in the arm's base frame, radians, seconds.
 */
import { deg } from '../arm/units';

export type { Point, Stroke, Bounds } from './geometry';
export { boundsOf, distToPolyline, distToSegment, polylineLength, densify, dedupe } from './geometry';
export type { Font, FontId, Glyph } from './font';
export {
  DEFAULT_FONT,
  HERSHEY_SIMPLEX,
  FONTS,
  parseFont,
  glyphFor,
  characters,
  missingChars,
  missingMessage,
  MISSING_NAMED,
  describeCharset,
} from './font';
export type { WritingArea, TextStyle, TextLayout } from './layout';
export { layoutText, checkArea } from './layout';
export type { PhiChoice, ReachProblem, ReachReport, ReachOptions } from './reach';
export { jointMargin, bestPhi, checkReach, checkStrokes } from './reach';
export type { ToolPathOptions, PlanSegment, SegmentKind, WritingPlan, WritingFailure } from './toolpath';
export { planWriting, strokeSections } from './toolpath';
export type { DrawingCheck, DrawingPace } from './limits';
export {
  checkDrawing,
  textTooLong,
  WRITING_MAX_TEXT_CHARS,
  WRITING_MAX_STROKES,
  WRITING_MAX_POINTS,
  WRITING_MAX_INK_CM,
  WRITING_MAX_DURATION_S,
} from './limits';
export { simplifyPolyline } from './simplify';
export type { SvgExportOptions, SvgImportOptions } from './svg';
export {
  toSvg,
  parseSvg,
  fitStrokes,
  SVG_MAX_BYTES,
  SVG_MAX_POINTS,
  SVG_MAX_ELEMENTS,
  SVG_MAX_EXTENT_CM,
} from './svg';

export { DEFAULT_AREA, DEFAULT_STYLE } from './defaults';

/** The smallest joint margin the default area keeps for "0123456789" (tested). */
export const DEFAULT_MARGIN_RAD = deg(30);
