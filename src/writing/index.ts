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
import type { TextStyle, WritingArea } from './layout';

export type { Point, Stroke, Bounds } from './geometry';
export { boundsOf, distToPolyline, distToSegment, polylineLength, densify, dedupe } from './geometry';
export type { Font, FontId, Glyph } from './font';
export {
  DEFAULT_FONT,
  HERSHEY_SIMPLEX,
  FONTS,
  parseFont,
  glyphFor,
  missingChars,
  missingMessage,
  describeCharset,
} from './font';
export type { WritingArea, TextStyle, TextLayout } from './layout';
export { layoutText, checkArea } from './layout';
export type { PhiChoice, ReachProblem, ReachReport, ReachOptions } from './reach';
export { jointMargin, bestPhi, checkReach, checkStrokes } from './reach';
export type { ToolPathOptions, PlanSegment, SegmentKind, WritingPlan, PlanFailure } from './toolpath';
export { planWriting, strokeSections } from './toolpath';
export type { DrawingCheck, JobTiming } from './limits';
export {
  checkDrawing,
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

/**
 * The default writing area for the paper's arm (src/arm PAPER): centred at (0, 17) cm, 18 cm along
 * x by 4 cm, text horizontal, for 2 cm letters.
 *
 * Found by computation: for cap heights 1, 1.5, 2, 2.5 and 3 cm, "0123456789" was laid out centred
 * at every (x, y) on a 1 cm grid (x -20..20, y 0..24) and the pen orientation chosen by bestPhi; the
 * best centre and its smallest joint margin (distance of any joint to its nearer limit) were
 * 1 cm at (1, 18): 49.8 deg; 1.5 cm at (0, 18): 42.0 deg; 2 cm at (0, 17): 34.1 deg (phi 146.5 deg);
 * 2.5 cm at (0, 16): 25.2 deg; 3 cm at (-1, 15): 17.6 deg. 2 cm letters at (0, 17) keep every joint
 * more than 30 deg inside its limits (room to move the area a few cm or tilt it) while the digits
 * stay big enough to read across a classroom; the line is 16 cm long.
 */
export const DEFAULT_AREA: WritingArea = Object.freeze({ x: 0, y: 17, angle: 0, width: 18, height: 4 });

/** 2 cm capitals, the font's own spacing, lines 1.5 em apart. */
export const DEFAULT_STYLE: TextStyle = Object.freeze({ charHeight: 2, letterSpacing: 0, lineSpacing: 1.5 });

/** The smallest joint margin the default area keeps for "0123456789" (tested). */
export const DEFAULT_MARGIN_RAD = deg(30);
