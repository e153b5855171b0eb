/**
 * The Arm3R bench in simulation: a VirtualMega wired as docs/protocol.md's wiring table says,
 * with a servo model on each output pin and each joint's potentiometer reading its servo's horn.
 *
 *   joint 1 servo D11 (OC1A), joint 2 D12 (OC1B), joint 3 D5 (OC3A), pen D2 (OC3B);
 *   joint pots on A0, A1, A2; LCD on I2C at 0x27; the host on USART0.
 *
 * The pots read servo angles (u, degrees from the servo's centre), calibrated as the firmware's
 * default feedback expects (102 counts at u = -90, 921 at u = +90), so the firmware's status `F:`
 * reports what the simulated servos did. Used by the firmware-in-the-loop tests, the figures,
 * and (later) the page's Web Worker.
 */
import { attachPot, potFromCounts, type PotCalibration } from './pots';
import { PulseMonitor } from './servo-pulses';
import { MG995, Servo, type ServoSpec } from './servo-model';
import type { FlashImage } from './hex';
import { VirtualMega, type VirtualMegaOptions } from './virtual-mega';

export const ARM3R_WIRING = {
  servoPins: [11, 12, 5] as const,
  penPin: 2,
  potChannels: [0, 1, 2] as const,
} as const;

/** The firmware's default feedback calibration (protocol section 5.4: `$F j 102 921`). */
export const DEFAULT_POT: PotCalibration = potFromCounts(-90, 102, 90, 921);

export interface RigOptions extends VirtualMegaOptions {
  /** Servo angles (degrees from centre) of the three joints and the pen at power-on. */
  readonly startDeg?: readonly [number, number, number, number];
  readonly servo?: ServoSpec;
  readonly pot?: PotCalibration;
  /** Keep every pulse in the monitor's history (tests); default false. */
  readonly history?: boolean;
  readonly potNoiseCounts?: number;
}

export class ArmRig {
  readonly vm: VirtualMega;
  readonly pulses: PulseMonitor;
  /** Joint 1..3 servos, then the pen servo. */
  readonly servos: readonly Servo[];
  readonly pins: readonly number[];

  /** @param firmware the application (Intel HEX, an image, or null for none: see VirtualMega) */
  constructor(firmware: string | FlashImage | null, options: RigOptions = {}) {
    this.vm = new VirtualMega(firmware, options);
    const start = options.startDeg ?? [0, 0, 0, 0];
    const spec = options.servo ?? MG995;
    this.pins = [...ARM3R_WIRING.servoPins, ARM3R_WIRING.penPin];
    this.servos = this.pins.map((_, i) => new Servo(spec, start[i], 0));
    this.pulses = new PulseMonitor(this.vm, this.pins, { history: options.history ?? false });
    this.pulses.onPulse((p) => {
      const i = this.pins.indexOf(p.pin);
      // The servo acts on the pulse when it ends (its width is known only then).
      this.servos[i]!.pulse(p.widthUs, (p.riseCycle + p.widthUs * 16) / this.vm.freqHz);
    });
    ARM3R_WIRING.potChannels.forEach((ch, j) =>
      attachPot(this.vm, ch, () => this.servos[j]!.angleAt(this.vm.timeS), {
        calibration: options.pot ?? DEFAULT_POT,
        noiseCounts: options.potNoiseCounts ?? 0,
        seed: j + 1,
      }),
    );
  }

  /**
   * A hand moves the arm: joints 1..3 to these servo angles (degrees from centre), where their
   * pots then read them. Only while the servos are limp (no pulse current on any joint's output,
   * as after `$E 0`); false, moving nothing, while they hold the arm.
   */
  moveByHand(servoDeg: readonly number[]): boolean {
    if (
      this.widthsUs()
        .slice(0, 3)
        .some((w) => w !== null)
    )
      return false;
    for (let j = 0; j < 3; j++) this.servos[j]!.moveByHand(servoDeg[j]!, this.vm.timeS);
    return true;
  }

  /** The last pulse width on each of the four outputs (joint 1..3, pen), null where none is current. */
  widthsUs(): (number | null)[] {
    return this.pins.map((pin) => this.pulses.current(pin)?.widthUs ?? null);
  }

  /** Servo horn angles now (degrees from centre). */
  anglesDeg(): number[] {
    return this.servos.map((s) => s.angleAt(this.vm.timeS));
  }
}
