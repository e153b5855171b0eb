/**
 * The trace of the jobs, recorded once (the App owns one recorder): the pen path the arm followed
 * (from the link's measured joints) and the ink, where the pen was down, as two traces:
 *
 * - commanded: the setpoints the device executed (the run's progress says how many), through the
 *   forward kinematics. This is the smooth line the arm was told to draw, at the plan's rate
 *   (50 Hz), whatever the link reports: a real or virtual board reports its position at 5 Hz
 *   only, and the ink drawn from those reports turned a "0" into a heptagon.
 * - measured: the positions the link reported with the pen down (the potentiometers of a board,
 *   the servo model of the simulated arm), as often as it reports them.
 *
 * Plain data and arithmetic (no DOM): cm in the arm's base frame.
 */
import type { ArmModel, JointVector } from '../arm/model';
import { forwardInto } from '../kinematics';
import type { MotionPlan, PenState } from '../connection/types';
import type { PathPoint } from './plan';

/** Where the pen was down: separate polylines (cm). */
export type InkRuns = readonly (readonly PathPoint[])[];

export interface Ink {
  /** The setpoints the device executed with the pen down: the smooth trace. */
  readonly commanded: InkRuns;
  /** The positions the link measured with the pen down. */
  readonly measured: InkRuns;
}

export const NO_INK: Ink = Object.freeze({ commanded: [], measured: [] });

/** Points of the followed path kept per job (the oldest are kept, the rest dropped). */
export const MAX_PATH_POINTS = 6000;
/** Points of each ink trace kept (a long drawing keeps its first 200 000 points). */
export const MAX_INK_POINTS = 200_000;
/** Points closer than this to the previous one are not added (cm). */
const MIN_STEP_CM = 1e-4;

/** What the recorder needs of a link status. */
export interface TraceSample {
  readonly measured: JointVector | null;
  readonly pen: PenState;
}

class Runs {
  runs: PathPoint[][] = [];
  points = 0;
  private open = false;

  /** Adds a point to the open run (starting one when the pen just went down). */
  add(x: number, y: number): boolean {
    if (this.points >= MAX_INK_POINTS) return false;
    if (!this.open) {
      this.runs.push([]);
      this.open = true;
    }
    const run = this.runs[this.runs.length - 1]!;
    const last = run[run.length - 1];
    if (last && Math.abs(last.x - x) <= MIN_STEP_CM && Math.abs(last.y - y) <= MIN_STEP_CM) return false;
    run.push({ x, y });
    this.points++;
    return true;
  }

  /** The pen went up: the next point starts a new run. */
  lift(): void {
    this.open = false;
  }

  /** The runs as they are: only the last can still grow, so it alone is copied. */
  snapshot(): PathPoint[][] {
    const n = this.runs.length;
    return this.runs.map((r, i) => (i === n - 1 ? r.slice() : r));
  }

  clear(): void {
    this.runs = [];
    this.points = 0;
    this.open = false;
  }
}

export class TraceRecorder {
  private arm: ArmModel;
  private readonly fk = new Float64Array(3);
  private path_: PathPoint[] = [];
  private readonly commanded = new Runs();
  private readonly measured = new Runs();
  private plan: MotionPlan | null = null;
  /** Setpoints of the plan already added to the commanded ink. */
  private added = 0;
  private pathDirty = false;
  private inkDirty = false;

  constructor(arm: ArmModel) {
    this.arm = arm;
  }

  /** A new arm model: nothing drawn with the old one is kept. */
  setArm(arm: ArmModel): void {
    this.arm = arm;
    this.clearInk();
    this.path_ = [];
    this.pathDirty = true;
  }

  /**
   * A job starts: a new followed path (unless it continues the previous job's, as a joint slider
   * does while dragged), and a new ink trace when asked (writing). `plan` is the stream the
   * commanded ink is taken from (null for a slew or pen job).
   */
  startJob(plan: MotionPlan | null, options: { freshInk?: boolean; continuePath?: boolean } = {}): void {
    this.plan = plan;
    this.added = 0;
    this.commanded.lift();
    this.measured.lift();
    if (options.freshInk) this.clearInk();
    if (!options.continuePath) {
      this.path_ = [];
      this.pathDirty = true;
    }
  }

  /** The device has executed `done` setpoints of the job's stream: their ink is added. */
  progress(done: number): void {
    const plan = this.plan;
    if (!plan) return;
    const n = Math.min(done, plan.setpoints.length);
    for (; this.added < n; this.added++) {
      const sp = plan.setpoints[this.added]!;
      if (sp.pen !== 'down') {
        this.commanded.lift();
        continue;
      }
      forwardInto(this.arm, sp.q, this.fk);
      if (this.commanded.add(this.fk[0]!, this.fk[1]!)) this.inkDirty = true;
    }
  }

  /** The job ended: later setpoints (an abort, a stop) were never executed. */
  endJob(): void {
    this.plan = null;
    this.commanded.lift();
  }

  /** A link status: the followed path while a job runs (`moving`), the measured ink while the pen is down. */
  sample(s: TraceSample, moving: boolean): void {
    if (!s.measured) return;
    if (!moving && s.pen !== 'down') {
      this.measured.lift();
      return;
    }
    forwardInto(this.arm, s.measured, this.fk);
    const x = this.fk[0]!,
      y = this.fk[1]!;
    if (moving) {
      const last = this.path_[this.path_.length - 1];
      const far = !last || Math.abs(last.x - x) > MIN_STEP_CM || Math.abs(last.y - y) > MIN_STEP_CM;
      if (far && this.path_.length < MAX_PATH_POINTS) {
        this.path_.push({ x, y });
        this.pathDirty = true;
      }
    }
    if (s.pen === 'down') {
      if (this.measured.add(x, y)) this.inkDirty = true;
    } else this.measured.lift();
  }

  clearInk(): void {
    this.commanded.clear();
    this.measured.clear();
    this.inkDirty = true;
  }

  /** The followed path, copied, if it changed since the last call; else null. */
  takePath(): PathPoint[] | null {
    if (!this.pathDirty) return null;
    this.pathDirty = false;
    return this.path_.slice();
  }

  /** The ink if it changed since the last call, else null (only the last run of each is copied). */
  takeInk(): Ink | null {
    if (!this.inkDirty) return null;
    this.inkDirty = false;
    return { commanded: this.commanded.snapshot(), measured: this.measured.snapshot() };
  }
}
