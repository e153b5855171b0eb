/**
 * A program: a list of steps the arm runs one after the other, as a student records them in the
 * Program panel, a test drives them through `window.arm3r.runProgram` and the command line runs
 * them from a JSON file. Plain data in the page's units, so a file reads as the page shows it:
 * positions in cm, angles in degrees, times in seconds.
 *
 * ```json
 * { "arm3r": "program", "version": 1, "name": "Write 42",
 *   "steps": [
 *     { "kind": "home" },
 *     { "kind": "move", "pose": { "x": 12, "y": 10, "phi": 90 }, "profile": "quintic", "duration": 2 },
 *     { "kind": "write", "text": "42" },
 *     { "kind": "wait", "seconds": 1 },
 *     { "kind": "home" } ] }
 * ```
 *
 * A step's options are optional: a move without `profile` or `duration` uses the program's
 * defaults (quintic, as fast as the servos allow).
 */
import type { ElbowPreference } from '../kinematics/elbow';
import type { Profile } from '../trajectory/types';
import type { FontId } from '../writing/font';

/** The file's format: this page reads and writes version 1. */
export const PROGRAM_VERSION = 1;

/** A pen pose in page units: x, y in cm, φ in degrees. */
export interface PagePose {
  readonly x: number;
  readonly y: number;
  readonly phi: number;
}

/** How a move is timed: its profile and duration (s), or 'auto' (as fast as the servos allow). */
export interface Timing {
  readonly profile?: Profile;
  readonly duration?: number | 'auto';
}

/** A joint-space move to a pen pose (IK with the elbow preference). */
export interface MoveStep extends Timing {
  readonly kind: 'move';
  readonly pose: PagePose;
  readonly elbow?: ElbowPreference;
}

/** A joint-space move to joint angles θ1..θ3 (degrees). */
export interface JointsStep extends Timing {
  readonly kind: 'joints';
  readonly q: readonly [number, number, number];
}

/** A straight line of the pen to a pose (Cartesian). */
export interface LineStep extends Timing {
  readonly kind: 'line';
  readonly pose: PagePose;
  readonly elbow?: ElbowPreference;
}

/** A path through via points (the last is the goal), blended, in joint space or as lines. */
export interface ViaStep extends Timing {
  readonly kind: 'via';
  readonly points: readonly PagePose[];
  readonly space?: 'joint' | 'cartesian';
  readonly elbow?: ElbowPreference;
}

export interface PenStep {
  readonly kind: 'pen';
  readonly pen: 'up' | 'down';
}

/** Hold still (the arm keeps its pose, the pen as it is) for `seconds`. */
export interface WaitStep {
  readonly kind: 'wait';
  readonly seconds: number;
}

/**
 * Write text with the pen: the line centred at (x, y) (cm; default the writing area of the page),
 * letters `height` cm tall (default 2), in `font` (default ours: capitals and digits; 'hershey'
 * for lower case and all printable ASCII). The pen is lifted at the end.
 */
export interface WriteStep {
  readonly kind: 'write';
  readonly text: string;
  readonly x?: number;
  readonly y?: number;
  readonly height?: number;
  readonly font?: FontId;
}

/** Back to the arm's home pose (a joint move as fast as the servos allow, unless timed). */
export interface HomeStep extends Timing {
  readonly kind: 'home';
}

/**
 * The fonts a write step may name: the ids of src/writing/font.ts's FONTS, listed here so reading
 * a program does not load the fonts' data (a test checks the two lists agree).
 */
export const PROGRAM_FONTS = Object.freeze(['arm3r', 'hershey'] as const satisfies readonly FontId[]);

export type Step = MoveStep | JointsStep | LineStep | ViaStep | PenStep | WaitStep | WriteStep | HomeStep;
export type StepKind = Step['kind'];

export const STEP_KINDS: readonly StepKind[] = Object.freeze([
  'move',
  'joints',
  'line',
  'via',
  'pen',
  'wait',
  'write',
  'home',
]);

export interface Program {
  readonly arm3r: 'program';
  readonly version: typeof PROGRAM_VERSION;
  /** What the program does, for lists and file names (at most 80 characters). */
  readonly name: string;
  readonly steps: readonly Step[];
}
