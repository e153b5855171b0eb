/**
 * VirtualMega: an Arduino Mega 2560 in avr8js, with its links to the outside as plain-data APIs.
 *
 * - `serial`: the host end of USART0 (the USB link), paced like the wire (uart.ts).
 * - `onPin(pin, fn)`: level changes of any Arduino pin, timed to the CPU cycle (servo-pulses.ts
 *   builds pulse widths on it).
 * - `analog`: the voltage on each ADC input A0..A15, fixed or read live at each conversion
 *   (pots.ts feeds simulated potentiometers through it).
 * - `i2c` and `lcd`: the I2C bus and the 16x2 LCD on its PCF8574 backpack (lcd.ts).
 * - `eeprom`: the 4 kB EEPROM, kept across resets (and loadable, so a page can persist it).
 * - `runCycles`, `runMs`, `runUntil`: run the CPU; `RealTimePacer` (pacer.ts) says how many cycles
 *   real time asks for, so a Web Worker can run it at 16 MHz wall-clock.
 * - `reset()`: the reset a host's DTR pulse gives when it opens the port (EXTRF); a watchdog
 *   reset in the firmware is handled the same way (WDRF). All on-chip state starts afresh; the
 *   flash, the EEPROM, the LCD and the host's listeners carry over, and `cycles` keeps counting.
 *   MCUSR reads as the chip's does: the cause's flag added to those not yet cleared.
 * - A bootloader (`options.bootloader`, e.g. the Mega's stk500v2 one): placed in the boot section
 *   with the Mega's fuses (8 kB boot section, BOOTRST programmed), so every reset starts at the
 *   boot reset vector (word 0x1F000); it can rewrite the application section with SPM
 *   (self-programming.ts), and what it writes is in `flash` and survives resets.
 *
 * No DOM: runs in Node tests and in a Web Worker.
 */
import {
  AVRADC,
  AVRClock,
  AVREEPROM,
  AVRIOPort,
  AVRTimer,
  AVRTWI,
  AVRUSART,
  AVRWatchdog,
  ADCMuxInputType,
  CPU,
  avrInstruction,
  type ADCMuxInput,
  type EEPROMBackend,
} from 'avr8js';
import { skipIdleTimerTicks } from './fast-timers';
import { attachSelfProgramming, type SpmStats } from './self-programming';
import { parseIntelHex, toProgramWords, type FlashImage } from './hex';
import { I2cBus } from './i2c-bus';
import { I2cLcd } from './lcd';
import {
  MEGA_EEPROM_BYTES,
  MEGA_FLASH_BYTES,
  MEGA_FREQ_HZ,
  MEGA_PORTS,
  MEGA_SRAM_BYTES,
  megaAdc,
  megaEeprom,
  megaPin,
  megaTimer0,
  megaTimer1,
  megaTimer2,
  megaTimer3,
  megaTimer4,
  megaTimer5,
  megaTwi,
  megaUsart0,
  megaWatchdog,
  patchAdcFlagClear,
  patchCompareC,
  type MegaPortName,
} from './mega2560';
import { UartBridge } from './uart';

export type PinListener = (high: boolean, cycle: number) => void;
/** A voltage on an analog input: fixed, or read when a conversion starts. */
export type AnalogSource = number | ((cycle: number) => number);

export interface VirtualMegaOptions {
  /** The host's baud rate on USART0 (default 115200). */
  readonly hostBaud?: number;
  /** EEPROM contents at power-on (default erased, 0xFF); shorter arrays fill from address 0. */
  readonly eeprom?: Uint8Array;
  /** The LCD backpack's I2C address (default 0x27), or null for no LCD. */
  readonly lcdAddress?: number | null;
  /** AVCC and AREF (default 5 V). */
  readonly vcc?: number;
  /**
   * A bootloader image (Intel HEX or a flash image) for the boot section, 0x3E000..0x3FFFF. With
   * one, resets start at the boot reset vector (the Mega's BOOTRST fuse); without, at 0.
   */
  readonly bootloader?: string | FlashImage;
}

/** The Mega's boot section (BOOTSZ = 00: 4096 words) and its reset vector. */
export const MEGA_BOOT_START = 0x3e000;
export const MEGA_BOOT_RESET_WORD = MEGA_BOOT_START / 2;

/** Why the machine last (re)started, as MCUSR reports it. */
export type ResetCause = 'power-on' | 'external' | 'watchdog';
const MCUSR_BITS: Record<ResetCause, number> = { 'power-on': 0x01, external: 0x02, watchdog: 0x08 };

class EepromStore implements EEPROMBackend {
  constructor(readonly memory: Uint8Array) {}
  readMemory(addr: number): number {
    return this.memory[addr % this.memory.length]!;
  }
  writeMemory(addr: number, value: number): void {
    this.memory[addr % this.memory.length]! &= value;
  }
  eraseMemory(addr: number): void {
    this.memory[addr % this.memory.length] = 0xff;
  }
}

/** One power-on lifetime of the chip: the CPU and its peripherals. */
interface Machine {
  readonly cpu: CPU;
  readonly ports: Record<MegaPortName, AVRIOPort>;
  readonly usart: AVRUSART;
  readonly adc: AVRADC;
  readonly twi: AVRTWI;
  readonly timers: readonly AVRTimer[];
}

export class VirtualMega {
  readonly freqHz = MEGA_FREQ_HZ;
  readonly serial: UartBridge;
  readonly i2c = new I2cBus(MEGA_FREQ_HZ);
  readonly lcd: I2cLcd | null;
  readonly eeprom: Uint8Array;
  /** Voltage sources of A0..A15 (default 0 V). */
  readonly analog: AnalogSource[] = new Array<AnalogSource>(16).fill(0);
  /** The flash as 16-bit words (little-endian, as avr8js reads it); self-programming writes it. */
  readonly flash: Uint16Array;
  /** Where a reset starts (word address): 0, or the boot reset vector with a bootloader. */
  readonly resetVector: number;
  private readonly spm_: SpmStats = { fills: 0, erases: 0, writes: 0, refused: 0 };
  private readonly vcc: number;
  private m!: Machine;
  /** Cycles run by earlier machines (before the last reset). */
  private cycleBase = 0;
  private runEnd = 0;
  private resetPending: ResetCause | null = null;
  private readonly pinListeners = new Map<MegaPortName, { mask: number; fn: PinListener }[]>();
  private readonly resetListeners: ((cause: ResetCause) => void)[] = [];
  private readonly flashListeners: ((pageAddress: number, kind: 'erase' | 'write') => void)[] = [];
  private lastCause: ResetCause = 'power-on';
  /** Resets since construction, by cause. */
  readonly resets: Record<ResetCause, number> = { 'power-on': 1, external: 0, watchdog: 0 };

  /**
   * @param firmware the application: Intel HEX text, a flash image (see hex.ts), or null for an
   *   erased application section (a board with only its bootloader)
   */
  constructor(firmware: string | FlashImage | null, options: VirtualMegaOptions = {}) {
    this.flash = new Uint16Array(MEGA_FLASH_BYTES / 2).fill(0xffff);
    if (firmware !== null) this.place(firmware, 'the firmware', 0, MEGA_FLASH_BYTES);
    if (options.bootloader !== undefined) {
      this.place(options.bootloader, 'the bootloader', MEGA_BOOT_START, MEGA_FLASH_BYTES);
    }
    this.resetVector = options.bootloader !== undefined ? MEGA_BOOT_RESET_WORD : 0;
    this.vcc = options.vcc ?? 5;
    this.eeprom = new Uint8Array(MEGA_EEPROM_BYTES).fill(0xff);
    if (options.eeprom) this.eeprom.set(options.eeprom.subarray(0, MEGA_EEPROM_BYTES));
    this.serial = new UartBridge(this.freqHz, options.hostBaud ?? 115200, () => this.cycles);
    const lcdAddress = options.lcdAddress === undefined ? 0x27 : options.lcdAddress;
    this.lcd = lcdAddress === null ? null : new I2cLcd();
    if (this.lcd && lcdAddress !== null) this.i2c.attach(lcdAddress, this.lcd);
    this.build(MCUSR_BITS['power-on']);
  }

  /** Copies an image's programmed bytes (those not 0xFF) into the flash; they must lie in [from, to). */
  private place(image: string | FlashImage, what: string, from: number, to: number): void {
    const img = typeof image === 'string' ? parseIntelHex(image, MEGA_FLASH_BYTES) : image;
    if (img.bytes.length !== MEGA_FLASH_BYTES) {
      throw new RangeError(`a Mega flash image is ${MEGA_FLASH_BYTES} bytes, got ${img.bytes.length}`);
    }
    const words = toProgramWords(img);
    for (let w = 0; w < words.length; w++) {
      if (words[w] === 0xffff) continue;
      if (w * 2 < from || w * 2 >= to) {
        throw new RangeError(
          `${what} has data at 0x${(w * 2).toString(16)}, outside 0x${from.toString(16)}..0x${(to - 1).toString(16)}`,
        );
      }
      this.flash[w] = words[w]!;
    }
  }

  /** Page erases and writes the bootloader has done (and refused, in the boot section). */
  get spm(): SpmStats {
    return { ...this.spm_ };
  }

  /** The flash as bytes (a copy). */
  flashBytes(): Uint8Array {
    return new Uint8Array(this.flash.buffer.slice(0));
  }

  /** The avr8js CPU of the current power-on lifetime (for tests and diagnostics). */
  get cpu(): CPU {
    return this.m.cpu;
  }

  /** CPU cycles since construction, continuous across resets. */
  get cycles(): number {
    return this.cycleBase + this.m.cpu.cycles;
  }

  /** Simulated seconds since construction. */
  get timeS(): number {
    return this.cycles / this.freqHz;
  }

  get resetCause(): ResetCause {
    return this.lastCause;
  }

  private build(mcusr: number): void {
    // The CPU runs on the flash itself, so what the bootloader writes is there after a reset.
    const cpu = new CPU(this.flash, MEGA_SRAM_BYTES);
    cpu.pc = this.resetVector;
    attachSelfProgramming(cpu, {
      freqHz: this.freqHz,
      bootStart: MEGA_BOOT_START,
      stats: this.spm_,
      onPageChange: (page, kind) => {
        for (const fn of this.flashListeners) fn(page, kind);
      },
    });
    const ports = {} as Record<MegaPortName, AVRIOPort>;
    for (const name of Object.keys(MEGA_PORTS) as MegaPortName[]) {
      const port = new AVRIOPort(cpu, MEGA_PORTS[name]);
      port.addListener((value, old) => this.pinChanged(name, value, old));
      ports[name] = port;
    }
    const timers = [megaTimer0, megaTimer1, megaTimer2, megaTimer3, megaTimer4, megaTimer5].map((cfg) => {
      const t = new AVRTimer(cpu, cfg);
      patchCompareC(cpu, t, cfg);
      skipIdleTimerTicks(cpu, t, cfg);
      return t;
    });
    const clock = new AVRClock(cpu, this.freqHz);
    const usart = new AVRUSART(cpu, megaUsart0, this.freqHz);
    const adc = new AVRADC(cpu, megaAdc);
    adc.avcc = this.vcc;
    adc.aref = this.vcc;
    adc.onADCRead = (input) => this.convert(adc, input);
    patchAdcFlagClear(cpu, adc, megaAdc);
    const twi = new AVRTWI(cpu, megaTwi, this.freqHz);
    new AVREEPROM(cpu, new EepromStore(this.eeprom), megaEeprom);
    new AVRWatchdog(cpu, megaWatchdog, clock);
    // avr8js's watchdog calls cpu.reset(), which restarts the core but not the peripherals: stop
    // the run loop and rebuild the whole chip instead.
    const coreReset = cpu.reset.bind(cpu);
    cpu.reset = () => {
      coreReset();
      this.resetPending = 'watchdog';
      this.runEnd = -1;
    };
    cpu.data[megaWatchdog.MCUSR] = mcusr;
    this.m = { cpu, ports, usart, adc, twi, timers };
    this.serial.connect(cpu, usart);
    this.i2c.connect(cpu, twi);
  }

  private convert(adc: AVRADC, input: ADCMuxInput): void {
    let volts = 0;
    if (input.type === ADCMuxInputType.Constant) volts = input.voltage;
    else if (input.type === ADCMuxInputType.SingleEnded) {
      const src = this.analog[input.channel] ?? 0;
      volts = typeof src === 'number' ? src : src(this.cycles);
    }
    const counts = Math.min(1023, Math.max(0, Math.floor((volts / adc.referenceVoltage) * 1024)));
    const cpu = this.m.cpu;
    cpu.addClockEvent(() => adc.completeADCRead(counts), adc.sampleCycles);
  }

  private pinChanged(port: MegaPortName, value: number, old: number): void {
    const list = this.pinListeners.get(port);
    if (!list) return;
    const changed = value ^ old;
    if (!changed) return;
    const t = this.cycles;
    for (const l of list) if (changed & l.mask) l.fn((value & l.mask) !== 0, t);
  }

  /** Calls `fn(high, cycle)` on each level change of Arduino pin `pin` (0..69; A0 is 54). */
  onPin(pin: number, fn: PinListener): () => void {
    const { port, bit } = megaPin(pin);
    const entry = { mask: 1 << bit, fn };
    const list = this.pinListeners.get(port) ?? [];
    list.push(entry);
    this.pinListeners.set(port, list);
    return () => {
      const l = this.pinListeners.get(port);
      if (l)
        this.pinListeners.set(
          port,
          l.filter((e) => e !== entry),
        );
    };
  }

  /** Whether Arduino pin `pin` is driven high now (or pulled up, for an input). */
  pinHigh(pin: number): boolean {
    const { port, bit } = megaPin(pin);
    const cfg = MEGA_PORTS[port];
    const cpu = this.m.cpu;
    const ddr = cpu.data[cfg.DDR]!;
    const level = ddr & (1 << bit) ? cpu.data[cfg.PIN]! : cpu.data[cfg.PORT]!;
    return (level & (1 << bit)) !== 0;
  }

  /** Drives input pin `pin` from outside (a button, a sensor). */
  setInput(pin: number, high: boolean): void {
    const { port, bit } = megaPin(pin);
    this.m.ports[port].setPin(bit, high);
  }

  /** Calls `fn(pageAddress, kind)` each time self-programming has erased or written a page. */
  onFlashChange(fn: (pageAddress: number, kind: 'erase' | 'write') => void): () => void {
    this.flashListeners.push(fn);
    return () => {
      const i = this.flashListeners.indexOf(fn);
      if (i >= 0) this.flashListeners.splice(i, 1);
    };
  }

  /** Calls `fn(cause)` after each reset, once the new machine exists. */
  onReset(fn: (cause: ResetCause) => void): () => void {
    this.resetListeners.push(fn);
    return () => {
      const i = this.resetListeners.indexOf(fn);
      if (i >= 0) this.resetListeners.splice(i, 1);
    };
  }

  /** Resets the board as the reset pin does (a host opening the port pulses DTR). */
  reset(cause: ResetCause = 'external'): void {
    const mcusr = this.m.cpu.data[megaWatchdog.MCUSR]! | MCUSR_BITS[cause];
    this.cycleBase += this.m.cpu.cycles;
    this.lastCause = cause;
    this.resets[cause]++;
    // Pins go low (inputs) at reset: tell pin listeners, so a pulse in progress ends there.
    for (const [name, list] of this.pinListeners) {
      const ddr = this.m.cpu.data[MEGA_PORTS[name].DDR]!;
      const high = this.m.cpu.data[MEGA_PORTS[name].PIN]! & ddr;
      for (const l of list) if (high & l.mask) l.fn(false, this.cycleBase);
    }
    this.build(mcusr);
    for (const fn of this.resetListeners) fn(cause);
  }

  /**
   * Runs the CPU for `cycles` clock cycles (it may overshoot by one instruction). A reset by the
   * firmware's watchdog happens in between, and the run goes on in the new machine.
   */
  runCycles(cycles: number): void {
    const target = this.cycles + cycles;
    for (;;) {
      const cpu = this.m.cpu;
      this.runEnd = target - this.cycleBase;
      while (cpu.cycles < this.runEnd) {
        avrInstruction(cpu);
        cpu.tick();
      }
      if (this.resetPending) {
        const cause = this.resetPending;
        this.resetPending = null;
        this.reset(cause);
        continue;
      }
      return;
    }
  }

  /** Runs for `ms` milliseconds of simulated time. */
  runMs(ms: number): void {
    this.runCycles(Math.round((ms * this.freqHz) / 1000));
  }

  /**
   * Runs until `done()` is true, checking every `stepCycles` (default 0.1 ms), for at most
   * `maxMs` of simulated time. Returns whether `done()` became true.
   */
  runUntil(done: () => boolean, maxMs: number, stepCycles = 1600): boolean {
    const end = this.cycles + (maxMs * this.freqHz) / 1000;
    while (!done()) {
      if (this.cycles >= end) return false;
      this.runCycles(Math.min(stepCycles, end - this.cycles));
    }
    return true;
  }

  /**
   * Sends `text` to the firmware and runs until a line from it satisfies `match` (for tests and
   * scripts; a Worker drives `serial` and `runCycles` itself). Throws after `maxMs` simulated.
   */
  exchange(text: string, match: (line: string) => boolean, maxMs = 1000): string {
    let got: string | null = null;
    const off = this.serial.onLine((line) => {
      if (got === null && match(line)) got = line;
    });
    this.serial.write(text);
    const ok = this.runUntil(() => got !== null, maxMs);
    off();
    if (!ok) throw new Error(`no reply matching to ${JSON.stringify(text)} within ${maxMs} ms`);
    return got!;
  }
}
