/**
 * A hobby servo (MG995-like) driven by measured pulses: the pulse width sets a target angle, the
 * horn moves toward it at a limited speed, and a pulse-less output leaves it where it is (limp,
 * no torque: it stays put in this model). Angles are servo angles u in degrees from the centre,
 * as docs/protocol.md's calibration uses them: u = (width - centerUs) / usPerDeg.
 *
 * An analog servo drives its motor only from each pulse (its one-shot compares the pulse with the
 * pot and drives for about one frame), so it moves for `driveS` after a pulse and, without the
 * next one, stops where it is. That is what a reset in mid-pulse gives: every pin goes to input
 * at once, each servo sees one short pulse and then none while the board restarts, and twitches
 * toward it for at most maxSpeedDegS x driveS (7.5 deg for the MG995), not all the way.
 */
export interface ServoSpec {
  readonly centerUs: number;
  readonly usPerDeg: number;
  /** Travel either side of the centre, degrees. */
  readonly rangeDeg: number;
  /** No-load speed, degrees per second (MG995: 60 deg in 0.2 s at 4.8 V = 300 deg/s). */
  readonly maxSpeedDegS: number;
  /** Pulses outside this window are ignored (a servo's receiver rejects them). */
  readonly minUs: number;
  readonly maxUs: number;
  /**
   * How long after a pulse the servo drives toward it, s: one 20 ms frame, with room for a
   * frame's jitter. Past it, without another pulse, it is limp.
   */
  readonly driveS: number;
}

export const MG995: ServoSpec = {
  centerUs: 1500,
  usPerDeg: 10,
  rangeDeg: 90,
  maxSpeedDegS: 300,
  minUs: 500,
  maxUs: 2500,
  driveS: 0.025,
};

export class Servo {
  private angle: number;
  private target: number;
  private t: number;
  /** Until when the last pulse drives the motor (s); limp after it. */
  private drivenUntil: number;

  constructor(
    readonly spec: ServoSpec = MG995,
    startDeg = 0,
    startS = 0,
  ) {
    this.angle = startDeg;
    this.target = startDeg;
    this.t = startS;
    this.drivenUntil = startS;
  }

  /** A pulse of `widthUs` arrived at time `atS`. */
  pulse(widthUs: number, atS: number): void {
    this.advance(atS);
    if (!(widthUs >= this.spec.minUs && widthUs <= this.spec.maxUs)) return;
    const u = (widthUs - this.spec.centerUs) / this.spec.usPerDeg;
    this.target = Math.max(-this.spec.rangeDeg, Math.min(this.spec.rangeDeg, u));
    this.drivenUntil = atS + this.spec.driveS;
  }

  /** The horn's angle (degrees from centre) at time `atS` (not before the last call). */
  angleAt(atS: number): number {
    this.advance(atS);
    return this.angle;
  }

  /** A hand turns the horn to `deg` at time `atS`: a limp servo stays where it is put. */
  moveByHand(deg: number, atS: number): void {
    this.advance(atS);
    this.angle = this.target = Math.max(-this.spec.rangeDeg, Math.min(this.spec.rangeDeg, deg));
  }

  get targetDeg(): number {
    return this.target;
  }

  private advance(atS: number): void {
    if (atS <= this.t) return;
    const dt = Math.min(atS, this.drivenUntil) - this.t;
    this.t = atS;
    if (dt <= 0) return; // limp: no pulse drives it
    const step = this.spec.maxSpeedDegS * dt;
    const d = this.target - this.angle;
    this.angle = Math.abs(d) <= step ? this.target : this.angle + Math.sign(d) * step;
  }
}
