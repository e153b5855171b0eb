/**
 * The Virtual Arduino as a board on a desk: the Arm3R firmware on an ArmRig (servo models on the
 * output pins, potentiometers on the ADC), with a USB cable that a host plugs in and out. What a
 * Web Worker runs in the page (web/connection/virtual-arduino.worker.ts) and what the Node fault
 * tests drive on a simulated clock; no DOM, no timers of its own.
 *
 * - `open()` is the host opening the port: the DTR pulse resets the board, then bytes flow both
 *   ways. The first open after power-on finds it just booted and does not reset it again; it gets
 *   what the firmware sent since power-on (its banner), as the reset would have made it send it,
 *   however late the open comes (a page too busy to answer the worker at once).
 * - `setSignals({ dataTerminalReady })` is Web Serial's setSignals: on the Mega, DTR reaches the
 *   reset pin through a 100 nF capacitor, so asserting it (false to true) resets the board, as
 *   the IDE and avrdude do to start the bootloader; RTS is not wired.
 * - `close()` is the host closing the port or the cable coming out: bytes stop flowing; the board
 *   keeps running on its own supply, so a stream cut off mid-way meets the firmware's watchdog.
 * - `write(bytes)` queues host bytes on the 115200-baud wire (paced by the UART bridge).
 * - `takeOutput()` hands over the bytes the firmware sent since the last call.
 * - `telemetry()` is what the page shows: the LCD's text, the servo horns' joint angles, the pulse
 *   widths, resets and the UART's counters.
 */
import { ArmRig, type RigOptions } from './rig';
import type { FlashImage } from './hex';
import type { ResetCause } from './virtual-mega';
import type { UartStats } from './uart';

export interface BoardTelemetry {
  /** Simulated seconds since power-on. */
  readonly timeS: number;
  /** The LCD's two rows as they read on the glass (blank when the display is off). */
  readonly lcd: readonly string[];
  readonly backlight: boolean;
  /** Servo horn angles (degrees from each servo's centre): joints 1..3, then the pen. */
  readonly servoDeg: readonly number[];
  /** The current pulse width on each output (us), null where no pulse is current (limp). */
  readonly pulseUs: readonly (number | null)[];
  readonly resets: Readonly<Record<ResetCause, number>>;
  readonly uart: UartStats;
  /** Whether a host has the port open. */
  readonly open: boolean;
  /** The "L" LED on pin 13 (the bootloader blinks it while it waits; a blink sketch does too). */
  readonly led: boolean;
  /** Page erases and writes by the bootloader since power-on (flashing). */
  readonly pagesWritten: number;
}

/** What the firmware may send before the first open that still reaches the host (its banner). */
const BOOT_OUTPUT_MAX = 1024;

export class VirtualBoard {
  readonly rig: ArmRig;
  private connected = false;
  private opened = false;
  private out: number[] = [];
  private dtr = false;
  private sentCount = 0;

  /** @param firmware the application (Intel HEX, an image, or null for none: see VirtualMega) */
  constructor(firmware: string | FlashImage | null, options: RigOptions = {}) {
    this.rig = new ArmRig(firmware, options);
    this.rig.vm.serial.onByte((b) => {
      if (this.connected || (!this.opened && this.out.length < BOOT_OUTPUT_MAX)) {
        this.out.push(b);
        this.sentCount++;
      }
    });
  }

  get isOpen(): boolean {
    return this.connected;
  }

  /** The host opens the port: DTR resets the board (except on the first open after power-on). */
  open(): void {
    this.rig.vm.serial.flushHost();
    if (this.opened) {
      this.out = [];
      this.rig.vm.reset('external');
    }
    this.opened = true;
    this.connected = true;
    this.dtr = true;
  }

  /** The host's modem signals (Web Serial's setSignals): asserting DTR resets the board. */
  setSignals(signals: { readonly dataTerminalReady?: boolean }): void {
    const dtr = signals.dataTerminalReady;
    if (dtr === undefined || !this.connected) return;
    if (dtr && !this.dtr) this.rig.vm.reset('external');
    this.dtr = dtr;
  }

  /** The port closes (or the cable comes out): what the host had not yet sent is lost. */
  close(): void {
    this.connected = false;
    this.dtr = false;
    this.rig.vm.serial.flushHost();
    this.out = [];
  }

  /** The reset button (or a brown-out): the board restarts; the host's port stays open. */
  pressReset(): void {
    this.rig.vm.reset('external');
  }

  write(bytes: Uint8Array): void {
    if (this.connected) this.rig.vm.serial.write(bytes);
  }

  run(cycles: number): void {
    this.rig.vm.runCycles(cycles);
  }

  /** Bytes the board has sent to the host since power-on (while the port was open or before the first open). */
  get sent(): number {
    return this.sentCount;
  }

  /**
   * Whether the board has answered a host that waits for it: bytes for the host are ready and
   * every byte the host sent is on the board's wire (see runAnswering).
   */
  get answered(): boolean {
    return this.connected && this.out.length > 0 && this.rig.vm.serial.pending === 0;
  }

  /**
   * Runs up to `cycles` in steps of `stepCycles`, and stops after a step in which the board sent
   * nothing once it has answered (`answered`): the worker then posts the answer at once and takes
   * the host's next bytes in before the board runs on, instead of at the end of a slice of up to
   * 100 ms of board time. A host that asks and waits (the flasher, 2 x 99 exchanges for the
   * firmware; the link's status polls) so pays the wire time plus one step, not up to two
   * slices. Returns the cycles run; the pacer owes the rest (pacer.ts).
   */
  runAnswering(cycles: number, stepCycles = 16_000): number {
    let ran = 0;
    while (ran < cycles) {
      const before = this.sentCount;
      const n = Math.min(stepCycles, cycles - ran);
      this.run(n);
      ran += n;
      if (this.sentCount === before && this.answered) break;
    }
    return ran;
  }

  /** The bytes the firmware sent to the host since the last call (empty while closed). */
  takeOutput(): Uint8Array {
    if (!this.connected || this.out.length === 0) return EMPTY;
    const b = Uint8Array.from(this.out);
    this.out = [];
    return b;
  }

  telemetry(): BoardTelemetry {
    const vm = this.rig.vm;
    return {
      timeS: vm.timeS,
      lcd: vm.lcd ? vm.lcd.text() : [],
      backlight: vm.lcd?.backlight ?? false,
      servoDeg: this.rig.anglesDeg(),
      pulseUs: this.rig.widthsUs(),
      resets: { ...vm.resets },
      uart: vm.serial.stats,
      open: this.connected,
      led: vm.pinHigh(13),
      pagesWritten: vm.spm.writes,
    };
  }
}

const EMPTY = new Uint8Array(0);
