/**
 * Arm3R's scripting API: `window.arm3r`, on every page of Arm3R (production build included).
 * The page serves this file at /arm3r-api.d.ts; copy it next to your test or script, or import it:
 *
 *   import type { Arm3r } from './arm3r-api';
 *   const s = await page.evaluate(() => window.arm3r.moveTo({ x: 12, y: 10, phi: 90 }));
 *
 * Units are the page's: positions in cm, angles in degrees, times in seconds.
 *
 * Every call that moves the arm returns a promise that resolves, with the arm's state, when the arm
 * has done it, and rejects with an Error whose message is the one the page shows (unreachable,
 * outside the joint limits, too fast for a servo, E-STOP, not connected). Calls are run one after
 * the other in the order they are made (a call waits for the one before it), except estop() and
 * disconnect(), which act at once. A bad argument rejects with a message naming it and saying
 * what is allowed.
 *
 * A real arm moves only after a person asked for it: on the USB cable ('webserial') connect(), and
 * a script's first move on a link it did not open itself, must be made right after a click or key
 * press in the page, or typed in the browser's console (Playwright's page.evaluate counts as one);
 * otherwise they reject, saying so, and nothing is opened or sent. The simulated arm and the
 * Virtual Arduino need no gesture.
 *
 * Documented in docs/api.md. Version 1: names and shapes here only grow (new optional fields,
 * new calls); a change that breaks a script gets a new major version.
 */

/** How the page talks to the arm: the connection menu's entries. */
export type ConnectionKind = 'simulated' | 'webserial' | 'virtual-arduino';

/** What the link is doing. */
export type LinkState = 'disconnected' | 'connecting' | 'idle' | 'moving' | 'hold' | 'stopped' | 'fault';

/** The trajectory profile of a move. */
export type Profile = 'cubic' | 'quintic' | 'lspb' | 'jerk';

/** Which elbow solution of the inverse kinematics: the one nearest the arm's pose, or a branch. */
export type Elbow = 'nearest' | 'up' | 'down';

/** 'arm3r' (capitals, digits, some punctuation) or 'hershey' (Hershey Simplex: all printable ASCII); accented letters (é, ü, ñ, å, ç, ...) in both. */
export type Font = 'arm3r' | 'hershey';

export type PenState = 'up' | 'down';

/** A pen pose: x, y in cm, phi (the pen's orientation, θ1 + θ2 + θ3) in degrees. */
export interface Pose {
  readonly x: number;
  readonly y: number;
  readonly phi: number;
}

/** Joint angles θ1, θ2, θ3 in degrees. */
export type Joints = readonly [number, number, number];

/** How a move is timed: its profile (default quintic) and duration in s (default 'auto': as fast as the servos allow). */
export interface Timing {
  readonly profile?: Profile;
  readonly duration?: number | 'auto';
}

export interface MoveOptions extends Timing {
  /** Default 'nearest'. A chosen branch is honoured or refused with why, never swapped. */
  readonly elbow?: Elbow;
}

export interface ViaOptions extends MoveOptions {
  /** Blend between the points in joint space (default) or along straight lines. */
  readonly space?: 'joint' | 'cartesian';
}

export interface WriteOptions {
  /** Centre of the line of text, cm (default 0, 17: the page's writing area). */
  readonly x?: number;
  readonly y?: number;
  /** Letter height, cm (default 2). */
  readonly height?: number;
  /** Default 'arm3r'. */
  readonly font?: Font;
}

/** A program's steps: what the Program panel records and `arm3r run` reads (page units). */
export type Step =
  | ({ readonly kind: 'move'; readonly pose: Pose } & MoveOptions)
  | ({ readonly kind: 'line'; readonly pose: Pose } & MoveOptions)
  | ({ readonly kind: 'joints'; readonly q: Joints } & Timing)
  | ({ readonly kind: 'via'; readonly points: readonly Pose[] } & ViaOptions)
  | { readonly kind: 'pen'; readonly pen: PenState }
  | { readonly kind: 'wait'; readonly seconds: number }
  | ({ readonly kind: 'write'; readonly text: string } & WriteOptions)
  | ({ readonly kind: 'home' } & Timing);

/** A program, as a JSON file holds it (version 1 of the format). */
export interface Program {
  readonly arm3r: 'program';
  readonly version: 1;
  /** At most 80 characters. */
  readonly name?: string;
  /** At most 500 steps. */
  readonly steps: readonly Step[];
}

/** The job running (or the last one): a move, the writing, a program's step. */
export interface JobState {
  /** What it is, in the page's words: "Move to (12, 10, 90°)". */
  readonly label: string;
  readonly kind: string;
  readonly phase: 'running' | 'held' | 'aborting' | 'done' | 'aborted' | 'failed' | 'stopped';
  /** Setpoints executed, of total (a pen change counts 1). */
  readonly done: number;
  readonly total: number;
  /** done / total, 0..1. */
  readonly fraction: number;
  /** Why it did not finish, else null. */
  readonly message: string | null;
}

export interface ConnectionState {
  /** The connection chosen, or null before any. */
  readonly kind: ConnectionKind | null;
  readonly label: string;
  readonly state: LinkState;
  /** The last thing the link said (an error, a warning), or null. */
  readonly message: string | null;
}

export interface ArmInfo {
  readonly name: string;
  /** Link lengths a1, a2, a3, cm. */
  readonly links: readonly [number, number, number];
  /** Each joint's range [min, max], degrees. */
  readonly limits: readonly [readonly [number, number], readonly [number, number], readonly [number, number]];
  readonly home: Joints;
}

/** The arm as the page shows it (a snapshot: read `arm3r.state` again for a fresh one). */
export interface State {
  readonly connection: ConnectionState;
  /** Where the arm is (measured: the simulation, or the board's potentiometers), degrees. */
  readonly joints: Joints;
  /** The pen pose of `joints` (forward kinematics). */
  readonly pose: Pose;
  /** What the arm is told now, degrees, or null when unknown. */
  readonly commanded: Joints | null;
  readonly pen: PenState;
  /** The E-STOP is latched: nothing moves until clear(). */
  readonly estop: boolean;
  readonly job: JobState | null;
  readonly arm: ArmInfo;
}

/** One step as planned (plain data). */
export interface PlannedStep {
  /** 0-based. */
  readonly index: number;
  readonly label: string;
  readonly kind: Step['kind'];
  readonly durationS: number;
  /** Where the step ends. */
  readonly endJoints: Joints;
  readonly endPose: Pose;
  readonly endPen: PenState;
  /** For a planned move with `trajectory: true`: its samples (t in s, joints in degrees). */
  readonly trajectory?: { readonly t: readonly number[]; readonly joints: readonly Joints[] };
}

/** The answer of plan(): the whole thing planned and checked, or the first step the arm cannot do. */
export type Plan =
  | {
      readonly ok: true;
      readonly durationS: number;
      readonly steps: readonly PlannedStep[];
      readonly endJoints: Joints;
      readonly endPose: Pose;
    }
  | {
      readonly ok: false;
      /** The step (1-based) that cannot be done. */
      readonly step: number;
      /** What the page would say of it (for a program: with "step n (...)" in front). */
      readonly message: string;
    };

export interface PlanOptions {
  /**
   * Plan from these joints (degrees, each within its joint's range, else a bad argument naming
   * `from`) instead of where the arm is told to be.
   */
  readonly from?: Joints;
  /** Include each move's samples (t, joints). */
  readonly trajectory?: boolean;
}

/** What on(event, fn) calls fn with. */
export interface Events {
  /** The connection or its state changed. */
  readonly connection: ConnectionState;
  /** The arm moved (at most once per frame the page draws). */
  readonly motion: { readonly joints: Joints; readonly commanded: Joints | null; readonly pose: Pose };
  /** The running job's progress or phase changed. */
  readonly progress: JobState;
  /** The E-STOP latched (on: true) or was cleared (on: false). */
  readonly estop: { readonly on: boolean; readonly message: string | null };
}

export type EventName = keyof Events;

export interface Arm3r {
  /** This API's version, semver ("1.0.0"). */
  readonly version: string;
  /** The connections this page offers, and why one cannot be used here (null when it can). */
  readonly connections: readonly {
    readonly kind: ConnectionKind;
    readonly label: string;
    readonly unavailable: string | null;
  }[];
  /** A fresh snapshot of the arm. */
  readonly state: State;

  /**
   * Open a connection (closing the one in use); resolves when the arm is ready. 'webserial' needs
   * a person's gesture (see above); its port chooser waits at most 60 s. A connect still opening
   * gives way to a later connect(), disconnect() or estop(), and rejects saying so.
   */
  connect(kind: ConnectionKind): Promise<State>;
  /**
   * Close the connection, at once: the move running ends (the setpoints queued on the board are
   * cancelled and the arm stops where it is, a writing job lifts the pen, then the port closes) and
   * rejects; calls made before this one that have not started reject without running.
   */
  disconnect(): Promise<State>;
  /** Calls fn on every event of that kind; returns the function that stops it. At most 100 per event. */
  on<E extends EventName>(event: E, fn: (e: Events[E]) => void): () => void;

  /** A joint-space move to a pen pose. */
  moveTo(pose: Pose, options?: MoveOptions): Promise<State>;
  /** A joint-space move to joint angles (degrees). */
  moveJoints(q: Joints, options?: Timing): Promise<State>;
  /** A straight line of the pen to a pose. */
  line(pose: Pose, options?: MoveOptions): Promise<State>;
  /** A path through via points (the last is the goal). At most 50 points. */
  via(points: readonly Pose[], options?: ViaOptions): Promise<State>;
  pen(pen: PenState): Promise<State>;
  /** Write text with the pen (at most 200 characters); the pen is lifted at the end. */
  write(text: string, options?: WriteOptions): Promise<State>;
  /** Hold still for `seconds` (0 to 300), where the call before told the arm to be. */
  wait(seconds: number): Promise<State>;
  /** Back to the arm's home pose. */
  home(options?: Timing): Promise<State>;
  /**
   * E-STOP now: the arm holds still and stays stopped until clear(). The call running rejects,
   * and so do the calls made before this one that have not started, without running.
   */
  estop(): Promise<State>;
  /** Clear the E-STOP (or a board's latched fault). */
  clear(): Promise<State>;

  /** Plan a step or a program without moving anything. Resolves with the plan or why not; rejects on bad input. */
  plan(what: Step | Program, options?: PlanOptions): Promise<Plan>;
  /** Check a whole program (nothing moves unless all of it can be done), then run it. */
  runProgram(program: Program | string): Promise<State>;
}

declare global {
  interface Window {
    readonly arm3r: Arm3r;
  }
}
