/**
 * Arm presets. The paper's numbers disagree with each other (field notes section 1): Table 1 gives
 * a3 = 1 cm (home x = 21.3 cm), the text gives home x = 30.3 cm (a3 = 10 cm, a pen holder). Only the
 * first reading reaches the goal poses of Figs 14-15 within Table 1's ranges, so it is the default.
 */
import type { ArmModel, JointRange, Vec3 } from './model';
import { deg } from './units';

/**
 * MG995 servo speed: about 60 deg in 0.17 s at 4.8 V (no load), i.e. (pi / 3) / 0.17 = 6.16 rad/s.
 */
export const MG995_SPEED_RAD_S = deg(60) / 0.17;

/**
 * MG995 acceleration limit, rad/s^2. The datasheet gives none; 30 rad/s^2 is a chosen figure: the
 * servo reaches full speed ({@link MG995_SPEED_RAD_S}) in about 0.2 s, gentle enough that a pen
 * arm on hobby servos does not shake or overshoot.
 */
export const MG995_ACCEL_RAD_S2 = 30;

/**
 * MG995 jerk limit, rad/s^3. The datasheet gives none (as for the acceleration); 300 rad/s^3 is a
 * chosen figure: the acceleration limit ({@link MG995_ACCEL_RAD_S2}) is reached in 0.1 s, five
 * stream periods of 20 ms, so each corner of LSPB's trapezoid is rounded over several setpoints
 * (smooth enough to stop the pen shaking) while a 90 deg move takes 0.57 s against LSPB's 0.46 s.
 */
export const MG995_JERK_RAD_S3 = 300;

/** The arm's jerk limits: its own, or the MG995 default for an arm that gives none. */
export function armJerk(arm: Pick<ArmModel, 'maxJerk'>): Vec3 {
  return arm.maxJerk ?? JERK;
}

const range = (minDeg: number, maxDeg: number): JointRange =>
  Object.freeze([deg(minDeg), deg(maxDeg)] as const);

const SPEED = Object.freeze([MG995_SPEED_RAD_S, MG995_SPEED_RAD_S, MG995_SPEED_RAD_S] as const);
const ACCEL = Object.freeze([MG995_ACCEL_RAD_S2, MG995_ACCEL_RAD_S2, MG995_ACCEL_RAD_S2] as const);
const JERK = Object.freeze([MG995_JERK_RAD_S3, MG995_JERK_RAD_S3, MG995_JERK_RAD_S3] as const);
const ZERO = Object.freeze([0, 0, 0] as const);

function freezeArm(arm: ArmModel): ArmModel {
  return Object.freeze({
    ...arm,
    links: Object.freeze([...arm.links] as const),
    limits: Object.freeze([...arm.limits] as const),
  }) as ArmModel;
}

/**
 * The paper's arm read from Table 1 (the default): a = (10.5, 9.8, 1) cm; theta1 in [0, 180] deg,
 * theta2 in [-120, 0] deg (joint 2's servo is mounted reversed: servo angle = -theta2, so its
 * 0..120 deg travel is theta2 in [-120, 0]), theta3 in [0, 150] deg. Home is all zeros, the pen at
 * (21.3 cm, 0, 0). The goals of Figs 14-15 are reachable on the elbow-up (theta2 < 0) branch.
 */
export const PAPER: ArmModel = freezeArm({
  name: 'Paper (Table 1)',
  links: [10.5, 9.8, 1],
  limits: [range(0, 180), range(-120, 0), range(0, 150)],
  maxSpeed: SPEED,
  maxAccel: ACCEL,
  maxJerk: JERK,
  home: ZERO,
});

/**
 * The paper's arm with the 10 cm pen holder of the text: a = (10.5, 9.8, 10) cm, home all zeros =
 * (30.3 cm, 0, 0). Limits chosen here (the paper gives none that work): theta1 in [0, 180] deg and
 * theta3 in [0, 150] deg as Table 1, theta2 widened to [-165, 0] deg (a 180 deg servo mounted
 * reversed) because (10, 10, 45 deg) needs theta2 = -156.8 deg; 165 keeps 8 deg of margin and stays
 * clear of the folded singularity at -180. Elbow-up joint values of the goals, deg:
 * (12, 10, 90) -> (51.1, -107.6, 146.5); (16, 10, 45) -> (76.9, -125.0, 93.1);
 * (10, 10, 45) -> (113.9, -156.8, 87.9).
 */
export const PAPER_PEN_HOLDER: ArmModel = freezeArm({
  name: 'Paper, 10 cm pen holder',
  links: [10.5, 9.8, 10],
  limits: [range(0, 180), range(-165, 0), range(0, 150)],
  maxSpeed: SPEED,
  maxAccel: ACCEL,
  maxJerk: JERK,
  home: ZERO,
});

/** Every preset, the default first. */
export const PRESETS: readonly ArmModel[] = Object.freeze([PAPER, PAPER_PEN_HOLDER]);

/** Stable ids for the presets (for URLs, selects and saved settings). */
export const PRESET_IDS = Object.freeze({ paper: PAPER, 'paper-pen-holder': PAPER_PEN_HOLDER } as const);

export type PresetId = keyof typeof PRESET_IDS;

/** The preset with this id ("paper", "paper-pen-holder") or this name, or undefined. */
export function armById(idOrName: string): ArmModel | undefined {
  if (Object.hasOwn(PRESET_IDS, idOrName)) return PRESET_IDS[idOrName as PresetId];
  return PRESETS.find((a) => a.name === idOrName);
}
