/**
 * The ATmega2560 (Arduino Mega 2560) for avr8js, which ships only ATmega328P configurations.
 *
 * Every address and vector below is taken from avr-libc's `avr/iom2560.h` / `avr/iomxx0_1.h`
 * (checked against the header by mega2560.test.ts where a fixture program exercises it):
 * - avr8js wants an interrupt's *word address*: vector number x 2 (each vector slot on the
 *   2560 is a 2-word JMP). TIMER0_OVF_vect is vector 23, so its address is 0x2e.
 * - I/O registers are given as data-space addresses: `_SFR_IO8(x)` is data address x + 0x20.
 * - The data space is 0x2200 bytes (registers 0x000..0x1FF, SRAM 0x200..0x21FF): `new CPU(prog,
 *   0x2100)` (avr8js adds 0x100 for the register file and sets SP to RAMEND = 0x21FF).
 * - The program buffer must be the full 256 kB: avr8js pushes 3-byte return addresses (as the
 *   2560 does, with its 22-bit PC) only when the program buffer is larger than 128 kB.
 *
 * What avr8js 0.21 does not model on this chip, and what we do about it:
 * - Timer compare C (OCRnC) interrupts: its TIMSK/TIFR hooks ignore the OCIEnC/OCFnC bits, so
 *   `patchCompareC` adds them. Compare-C *pin output* works (OC1C, OC3C, OC4C, OC5C).
 * - Input capture (ICPn) is not modelled; the CAPT vectors are wired but never fire.
 * - External interrupts INT0..7 and pin-change interrupts are not wired (nothing here uses them).
 * - USART overrun is not modelled (see uart.ts: the host side paces bytes and counts overruns).
 * - TWI is master-only and completes instantly (see i2c-bus.ts: our bus adds the bus time).
 * - Writing 1 to ADIF does not clear it: `patchAdcFlagClear` makes it do so.
 * - Timers step every prescaler tick, which is slow: fast-timers.ts schedules them by event.
 */
import {
  ADCMuxInputType,
  ADCReference,
  type ADCConfig,
  type ADCMuxConfiguration,
  type AVRPortConfig,
  type AVRTimerConfig,
  type AVREEPROMConfig,
  type WatchdogConfig,
  AVRADC,
  AVRTimer,
  CPU,
} from 'avr8js';
import type { TWIConfig, usart0Config } from 'avr8js';

type USARTConfig = typeof usart0Config;

/** The Mega's crystal. */
export const MEGA_FREQ_HZ = 16_000_000;
/** 256 kB of flash, as 16-bit words. */
export const MEGA_FLASH_BYTES = 0x40000;
/** SRAM size passed to avr8js's CPU (it adds the 0x100-byte register file): RAMEND = 0x21FF. */
export const MEGA_SRAM_BYTES = 0x2100;
export const MEGA_EEPROM_BYTES = 4096;

/** avr8js interrupt address of an avr-libc vector number. */
const vec = (n: number): number => n * 2;

/** Vector numbers from avr/iom2560.h, for reference and tests. */
export const MEGA_VECTORS = {
  WDT: 12,
  TIMER2_COMPA: 13,
  TIMER2_COMPB: 14,
  TIMER2_OVF: 15,
  TIMER1_CAPT: 16,
  TIMER1_COMPA: 17,
  TIMER1_COMPB: 18,
  TIMER1_COMPC: 19,
  TIMER1_OVF: 20,
  TIMER0_COMPA: 21,
  TIMER0_COMPB: 22,
  TIMER0_OVF: 23,
  SPI_STC: 24,
  USART0_RX: 25,
  USART0_UDRE: 26,
  USART0_TX: 27,
  ADC: 29,
  EE_READY: 30,
  TIMER3_CAPT: 31,
  TIMER3_COMPA: 32,
  TIMER3_COMPB: 33,
  TIMER3_COMPC: 34,
  TIMER3_OVF: 35,
  USART1_RX: 36,
  USART1_UDRE: 37,
  USART1_TX: 38,
  TWI: 39,
  TIMER4_CAPT: 41,
  TIMER4_COMPA: 42,
  TIMER4_COMPB: 43,
  TIMER4_COMPC: 44,
  TIMER4_OVF: 45,
  TIMER5_CAPT: 46,
  TIMER5_COMPA: 47,
  TIMER5_COMPB: 48,
  TIMER5_COMPC: 49,
  TIMER5_OVF: 50,
  USART2_RX: 51,
  USART2_UDRE: 52,
  USART2_TX: 53,
  USART3_RX: 54,
  USART3_UDRE: 55,
  USART3_TX: 56,
} as const;

/* ---------------------------------------------------------------- GPIO ports */

const port = (pin: number, ddr: number, portReg: number): AVRPortConfig => ({
  PIN: pin,
  DDR: ddr,
  PORT: portReg,
  externalInterrupts: [],
});

/** Ports A..L (the 2560 has no port I). H, J, K, L sit in extended I/O space. */
export const MEGA_PORTS = {
  A: port(0x20, 0x21, 0x22),
  B: port(0x23, 0x24, 0x25),
  C: port(0x26, 0x27, 0x28),
  D: port(0x29, 0x2a, 0x2b),
  E: port(0x2c, 0x2d, 0x2e),
  F: port(0x2f, 0x30, 0x31),
  G: port(0x32, 0x33, 0x34),
  H: port(0x100, 0x101, 0x102),
  J: port(0x103, 0x104, 0x105),
  K: port(0x106, 0x107, 0x108),
  L: port(0x109, 0x10a, 0x10b),
} as const;

export type MegaPortName = keyof typeof MEGA_PORTS;

/** Where an Arduino Mega pin number lives: port letter and bit. */
export interface MegaPin {
  readonly port: MegaPortName;
  readonly bit: number;
}

/**
 * Arduino Mega pin number -> port and bit, from the core's variants/mega/pins_arduino.h
 * (digital_pin_to_port_PGM / digital_pin_to_bit_mask_PGM). A0..A15 are pins 54..69.
 */
const MEGA_PIN_TABLE: readonly (readonly [MegaPortName, number])[] = [
  'E0 E1 E4 E5 G5 E3 H3 H4', // D0-D7
  'H5 H6 B4 B5 B6 B7 J1 J0', // D8-D15
  'H1 H0 D3 D2 D1 D0', // D16-D21 (D20 SDA, D21 SCL)
  'A0 A1 A2 A3 A4 A5 A6 A7', // D22-D29
  'C7 C6 C5 C4 C3 C2 C1 C0', // D30-D37
  'D7 G2 G1 G0', // D38-D41
  'L7 L6 L5 L4 L3 L2 L1 L0', // D42-D49
  'B3 B2 B1 B0', // D50-D53
  'F0 F1 F2 F3 F4 F5 F6 F7', // A0-A7 (D54-D61)
  'K0 K1 K2 K3 K4 K5 K6 K7', // A8-A15 (D62-D69)
]
  .join(' ')
  .split(' ')
  .map((s) => [s[0] as MegaPortName, Number(s[1])] as const);

export const MEGA_PIN_COUNT = MEGA_PIN_TABLE.length;

/** The port and bit of Arduino Mega pin `pin` (0..69); throws for a pin the board does not have. */
export function megaPin(pin: number): MegaPin {
  const entry = Number.isInteger(pin) ? MEGA_PIN_TABLE[pin] : undefined;
  if (!entry) {
    throw new RangeError(`Arduino Mega pin ${pin} does not exist: pins are 0..69 (A0..A15 are 54..69)`);
  }
  return { port: entry[0], bit: entry[1] };
}

/* ---------------------------------------------------------------- Timers */

const dividers01 = { 0: 0, 1: 1, 2: 8, 3: 64, 4: 256, 5: 1024, 6: 0, 7: 0 };
const dividers2 = { 0: 0, 1: 1, 2: 8, 3: 32, 4: 64, 5: 128, 6: 256, 7: 1024 };
const timerBits = { TOV: 1, OCFA: 2, OCFB: 4, OCFC: 8, TOIE: 1, OCIEA: 2, OCIEB: 4, OCIEC: 8 };

/**
 * Timer0 (8-bit): Arduino's millis()/micros(). OC0A = PB7 (D13), OC0B = PG5 (D4), T0 = PD7.
 */
export const megaTimer0: AVRTimerConfig = {
  bits: 8,
  dividers: dividers01,
  captureInterrupt: 0,
  compAInterrupt: vec(MEGA_VECTORS.TIMER0_COMPA),
  compBInterrupt: vec(MEGA_VECTORS.TIMER0_COMPB),
  compCInterrupt: 0,
  ovfInterrupt: vec(MEGA_VECTORS.TIMER0_OVF),
  TIFR: 0x35,
  OCRA: 0x47,
  OCRB: 0x48,
  OCRC: 0,
  ICR: 0,
  TCNT: 0x46,
  TCCRA: 0x44,
  TCCRB: 0x45,
  TCCRC: 0,
  TIMSK: 0x6e,
  ...timerBits,
  OCFC: 0,
  OCIEC: 0,
  compPortA: MEGA_PORTS.B.PORT,
  compPinA: 7,
  compPortB: MEGA_PORTS.G.PORT,
  compPinB: 5,
  compPortC: 0,
  compPinC: 0,
  externalClockPort: MEGA_PORTS.D.PORT,
  externalClockPin: 7,
};

/** Timer2 (8-bit): OC2A = PB4 (D10), OC2B = PH6 (D9). */
export const megaTimer2: AVRTimerConfig = {
  bits: 8,
  dividers: dividers2,
  captureInterrupt: 0,
  compAInterrupt: vec(MEGA_VECTORS.TIMER2_COMPA),
  compBInterrupt: vec(MEGA_VECTORS.TIMER2_COMPB),
  compCInterrupt: 0,
  ovfInterrupt: vec(MEGA_VECTORS.TIMER2_OVF),
  TIFR: 0x37,
  OCRA: 0xb3,
  OCRB: 0xb4,
  OCRC: 0,
  ICR: 0,
  TCNT: 0xb2,
  TCCRA: 0xb0,
  TCCRB: 0xb1,
  TCCRC: 0,
  TIMSK: 0x70,
  ...timerBits,
  OCFC: 0,
  OCIEC: 0,
  compPortA: MEGA_PORTS.B.PORT,
  compPinA: 4,
  compPortB: MEGA_PORTS.H.PORT,
  compPinB: 6,
  compPortC: 0,
  compPinC: 0,
  externalClockPort: 0,
  externalClockPin: 0,
};

interface Timer16Layout {
  /** Data address of TCCRnA; the block is TCCRnA, B, C, -, TCNTn, ICRn, OCRnA, OCRnB, OCRnC. */
  readonly base: number;
  readonly TIFR: number;
  readonly TIMSK: number;
  /** Vector number of TIMERn_CAPT; COMPA, COMPB, COMPC, OVF follow it. */
  readonly firstVector: number;
  readonly compA: MegaPin;
  readonly compB: MegaPin;
  readonly compC: MegaPin;
  readonly clockIn: MegaPin;
}

function timer16(l: Timer16Layout): AVRTimerConfig {
  return {
    bits: 16,
    dividers: dividers01,
    captureInterrupt: vec(l.firstVector),
    compAInterrupt: vec(l.firstVector + 1),
    compBInterrupt: vec(l.firstVector + 2),
    compCInterrupt: vec(l.firstVector + 3),
    ovfInterrupt: vec(l.firstVector + 4),
    TIFR: l.TIFR,
    TCCRA: l.base,
    TCCRB: l.base + 1,
    TCCRC: l.base + 2,
    TCNT: l.base + 4,
    ICR: l.base + 6,
    OCRA: l.base + 8,
    OCRB: l.base + 10,
    OCRC: l.base + 12,
    TIMSK: l.TIMSK,
    ...timerBits,
    compPortA: MEGA_PORTS[l.compA.port].PORT,
    compPinA: l.compA.bit,
    compPortB: MEGA_PORTS[l.compB.port].PORT,
    compPinB: l.compB.bit,
    compPortC: MEGA_PORTS[l.compC.port].PORT,
    compPinC: l.compC.bit,
    externalClockPort: MEGA_PORTS[l.clockIn.port].PORT,
    externalClockPin: l.clockIn.bit,
  };
}

/** Timer1: registers 0x80..0x8D, OC1A/B/C = PB5/PB6/PB7 (D11/D12/D13), T1 = PD6. */
export const megaTimer1 = timer16({
  base: 0x80,
  TIFR: 0x36,
  TIMSK: 0x6f,
  firstVector: MEGA_VECTORS.TIMER1_CAPT,
  compA: { port: 'B', bit: 5 },
  compB: { port: 'B', bit: 6 },
  compC: { port: 'B', bit: 7 },
  clockIn: { port: 'D', bit: 6 },
});

/** Timer3: registers 0x90..0x9D, OC3A/B/C = PE3/PE4/PE5 (D5/D2/D3), T3 = PE6. */
export const megaTimer3 = timer16({
  base: 0x90,
  TIFR: 0x38,
  TIMSK: 0x71,
  firstVector: MEGA_VECTORS.TIMER3_CAPT,
  compA: { port: 'E', bit: 3 },
  compB: { port: 'E', bit: 4 },
  compC: { port: 'E', bit: 5 },
  clockIn: { port: 'E', bit: 6 },
});

/** Timer4: registers 0xA0..0xAD, OC4A/B/C = PH3/PH4/PH5 (D6/D7/D8), T4 = PH7. */
export const megaTimer4 = timer16({
  base: 0xa0,
  TIFR: 0x39,
  TIMSK: 0x72,
  firstVector: MEGA_VECTORS.TIMER4_CAPT,
  compA: { port: 'H', bit: 3 },
  compB: { port: 'H', bit: 4 },
  compC: { port: 'H', bit: 5 },
  clockIn: { port: 'H', bit: 7 },
});

/** Timer5: registers 0x120..0x12D, OC5A/B/C = PL3/PL4/PL5 (D46/D45/D44), T5 = PL2. */
export const megaTimer5 = timer16({
  base: 0x120,
  TIFR: 0x3a,
  TIMSK: 0x73,
  firstVector: MEGA_VECTORS.TIMER5_CAPT,
  compA: { port: 'L', bit: 3 },
  compB: { port: 'L', bit: 4 },
  compC: { port: 'L', bit: 5 },
  clockIn: { port: 'L', bit: 2 },
});

/**
 * avr8js's TIMSK and TIFR write hooks handle overflow, compare A and compare B only; add compare C
 * (OCIEnC / OCFnC) so a TIMERn_COMPC_vect handler runs as on the chip.
 */
export function patchCompareC(cpu: CPU, timer: AVRTimer, config: AVRTimerConfig): void {
  if (!config.OCRC || !config.OCIEC) return;
  const ocfc = (timer as unknown as { OCFC: Parameters<CPU['queueInterrupt']>[0] }).OCFC;
  const timsk = cpu.writeHooks[config.TIMSK];
  cpu.writeHooks[config.TIMSK] = (value, oldValue, addr, mask) => {
    const r = timsk?.(value, oldValue, addr, mask);
    cpu.updateInterruptEnable(ocfc, value);
    return r;
  };
  const tifr = cpu.writeHooks[config.TIFR];
  cpu.writeHooks[config.TIFR] = (value, oldValue, addr, mask) => {
    const r = tifr?.(value, oldValue, addr, mask);
    cpu.clearInterruptByFlag(ocfc, value);
    return r;
  };
}

/* ---------------------------------------------------------------- USART, ADC, TWI, EEPROM, WDT */

/** USART0 (the USB serial link, D0/D1): registers 0xC0..0xC6. */
export const megaUsart0: USARTConfig = {
  rxCompleteInterrupt: vec(MEGA_VECTORS.USART0_RX),
  dataRegisterEmptyInterrupt: vec(MEGA_VECTORS.USART0_UDRE),
  txCompleteInterrupt: vec(MEGA_VECTORS.USART0_TX),
  UCSRA: 0xc0,
  UCSRB: 0xc1,
  UCSRC: 0xc2,
  UBRRL: 0xc4,
  UBRRH: 0xc5,
  UDR: 0xc6,
};

/**
 * ADC multiplexer: MUX5:0 (MUX5 is ADCSRB bit 3). 0x00..0x07 are ADC0..7 (PF0..7, A0..A7),
 * 0x20..0x27 are ADC8..15 (PK0..7, A8..A15), 0x1E is the 1.1 V bandgap, 0x1F is GND. The
 * differential and gain channels are left out (reads return 0 V).
 */
const megaAdcChannels: ADCMuxConfiguration = (() => {
  const m: ADCMuxConfiguration = {};
  for (let i = 0; i < 8; i++) {
    m[i] = { type: ADCMuxInputType.SingleEnded, channel: i };
    m[0x20 + i] = { type: ADCMuxInputType.SingleEnded, channel: 8 + i };
  }
  m[0x1e] = { type: ADCMuxInputType.Constant, voltage: 1.1 };
  m[0x1f] = { type: ADCMuxInputType.Constant, voltage: 0 };
  return m;
})();

/** ADC: ADCL 0x78, ADCH 0x79, ADCSRA 0x7A, ADCSRB 0x7B, ADMUX 0x7C, 16 channels. */
export const megaAdc: ADCConfig = {
  ADMUX: 0x7c,
  ADCSRA: 0x7a,
  ADCSRB: 0x7b,
  ADCL: 0x78,
  ADCH: 0x79,
  DIDR0: 0x7e,
  adcInterrupt: vec(MEGA_VECTORS.ADC),
  numChannels: 16,
  muxInputMask: 0x3f,
  muxChannels: megaAdcChannels,
  // REFS1:0 = 00 AREF, 01 AVCC, 10 internal 1.1 V, 11 internal 2.56 V (datasheet table 26-3).
  adcReferences: [ADCReference.AREF, ADCReference.AVCC, ADCReference.Internal1V1, ADCReference.Internal2V56],
};

/** TWI (I2C, SDA = D20, SCL = D21): registers 0xB8..0xBD. */
export const megaTwi: TWIConfig = {
  twiInterrupt: vec(MEGA_VECTORS.TWI),
  TWBR: 0xb8,
  TWSR: 0xb9,
  TWAR: 0xba,
  TWDR: 0xbb,
  TWCR: 0xbc,
  TWAMR: 0xbd,
};

/** EEPROM (4 kB): EECR 0x3F, EEDR 0x40, EEARL/H 0x41/0x42. */
export const megaEeprom: AVREEPROMConfig = {
  eepromReadyInterrupt: vec(MEGA_VECTORS.EE_READY),
  EECR: 0x3f,
  EEDR: 0x40,
  EEARL: 0x41,
  EEARH: 0x42,
  eraseCycles: 28800, // 1.8 ms at 16 MHz (datasheet: 3.4 ms for erase + write together)
  writeCycles: 28800,
};

/** Watchdog: WDTCSR 0x60, MCUSR 0x54. */
export const megaWatchdog: WatchdogConfig = {
  watchdogInterrupt: vec(MEGA_VECTORS.WDT),
  MCUSR: 0x54,
  WDTCSR: 0x60,
};

const ADIF = 0x10;

/**
 * On the chip, writing a 1 to ADIF clears it (so `ADCSRA |= _BV(ADSC)` clears a stale flag, and
 * enabling ADIE then waits for the new conversion). avr8js 0.21 instead stores the 1 and, when
 * ADIE is set, runs the ADC interrupt at once with the previous result. This restores the chip's
 * behaviour.
 */
export function patchAdcFlagClear(cpu: CPU, adc: AVRADC, config: ADCConfig): void {
  const irq = (adc as unknown as { ADC: Parameters<CPU['queueInterrupt']>[0] }).ADC;
  const hook = cpu.writeHooks[config.ADCSRA];
  cpu.writeHooks[config.ADCSRA] = (value, oldValue, addr, mask) => {
    let v = value;
    if (v & ADIF) {
      cpu.clearInterruptByFlag(irq, v);
      v &= ~ADIF;
    } else {
      v |= cpu.data[config.ADCSRA]! & ADIF;
    }
    const r = hook?.(v, oldValue, addr, mask);
    if (!r) cpu.data[config.ADCSRA] = v;
    return true;
  };
}
