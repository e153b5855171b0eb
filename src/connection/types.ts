/**
 * The one small interface every link to an arm implements: the simulated arm, Web Serial to a
 * real Arduino, and the Virtual Arduino (the real firmware in avr8js). The page drives a
 * Connection and never knows which one it has.
 *
 * Angles are joint angles in radians (the kinematic theta, not servo angles); conversion to the
 * wire's 0.01 degree units and to servo pulses happens behind the interface.
 */
import type { ArmModel, JointVector } from '../arm/model';

export type PenState = 'up' | 'down';

/** One timed setpoint of a stream: where the joints should be, and the pen. */
export interface Setpoint {
  readonly q: JointVector;
  readonly pen: PenState;
}

/**
 * A planned move as the firmware will execute it: setpoints at a fixed period, the first at t = 0.
 * setpoints[i] is the target at time i * periodS.
 */
export interface MotionPlan {
  readonly periodS: number;
  readonly setpoints: readonly Setpoint[];
}

export type LinkState =
  | 'disconnected' // nothing open
  | 'connecting' // opening, waiting for the boot banner
  | 'idle' // ready, not moving
  | 'moving' // executing a move or a stream
  | 'hold' // feed hold: paused, resumable
  | 'stopped' // e-stop latched: nothing moves until clearFault()
  | 'fault'; // a latched fault (watchdog, limit, reset): see message

/**
 * What every link says while its E-STOP is latched (LinkStatus.message in state 'stopped'), and
 * what a job the E-STOP ended says (src/app/job.ts): one sentence, so the page's alert bar, the
 * scripting API's estop event and the rejection of the call it stopped use the same words. The
 * button that clears it is the page's “Clear e-stop”.
 */
export const ESTOP_MESSAGE = 'E-STOP: the arm holds still until the e-stop is cleared.';

export interface FirmwareInfo {
  readonly name: string;
  readonly version: string;
  readonly protocol: number;
  readonly capabilities: readonly string[];
}

export interface LinkStatus {
  readonly state: LinkState;
  /** What the arm is being told to do now (radians), or null when unknown. */
  readonly commanded: JointVector | null;
  /** Where the arm is measured to be (potentiometer feedback or the simulation), or null. */
  readonly measured: JointVector | null;
  readonly pen: PenState;
  /** Free setpoint slots in the device's queue, when the link reports it. */
  readonly queueFree: number | null;
  readonly firmware: FirmwareInfo | null;
  /** The last thing the user should know (an error, a warning), in plain words. */
  readonly message: string | null;
}

export interface RunProgress {
  /** Setpoints acknowledged by the device. */
  readonly sent: number;
  /** Setpoints executed (by time), of total. */
  readonly done: number;
  readonly total: number;
}

export interface RunResult {
  readonly completed: boolean;
  /** Why it did not complete (stopped, unplugged, board reset, ...), when it did not. */
  readonly reason: string | null;
  readonly stats: { readonly linesSent: number; readonly rejected: number; readonly resent: number };
}

export interface RunOptions {
  readonly signal?: AbortSignal;
  readonly onProgress?: (p: RunProgress) => void;
}

export interface Connection {
  /** Which kind of link this is, for the menu and messages. */
  readonly kind: 'simulated' | 'webserial' | 'virtual-arduino';
  readonly label: string;

  /** Open the link; resolves when the device is ready (banner seen), rejects with a clear Error. */
  open(): Promise<void>;
  /** Close the link in order; safe to call twice. */
  close(): Promise<void>;

  /**
   * The arm model the page plans for (a preset or a custom arm): every link refuses commands
   * outside its joint limits from then on (a device may refuse more, by its own limits). The
   * joints stay where they are.
   */
  setArm(arm: ArmModel): void;

  /** Move to q now, slew-limited by the device. */
  moveTo(q: JointVector): Promise<void>;
  setPen(pen: PenState): Promise<void>;
  /** Execute a plan in real time; resolves when it has finished, stopped or failed. */
  run(plan: MotionPlan, options?: RunOptions): Promise<RunResult>;

  /** E-stop: hold position now and latch until clearFault(). Never throws. */
  stop(): void;
  /** Feed hold and resume. */
  hold(): void;
  resume(): void;
  clearFault(): Promise<void>;

  status(): LinkStatus;
  /** Called on every status change; returns the unsubscribe function. */
  subscribe(listener: (status: LinkStatus) => void): () => void;

  /** Send one raw protocol line and collect its reply lines (serial consoles only). */
  readonly raw?: (line: string) => Promise<readonly string[]>;
}
