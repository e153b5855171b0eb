/**
 * The simulated arm: a Connection that behaves like the real servos, so the page is fully usable
 * with no hardware. It is the page's default link.
 *
 * Each joint follows its commanded angle like a hobby servo's position loop: a first-order lag
 * (time constant `lagS`, default 40 ms) whose speed is capped by the arm's `maxSpeed` and whose
 * change of speed is capped by `maxAccel` (braking in time so it does not overshoot). A plan's
 * setpoints are executed in real time, linearly interpolated between samples, as the firmware
 * does; hold freezes the plan's clock, stop latches until clearFault().
 *
 * Like the firmware it refuses what the arm must not do: a command outside the joint limits (more
 * than 1e-6 rad out) or not finite is refused with a message naming the joint and the range; within
 * 1e-6 rad it is clamped.
 *
 * Time comes from an injectable Clock (src/clock.ts, milliseconds), so tests run the simulation
 * instantly on simulated time (test-support/clock.ts, `manualClock()`).
 */
import type { ArmModel, JointVector } from '../arm/model';
import { limitMessage, withinRange } from '../arm/limits';
import { every, realClock, type Clock } from '../clock';
import { DEFAULT_CALIBRATION, setJointCalibration, type JointCalibrationData } from '../protocol';
import type {
  CalibrationAccess,
  Connection,
  FirmwareInfo,
  LinkStatus,
  MotionPlan,
  PenState,
  RunOptions,
  RunResult,
} from './types';
import { ESTOP_MESSAGE } from './types';

export interface SimulatedArmOptions {
  arm: ArmModel;
  clock?: Clock;
  /** Simulation step in ms (default 10). */
  tickMs?: number;
  /** Servo lag time constant in s (default 0.04). */
  lagS?: number;
  /** Where the joints start (default arm.home). */
  initial?: JointVector;
}

const FIRMWARE: FirmwareInfo = {
  name: 'Arm3R simulated arm',
  version: '1.0',
  protocol: 1,
  capabilities: ['pen', 'feedback', 'stream'],
};

/** Joint angles within this of the commanded count as arrived (0.05 deg). */
const SETTLED_RAD = (0.05 * Math.PI) / 180;
/** A run waits at most this long after its last setpoint for the joints to settle. */
const SETTLE_TIMEOUT_MS = 1500;

interface ActiveRun {
  plan: MotionPlan;
  /** Plan time elapsed, in ms (frozen while held). */
  elapsedMs: number;
  endedAtMs: number | null;
  options: RunOptions;
  resolve: (r: RunResult) => void;
  onAbort: (() => void) | null;
}

const SERVOS_OFF = 'the servos are off (relaxed): turn them on before moving';

const defaultCalibration = (): JointCalibrationData[] =>
  DEFAULT_CALIBRATION.map((c, j) => ({
    joint: (j + 1) as 1 | 2 | 3,
    offset: c.offset,
    dir: c.dir,
    uspd: c.uspd,
    center: c.center,
  }));

export class SimulatedArm implements Connection {
  readonly kind = 'simulated' as const;
  readonly label = 'Simulated arm';

  private arm: ArmModel;
  private readonly clock: Clock;
  private readonly tickMs: number;
  private readonly lagS: number;
  private state: LinkStatus['state'] = 'disconnected';
  private measured: number[];
  private velocity = [0, 0, 0];
  private commanded: number[];
  private pen: PenState = 'up';
  private message: string | null = null;
  private run_: ActiveRun | null = null;
  private stopTicks: (() => void) | null = null;
  private lastTick = 0;
  private readonly listeners = new Set<(s: LinkStatus) => void>();
  private snapshot: LinkStatus | null = null;
  /** Servos on; off (setServosEnabled(false)) the joints are limp and no move is taken. */
  private servosOn = true;
  /** The calibration in use and the stored one, in wire units, as a board keeps them. */
  private calibrationNow: JointCalibrationData[] = defaultCalibration();
  private calibrationStored: JointCalibrationData[] = defaultCalibration();

  constructor(options: SimulatedArmOptions) {
    this.arm = options.arm;
    this.clock = options.clock ?? realClock;
    this.tickMs = options.tickMs ?? 10;
    this.lagS = options.lagS ?? 0.04;
    const q0 = options.initial ?? options.arm.home;
    this.measured = [...q0];
    this.commanded = [...q0];
  }

  /** Change the arm model (limits, speeds) the simulation obeys; the joints stay where they are. */
  setArm(arm: ArmModel): void {
    this.arm = arm;
  }

  async open(): Promise<void> {
    if (this.state !== 'disconnected') return;
    this.state = 'idle';
    this.message = null;
    this.emit();
  }

  async close(): Promise<void> {
    if (this.state === 'disconnected') return;
    this.finishRun(false, 'the link was closed');
    this.stopTimer();
    this.velocity = [0, 0, 0];
    this.state = 'disconnected';
    this.emit();
  }

  async moveTo(q: JointVector): Promise<void> {
    this.requireReady();
    const checked = this.check(q, 'target');
    if (typeof checked === 'string') {
      this.message = checked;
      this.emit();
      throw new Error(checked);
    }
    this.finishRun(false, 'replaced by a new move');
    this.commanded = checked;
    this.state = 'moving';
    this.message = null;
    this.startTimer();
    this.emit();
  }

  /**
   * Servos off: the run ends, the command stays where the joints are and nothing moves them (no
   * hand moves a simulated arm); moves are refused until they are on again, which starts them
   * where the joints are, as the firmware's soft start does.
   */
  async setServosEnabled(on: boolean): Promise<void> {
    if (this.state === 'disconnected') throw new Error('the simulated arm is not connected');
    if (on === this.servosOn) return;
    if (!on) {
      this.finishRun(false, 'the servos were switched off');
      this.velocity = [0, 0, 0];
      this.stopTimer();
      if (this.state === 'moving' || this.state === 'hold') this.state = 'idle';
    }
    this.commanded = [...this.measured];
    this.servosOn = on;
    this.emit();
  }

  /** The calibration a board would keep: in memory, its stored copy standing for the EEPROM. */
  readonly calibration: CalibrationAccess = {
    read: async () => {
      if (this.state === 'disconnected') throw new Error('the simulated arm is not connected');
      return this.calibrationNow.map((c) => ({ ...c }));
    },
    write: async (joint, c) => {
      if (this.state === 'disconnected') throw new Error('the simulated arm is not connected');
      if (this.state === 'moving' || this.state === 'hold')
        throw new Error('The calibration cannot change while the arm moves: wait until it is idle.');
      // The same checks as the line a board would get (src/protocol's builder).
      const [, offset, dir, uspd, center] = setJointCalibration(joint, c).args;
      this.calibrationNow[joint - 1] = {
        joint,
        offset: offset!,
        dir: dir as 1 | -1,
        uspd: uspd!,
        center: center!,
      };
      this.emit();
    },
    save: async () => {
      if (this.state === 'disconnected') throw new Error('the simulated arm is not connected');
      this.calibrationStored = this.calibrationNow.map((c) => ({ ...c }));
      this.emit();
    },
    restore: async () => {
      if (this.state === 'disconnected') throw new Error('the simulated arm is not connected');
      this.calibrationNow = defaultCalibration();
      this.emit();
    },
  };

  async setPen(pen: PenState): Promise<void> {
    this.requireReady();
    this.pen = pen;
    this.emit();
  }

  run(plan: MotionPlan, options: RunOptions = {}): Promise<RunResult> {
    const fail = (reason: string): Promise<RunResult> => {
      this.message = reason;
      this.emit();
      return Promise.resolve({ completed: false, reason, stats: { linesSent: 0, rejected: 1, resent: 0 } });
    };
    if (this.state === 'disconnected') return fail('the simulated arm is not connected');
    if (this.state === 'stopped') return fail('the e-stop is latched: clear it before moving');
    if (!this.servosOn) return fail(SERVOS_OFF);
    if (!(plan.periodS > 0) || !Number.isFinite(plan.periodS))
      return fail(`the plan's period must be a positive number of seconds, got ${plan.periodS}`);
    if (plan.setpoints.length === 0) return fail('the plan has no setpoints');
    for (const [i, sp] of plan.setpoints.entries()) {
      const c = this.check(sp.q, `setpoint ${i}`);
      if (typeof c === 'string') return fail(c);
    }
    if (options.signal?.aborted) return fail('the move was cancelled before it started');
    this.finishRun(false, 'replaced by a new move');
    return new Promise<RunResult>((resolve) => {
      const active: ActiveRun = { plan, elapsedMs: 0, endedAtMs: null, options, resolve, onAbort: null };
      if (options.signal) {
        const onAbort = () => {
          if (this.run_ === active) {
            this.commanded = [...this.measured];
            this.finishRun(false, 'cancelled');
            this.emit();
          }
        };
        active.onAbort = () => options.signal?.removeEventListener('abort', onAbort);
        options.signal.addEventListener('abort', onAbort);
      }
      this.run_ = active;
      this.state = 'moving';
      this.message = null;
      this.applySetpoint(active);
      this.startTimer();
      this.emit();
    });
  }

  stop(): void {
    if (this.state === 'disconnected') return;
    this.commanded = [...this.measured];
    this.velocity = [0, 0, 0];
    this.finishRun(false, 'stopped (e-stop)');
    this.state = 'stopped';
    this.message = ESTOP_MESSAGE;
    this.emit();
  }

  hold(): void {
    if (this.state !== 'moving') return;
    this.state = 'hold';
    this.emit();
  }

  resume(): void {
    if (this.state !== 'hold') return;
    this.state = 'moving';
    this.startTimer();
    this.emit();
  }

  async clearFault(): Promise<void> {
    if (this.state !== 'stopped' && this.state !== 'fault') return;
    this.state = 'idle';
    this.message = null;
    this.emit();
  }

  status(): LinkStatus {
    if (!this.snapshot) {
      this.snapshot = {
        state: this.state,
        commanded: this.state === 'disconnected' ? null : (this.commanded.slice() as unknown as JointVector),
        measured: this.state === 'disconnected' ? null : (this.measured.slice() as unknown as JointVector),
        pen: this.pen,
        queueFree: null,
        firmware: this.state === 'disconnected' ? null : FIRMWARE,
        message: this.message,
        ...(this.state === 'disconnected'
          ? {}
          : {
              servosEnabled: this.servosOn,
              calibrationUnsaved: this.calibrationNow.some(
                (c, j) => JSON.stringify(c) !== JSON.stringify(this.calibrationStored[j]),
              ),
            }),
      };
    }
    return this.snapshot;
  }

  subscribe(listener: (status: LinkStatus) => void): () => void {
    this.listeners.add(listener);
    return () => {
      this.listeners.delete(listener);
    };
  }

  // --- internals ---

  private requireReady(): void {
    if (this.state === 'disconnected') throw new Error('the simulated arm is not connected');
    if (this.state === 'stopped') throw new Error('the e-stop is latched: clear it before moving');
    if (!this.servosOn) throw new Error(SERVOS_OFF);
  }

  /** The command clamped into the limits, or a message saying which joint is out and by how much. */
  private check(q: JointVector, what: string): number[] | string {
    if (!Array.isArray(q) || q.length !== 3) return `${what} must have 3 joint angles`;
    const out: number[] = [];
    for (let j = 0; j < 3; j++) {
      const v = q[j]!;
      const [min, max] = this.arm.limits[j]!;
      if (!Number.isFinite(v)) return `${what}: joint ${j + 1} must be a finite angle, got ${v}`;
      if (!withinRange(v, min, max)) return limitMessage(this.arm, what, j, v);
      out.push(Math.min(max, Math.max(min, v)));
    }
    return out;
  }

  private startTimer(): void {
    if (this.stopTicks !== null) return;
    this.lastTick = this.clock.now();
    this.stopTicks = every(this.clock, this.tickMs, () => this.tick());
  }

  private stopTimer(): void {
    this.stopTicks?.();
    this.stopTicks = null;
  }

  private applySetpoint(r: ActiveRun): void {
    const { setpoints, periodS } = r.plan;
    const f = r.elapsedMs / 1000 / periodS;
    const i = Math.min(setpoints.length - 1, Math.floor(f));
    const a = setpoints[i]!;
    const b = setpoints[Math.min(setpoints.length - 1, i + 1)]!;
    const u = Math.min(1, f - i);
    this.commanded = [0, 1, 2].map((j) => a.q[j]! + (b.q[j]! - a.q[j]!) * u);
    this.pen = a.pen;
    r.options.onProgress?.({
      sent: setpoints.length,
      done: Math.min(setpoints.length, i + 1),
      total: setpoints.length,
    });
  }

  private tick(): void {
    const now = this.clock.now();
    const dt = Math.min(0.1, Math.max(0, (now - this.lastTick) / 1000));
    this.lastTick = now;
    const r = this.run_;
    if (r && this.state === 'moving') {
      r.elapsedMs += dt * 1000;
      this.applySetpoint(r);
    }
    // Servo position loop: lag, capped speed, capped acceleration, braking in time.
    let settled = true;
    for (let j = 0; j < 3; j++) {
      const err = this.commanded[j]! - this.measured[j]!;
      const vmax = this.arm.maxSpeed[j]!;
      const amax = this.arm.maxAccel[j]!;
      let v = err / this.lagS;
      const brake = Math.sqrt(2 * amax * Math.abs(err));
      v = Math.max(-Math.min(vmax, brake), Math.min(Math.min(vmax, brake), v));
      const dv = Math.max(-amax * dt, Math.min(amax * dt, v - this.velocity[j]!));
      v = this.velocity[j]! + dv;
      let m = this.measured[j]! + v * dt;
      // Never step past the command.
      if ((err > 0 && m > this.commanded[j]!) || (err < 0 && m < this.commanded[j]!)) {
        m = this.commanded[j]!;
        v = 0;
      }
      this.measured[j] = m;
      this.velocity[j] = v;
      if (Math.abs(this.commanded[j]! - m) > SETTLED_RAD || Math.abs(v) > 1e-3) settled = false;
    }
    if (r && this.state === 'moving') {
      const total = (r.plan.setpoints.length - 1) * r.plan.periodS * 1000;
      if (r.elapsedMs >= total) {
        if (r.endedAtMs === null) r.endedAtMs = now;
        if (settled || now - r.endedAtMs >= SETTLE_TIMEOUT_MS) this.finishRun(true, null);
      }
    }
    if (!this.run_ && settled && this.state === 'moving') {
      this.state = 'idle';
    }
    if (!this.run_ && settled && this.state !== 'hold') {
      this.measured = [...this.commanded];
      this.velocity = [0, 0, 0];
      this.stopTimer();
    }
    this.emit();
  }

  private finishRun(completed: boolean, reason: string | null): void {
    const r = this.run_;
    if (!r) return;
    this.run_ = null;
    r.onAbort?.();
    if (this.state === 'moving' || this.state === 'hold') this.state = completed ? 'idle' : 'moving';
    if (!completed && this.state === 'moving') this.startTimer();
    r.resolve({
      completed,
      reason,
      stats: { linesSent: r.plan.setpoints.length, rejected: 0, resent: 0 },
    });
  }

  private emit(): void {
    this.snapshot = null;
    const s = this.status();
    for (const l of [...this.listeners]) l(s);
  }
}
