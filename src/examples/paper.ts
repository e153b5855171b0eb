/**
 * The paper's figures as data, so one click reproduces each of them for comparison.
 *
 * - Figs 6-9: single-joint profiles with tf = 50 s, q0 = 0, qf = 1. The paper gives no unit: these
 *   are abstract units (positions 0..1, velocities per second), plotted as they are, not as degrees.
 *   Velocities are read per second (the paper says "tf = 50 second"); with the toolbox's
 *   `tpoly(0, 1, 50, ...)` they would be per step.
 * - Figs 10-11: the arm at all-zero and all-60-degree joint angles, drawn with the DH model.
 * - Figs 13-15: from home to each goal pose, (12, 10, 90 deg), (16, 10, 45 deg), (10, 10, 45 deg).
 *
 * Which arm each figure uses is stated with it, because the paper's numbers disagree (field notes
 * section 1): Figs 13-15 give home as x = 30.3 cm, the 10 cm pen-holder reading; Fig 11's
 * theta2 = +60 deg is outside the default preset's [-120, 0] (its joint 2 servo mounted reversed),
 * so it is drawn with Table 1's ranges as printed (theta2 in [0, 120]), the model the paper's
 * MATLAB figures were made with.
 */
import {
  PAPER,
  PAPER_PEN_HOLDER,
  deg,
  type ArmModel,
  type JointVector,
  type Pose,
  type PresetId,
} from '../arm';
import { defaultMove, type SavedMove, type Settings } from '../settings';
import type { Profile } from '../trajectory';

/** Table 1 with its joint ranges as printed (0 < theta2 < 120), no reversed servo. */
export const PAPER_AS_PRINTED: ArmModel = Object.freeze({
  name: 'Paper, Table 1 as printed',
  links: PAPER.links,
  limits: Object.freeze([
    Object.freeze([0, deg(180)] as const),
    Object.freeze([0, deg(120)] as const),
    Object.freeze([0, deg(150)] as const),
  ] as const),
  maxSpeed: PAPER.maxSpeed,
  maxAccel: PAPER.maxAccel,
  home: Object.freeze([0, 0, 0] as const),
});

interface ExampleBase {
  /** Stable id ("fig6"), used in the page's buttons and tests. */
  readonly id: string;
  /** "Figure 6". */
  readonly figure: string;
  /** Short title for a button. */
  readonly title: string;
  /** The paper's caption, as printed. */
  readonly caption: string;
  /** What to look at, and any reading we had to choose. */
  readonly note: string;
}

/** One curve of a profile figure. */
export interface ProfileSeries {
  readonly label: string;
  /** Boundary velocities (per second) for a quintic. */
  readonly qd0?: number;
  readonly qdf?: number;
  /** Cruise velocity (per second) for an LSPB; absent: the toolbox default 1.5 (qf - q0) / tf. */
  readonly V?: number;
}

export interface ProfileExample extends ExampleBase {
  readonly kind: 'profile';
  readonly profile: Extract<Profile, 'quintic' | 'lspb'>;
  readonly q0: number;
  readonly qf: number;
  /** Duration, s. */
  readonly tf: number;
  /** Number of samples (0.1 s apart for tf = 50). */
  readonly samples: number;
  /** Abstract units: the paper's profile figures have none. */
  readonly units: 'abstract';
  readonly series: readonly ProfileSeries[];
}

export interface PoseExample extends ExampleBase {
  readonly kind: 'pose';
  readonly preset: PresetId | null;
  readonly arm: ArmModel;
  /** The joint angles of the figure, rad. */
  readonly q: JointVector;
}

export interface MoveExample extends ExampleBase {
  readonly kind: 'move';
  readonly preset: PresetId | null;
  readonly arm: ArmModel;
  /** Home to the goal: start joints, target pose and how to get there. */
  readonly move: SavedMove;
}

export type Example = ProfileExample | PoseExample | MoveExample;

const FIG_TF = 50;
const FIG_SAMPLES = 501;

/** Every example, in the paper's order. */
export const EXAMPLES: readonly Example[] = Object.freeze([
  {
    kind: 'profile',
    id: 'fig6',
    figure: 'Figure 6',
    title: 'Quintic, rest to rest',
    caption:
      'Quintic Polynomial Trajectory with Zero-Velocity Boundary Conditions [t0=0, tf=50 second, q0=0, qf=1, v=0 and α=0]',
    note: 'A symmetric S: velocity peaks at 1.875 (qf − q0) / tf at mid-time; velocity and acceleration are zero at both ends.',
    profile: 'quintic',
    q0: 0,
    qf: 1,
    tf: FIG_TF,
    samples: FIG_SAMPLES,
    units: 'abstract',
    series: [{ label: 'v0 = 0', qd0: 0, qdf: 0 }],
  },
  {
    kind: 'profile',
    id: 'fig7',
    figure: 'Figure 7',
    title: 'Quintic, start velocity 0.5',
    caption:
      'Quintic Polynomial Trajectory with Velocity Boundary Conditions [t0=0, tf=50 second, q0=0, qf=1, v0=0.5, vf=0 and α=0]',
    note: 'Starting at 0.5 per second, 25 times the mean speed 1/50, the position overshoots far past qf before coming back to it at rest.',
    profile: 'quintic',
    q0: 0,
    qf: 1,
    tf: FIG_TF,
    samples: FIG_SAMPLES,
    units: 'abstract',
    series: [{ label: 'v0 = 0.5', qd0: 0.5, qdf: 0 }],
  },
  {
    kind: 'profile',
    id: 'fig8',
    figure: 'Figure 8',
    title: 'LSPB, rest to rest',
    caption: 'LSPB with Zero-Velocity Boundary Conditions [t0=0, tf=50 second, q0=0, qf=1, v=0 and α=0]',
    note: 'The paper gives no cruise velocity; the toolbox default V = 1.5 (qf − q0) / tf = 0.03 is used: blends of 16.7 s at each end, a linear segment between.',
    profile: 'lspb',
    q0: 0,
    qf: 1,
    tf: FIG_TF,
    samples: FIG_SAMPLES,
    units: 'abstract',
    series: [{ label: 'V = 0.03' }],
  },
  {
    kind: 'profile',
    id: 'fig9',
    figure: 'Figure 9',
    title: 'LSPB, V from 0.025 to 0.035',
    caption:
      'LSPB with Velocity Boundary Conditions [t0=0, tf=50 second, q0=0, qf=1, v0 [maximum]=0.035, v0 [minimum]=0.025, vf=0, and α=0]',
    note: 'The two cruise velocities of the caption, both inside the allowed range [0.02, 0.04] = [D/tf, 2D/tf]: the faster cruise needs longer, gentler blends (a = V² / (V·tf − D)).',
    profile: 'lspb',
    q0: 0,
    qf: 1,
    tf: FIG_TF,
    samples: FIG_SAMPLES,
    units: 'abstract',
    series: [
      { label: 'V = 0.025', V: 0.025 },
      { label: 'V = 0.035', V: 0.035 },
    ],
  },
  {
    kind: 'pose',
    id: 'fig10',
    figure: 'Figure 10',
    title: 'All joints at 0°',
    caption: 'Visualization of robot in all zero joint angles in 3D and 2D',
    note: 'The home pose: the arm stretched along x, the pen at x = a1 + a2 + a3 = 21.3 cm, y = 0, φ = 0 (a singular pose: both elbows coincide).',
    preset: 'paper',
    arm: PAPER,
    q: [0, 0, 0],
  },
  {
    kind: 'pose',
    id: 'fig11',
    figure: 'Figure 11',
    title: 'All joints at 60°',
    caption: 'Visualization of robot in all 60° joint angles [(a) 3D and (b) 2D view]',
    note: 'θ2 = +60° is outside the default arm’s range (−120° to 0°, joint 2 servo mounted reversed), so this uses Table 1’s ranges as printed (θ2 from 0° to 120°). The pen ends at x = −0.65 cm, y = 17.58 cm, pointing back (φ = 180°).',
    preset: null,
    arm: PAPER_AS_PRINTED,
    q: [deg(60), deg(60), deg(60)],
  },
  {
    kind: 'pose',
    id: 'fig13',
    figure: 'Figure 13',
    title: 'Home (30.3, 0, 0°)',
    caption: 'Testing Photo of Robot Arm Control System for Home Position (x=30.3cm, y=0 cm and ϕ=0)',
    note: 'Home x = 30.3 cm needs a 10 cm pen holder (a3 = 10 cm), not Table 1’s 1 cm: the “Paper, 10 cm pen holder” arm.',
    preset: 'paper-pen-holder',
    arm: PAPER_PEN_HOLDER,
    q: [0, 0, 0],
  },
  moveExample(
    'fig14',
    'Figure 14',
    'Home to (12, 10, 90°)',
    'Testing Photo of Robot Arm Control System from Home Position to Goal Position (x=12 cm, y=10 cm and ϕ=90°)',
    { x: 12, y: 10, phi: deg(90) },
  ),
  moveExample(
    'fig15a',
    'Figure 15',
    'Home to (16, 10, 45°)',
    'Testing Photo of Robot Arm Control System from Home Position to Goal Positions (x=16 cm, y=10 cm and x=10 cm, y=10 cm with ϕ=45°)',
    { x: 16, y: 10, phi: deg(45) },
  ),
  moveExample(
    'fig15b',
    'Figure 15',
    'Home to (10, 10, 45°)',
    'Testing Photo of Robot Arm Control System from Home Position to Goal Positions (x=16 cm, y=10 cm and x=10 cm, y=10 cm with ϕ=45°)',
    { x: 10, y: 10, phi: deg(45) },
  ),
] satisfies Example[]);

function moveExample(id: string, figure: string, title: string, caption: string, target: Pose): MoveExample {
  return {
    kind: 'move',
    id,
    figure,
    title,
    caption,
    note:
      'From home (30.3, 0, 0°) with the 10 cm pen holder, as the caption: a 3 s quintic joint move. ' +
      'Only the elbow-up branch (θ2 < 0) is within the joint limits.',
    preset: 'paper-pen-holder',
    arm: PAPER_PEN_HOLDER,
    move: { ...defaultMove(target, PAPER_PEN_HOLDER.home), duration: 3 },
  };
}

/** The example with this id, or undefined. */
export function exampleById(id: string): Example | undefined {
  return EXAMPLES.find((e) => e.id === id);
}

/** The settings a pose or move example loads: its arm and (for a move) its planned move. */
export function exampleSettings(ex: PoseExample | MoveExample): Settings {
  return { preset: ex.preset, arm: ex.arm, move: ex.kind === 'move' ? ex.move : null };
}
