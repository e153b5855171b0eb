/**
 * The one small interface every link to an arm implements: the simulated arm, Web Serial to a
 * real Arduino, and the Virtual Arduino (the real firmware in avr8js). The page drives a
 * Connection and never knows which one it has.
 *
 * Angles are joint angles in radians (the kinematic theta, not servo angles); conversion to the
 * wire's 0.01 degree units and to servo pulses happens behind the interface.
 */
import type { ArmModel, JointVector } from '../arm/model';
import type { Banner, JointCalibration, JointCalibrationData, StatusReport } from '../protocol';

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
  /**
   * False while the servos are off (limp: setServosEnabled(false), or the board's own word in its
   * status reports); absent where the link cannot switch them.
   */
  readonly servosEnabled?: boolean;
  /**
   * True when the calibration in use differs from the stored one (written or restored to the
   * defaults and not saved since); absent where the link has no calibration.
   */
  readonly calibrationUnsaved?: boolean;
}

/**
 * The output calibration of a link whose servos are calibrated (docs/protocol.md 5.4: `$C`, `$S`,
 * `$R`). Each call rejects with an Error in the page's words when the link refuses it.
 */
export interface CalibrationAccess {
  /** The three joints' calibration as the device has it now. */
  read(): Promise<readonly JointCalibrationData[]>;
  /** Sets one joint's calibration (not stored until save()). */
  write(joint: 1 | 2 | 3, c: JointCalibration): Promise<void>;
  /** Stores the calibration in use (EEPROM): it is restored at every start. */
  save(): Promise<void>;
  /** Puts the defaults back in use (not stored until save()). */
  restore(): Promise<void>;
}

/** Line counts of a serial link's session (see src/link/session.ts, SessionStats). */
export interface SerialLineStats {
  readonly linesSent: number;
  readonly rejected: number;
  readonly resent: number;
  readonly corrupt: number;
}

/** Why a serial link's last open failed when the board answered, but not as this page's firmware. */
export interface SerialOpenFailure {
  /** 'no-banner' (with what was heard) or 'protocol' (with the board's banner). */
  readonly kind: string;
  readonly detail: { readonly banner?: Banner; readonly heard?: readonly string[] };
}

/**
 * What a link to a board over a byte line (Web Serial, the Virtual Arduino) tells the serial
 * panels and the console beyond LinkStatus: the protocol's sizes, counts and traffic, Reset board.
 */
export interface SerialDetails {
  /** The board's last status report, or null. */
  readonly lastReport: StatusReport | null;
  /** The board's setpoint queue size (its banner's `queue=`). */
  readonly queueSize: number;
  /** The board's receive buffer size (its banner's `rx=`). */
  readonly rxBytes: number;
  /** Bytes of sent lines not yet answered. */
  readonly unansweredBytes: number;
  readonly stats: SerialLineStats | null;
  readonly openFailure: SerialOpenFailure | null;
  /** Whether Reset board can work on this link. */
  readonly canReset: boolean;
  resetBoard(): Promise<void>;
  /** Every line on the wire, both ways; returns the unsubscribe function. */
  onTraffic(listener: (dir: 'in' | 'out', text: string) => void): () => void;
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

  /**
   * Servos on or off (off: limp, no pulses, the queue dropped, so a hand can move the arm); the
   * new state shows in LinkStatus.servosEnabled. Absent where the link cannot switch them.
   */
  setServosEnabled?(on: boolean): Promise<void>;
  /** The servos' calibration, where the link has one (see CalibrationAccess). */
  readonly calibration?: CalibrationAccess;
  /** Sizes, counts, traffic and Reset board of a link to a board over a byte line. */
  readonly serial?: SerialDetails;

  /**
   * Send one raw protocol line and collect its reply lines: for the serial console only (the
   * person types the protocol). Everything else the page sends goes through a typed method.
   */
  readonly raw?: (line: string) => Promise<readonly string[]>;
}
