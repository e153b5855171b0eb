/**
 * The Mega 2560 configuration, checked two ways: against avr-libc's own header (every vector and
 * register address), and by running small avr-gcc programs (test-support/virtual-arduino/avr-fixtures/) that exercise USART0, the
 * four 16-bit timers in servo PWM mode, Timer0's millis() interrupt, the ADC with MUX5, TWI with
 * an I2C LCD, and the EEPROM across a reset.
 */
import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';
import {
  MEGA_PORTS,
  MEGA_VECTORS,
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
} from './mega2560';
import { PulseMonitor } from './servo-pulses';
import { VirtualMega } from './virtual-mega';

const INCLUDE = '/usr/lib/avr/include/avr';

/** Symbol -> data-space address / vector number, from avr-libc's headers. */
function headerSymbols(): Map<string, number> {
  const text = ['iom2560.h', 'iomxx0_1.h'].map((f) => readFileSync(`${INCLUDE}/${f}`, 'utf8')).join('\n');
  const out = new Map<string, number>();
  for (const m of text.matchAll(/#define\s+(\w+)\s+_SFR_(IO|MEM)(?:8|16)\((0[xX][0-9a-fA-F]+)\)/g)) {
    out.set(m[1]!, parseInt(m[3]!, 16) + (m[2] === 'IO' ? 0x20 : 0));
  }
  for (const m of text.matchAll(/#define\s+(\w+)_vect\s+_VECTOR\((\d+)\)/g))
    out.set(`${m[1]}_vect`, Number(m[2]));
  return out;
}

describe.runIf(existsSync(`${INCLUDE}/iom2560.h`))('Mega 2560 configuration vs avr/iom2560.h', () => {
  const h = headerSymbols();
  const sym = (name: string) => {
    const v = h.get(name);
    if (v === undefined) throw new Error(`${name} not in the header`);
    return v;
  };

  it('every vector number', () => {
    for (const [name, n] of Object.entries(MEGA_VECTORS))
      expect([name, n]).toEqual([name, sym(`${name}_vect`)]);
  });

  it('timer register blocks, interrupt addresses (vector x 2) and TIMSK/TIFR', () => {
    const timers = {
      0: megaTimer0,
      1: megaTimer1,
      2: megaTimer2,
      3: megaTimer3,
      4: megaTimer4,
      5: megaTimer5,
    };
    for (const [n, t] of Object.entries(timers)) {
      expect(t.TCCRA).toBe(sym(`TCCR${n}A`));
      expect(t.TCCRB).toBe(sym(`TCCR${n}B`));
      expect(t.TCNT).toBe(sym(n === '0' || n === '2' ? `TCNT${n}` : `TCNT${n}L`));
      expect(t.OCRA).toBe(sym(n === '0' || n === '2' ? `OCR${n}A` : `OCR${n}AL`));
      expect(t.OCRB).toBe(sym(n === '0' || n === '2' ? `OCR${n}B` : `OCR${n}BL`));
      expect(t.TIMSK).toBe(sym(`TIMSK${n}`));
      expect(t.TIFR).toBe(sym(`TIFR${n}`));
      expect(t.ovfInterrupt).toBe(2 * sym(`TIMER${n}_OVF_vect`));
      expect(t.compAInterrupt).toBe(2 * sym(`TIMER${n}_COMPA_vect`));
      expect(t.compBInterrupt).toBe(2 * sym(`TIMER${n}_COMPB_vect`));
      if (t.bits === 16) {
        expect(t.TCCRC).toBe(sym(`TCCR${n}C`));
        expect(t.ICR).toBe(sym(`ICR${n}L`));
        expect(t.OCRC).toBe(sym(`OCR${n}CL`));
        expect(t.compCInterrupt).toBe(2 * sym(`TIMER${n}_COMPC_vect`));
        expect(t.captureInterrupt).toBe(2 * sym(`TIMER${n}_CAPT_vect`));
      }
    }
  });

  it('USART0, ADC, TWI, EEPROM, watchdog and ports', () => {
    expect(megaUsart0).toMatchObject({
      UCSRA: sym('UCSR0A'),
      UCSRB: sym('UCSR0B'),
      UCSRC: sym('UCSR0C'),
      UBRRL: sym('UBRR0L'),
      UBRRH: sym('UBRR0H'),
      UDR: sym('UDR0'),
      rxCompleteInterrupt: 2 * sym('USART0_RX_vect'),
      dataRegisterEmptyInterrupt: 2 * sym('USART0_UDRE_vect'),
      txCompleteInterrupt: 2 * sym('USART0_TX_vect'),
    });
    expect(megaAdc).toMatchObject({
      ADMUX: sym('ADMUX'),
      ADCSRA: sym('ADCSRA'),
      ADCSRB: sym('ADCSRB'),
      ADCL: sym('ADCL'),
      ADCH: sym('ADCL') + 1,
      DIDR0: sym('DIDR0'),
      adcInterrupt: 2 * sym('ADC_vect'),
    });
    expect(megaTwi).toMatchObject({
      TWBR: sym('TWBR'),
      TWSR: sym('TWSR'),
      TWAR: sym('TWAR'),
      TWDR: sym('TWDR'),
      TWCR: sym('TWCR'),
      TWAMR: sym('TWAMR'),
      twiInterrupt: 2 * sym('TWI_vect'),
    });
    expect(megaEeprom).toMatchObject({
      EECR: sym('EECR'),
      EEDR: sym('EEDR'),
      EEARL: sym('EEARL'),
      EEARH: sym('EEARL') + 1,
      eepromReadyInterrupt: 2 * sym('EE_READY_vect'),
    });
    expect(megaWatchdog).toEqual({
      WDTCSR: sym('WDTCSR'),
      MCUSR: sym('MCUSR'),
      watchdogInterrupt: 2 * sym('WDT_vect'),
    });
    for (const [name, p] of Object.entries(MEGA_PORTS)) {
      expect([name, p.PIN, p.DDR, p.PORT]).toEqual([
        name,
        sym(`PIN${name}`),
        sym(`DDR${name}`),
        sym(`PORT${name}`),
      ]);
    }
  });
});

describe('megaPin (variants/mega/pins_arduino.h)', () => {
  it('maps the pins the firmware and the fixtures use', () => {
    expect(megaPin(0)).toEqual({ port: 'E', bit: 0 });
    expect(megaPin(2)).toEqual({ port: 'E', bit: 4 });
    expect(megaPin(5)).toEqual({ port: 'E', bit: 3 });
    expect(megaPin(11)).toEqual({ port: 'B', bit: 5 });
    expect(megaPin(13)).toEqual({ port: 'B', bit: 7 });
    expect(megaPin(21)).toEqual({ port: 'D', bit: 0 });
    expect(megaPin(44)).toEqual({ port: 'L', bit: 5 });
    expect(megaPin(54)).toEqual({ port: 'F', bit: 0 });
    expect(megaPin(69)).toEqual({ port: 'K', bit: 7 });
  });

  it('rejects pins the board does not have', () => {
    expect(() => megaPin(70)).toThrow(/pins are 0\.\.69/);
    expect(() => megaPin(1.5)).toThrow(RangeError);
  });
});

/** Runs a fixture, collecting its lines. */
function boot(name: Parameters<typeof buildFixture>[0]) {
  const vm = new VirtualMega(buildFixture(name));
  const lines: { text: string; ms: number }[] = [];
  vm.serial.onLine((text, cycle) => lines.push({ text, ms: cycle / 16_000 }));
  expect(vm.runUntil(() => lines.length > 0, 50)).toBe(true);
  return { vm, lines };
}

describe('USART0 at 115200 baud', () => {
  it('boots, receives by interrupt and transmits, paced one byte time (86.8 us) per byte', () => {
    const { vm, lines } = boot('uart_echo');
    expect(lines[0]!.text).toBe('ready');
    expect(vm.serial.firmwareBaud).toBeCloseTo(117_647, 0); // UBRR 16 with U2X, as the Arduino core
    const got: number[] = [];
    vm.serial.onByte((_b, cycle) => got.push(cycle));
    const t0 = vm.cycles;
    vm.serial.write('abcdefghij\n');
    vm.runMs(5);
    expect(lines[1]!.text).toBe('ABCDEFGHIJ');
    // The 11th echoed byte leaves when the 11th host byte has arrived (11 x 1388.9 cycles) and
    // reaches the host one firmware character time (1360 cycles) later, plus the RX and UDRE
    // handlers and the main loop between them (under 25 us).
    const last = got[got.length - 1]! - t0;
    expect(last).toBeGreaterThan(11 * 1388.9 + 1360);
    expect(last).toBeLessThan(11 * 1388.9 + 1360 + 400);
    expect(vm.serial.stats).toMatchObject({ queued: 11, delivered: 11, overruns: 0, droppedReceiverOff: 0 });
  });

  it('a reset drops bytes in flight, reboots (banner again), and counts continue', () => {
    const { vm, lines } = boot('uart_echo');
    vm.serial.write('x');
    vm.runMs(1);
    const before = vm.cycles;
    vm.reset();
    expect(vm.cycles).toBe(before);
    expect(vm.resetCause).toBe('external');
    vm.runMs(2);
    expect(lines.map((l) => l.text)).toEqual(['ready', 'Xready']);
  });
});

describe('Timers 1, 3, 4, 5 in mode 14 at prescaler 8 (servo PWM)', () => {
  // The twelve compare outputs in fixture order: OC1A/B/C, OC3A/B/C, OC4A/B/C, OC5A/B/C.
  const pins = [11, 12, 13, 5, 2, 3, 6, 7, 8, 46, 45, 44];

  it('each OCnx pin pulses 1000 + 100 k us every 20 ms, to within 0.5 us', () => {
    const { vm } = boot('pwm');
    const mon = new PulseMonitor(vm, pins, { history: true });
    vm.runMs(100);
    pins.forEach((pin, k) => {
      const h = mon.history(pin);
      expect([pin, h.length >= 4]).toEqual([pin, true]);
      for (const p of h.slice(1)) {
        expect(Math.abs(p.widthUs - (1000 + 100 * k))).toBeLessThanOrEqual(0.5);
        expect(Math.abs(p.periodUs! - 20_000)).toBeLessThanOrEqual(0.5);
      }
    });
  });

  it('a new OCR1A takes effect at the next frame (double-buffered at BOTTOM), in 0.5 us steps', () => {
    const { vm } = boot('pwm');
    const mon = new PulseMonitor(vm, [11], { history: true });
    vm.runMs(30);
    vm.serial.write('s');
    vm.runMs(45);
    const widths = mon.history(11).map((p) => p.widthUs);
    expect(widths.some((w) => Math.abs(w - 1000) <= 0.5)).toBe(true);
    expect(Math.abs(widths[widths.length - 1]! - 1500.5)).toBeLessThanOrEqual(0.5);
  });

  it("Timer0's overflow (millis) and Timer5's compare C interrupts run at their rates", () => {
    const { vm, lines } = boot('pwm');
    vm.runMs(200);
    vm.serial.write('t');
    vm.runMs(2);
    const [ovf, compc] = lines[1]!.text.split(' ').map(Number);
    const ms = vm.cycles / 16_000 - 1.5; // when 't' was read, about
    expect(Math.abs(ovf! - ms / 1.024)).toBeLessThanOrEqual(2); // 64 x 256 cycles = 1.024 ms
    expect(compc).toBe(10); // compare C at 2.1 ms into each 20 ms frame: 10 of them by 201 ms
  });
});

describe('ADC', () => {
  it('reads A0..A2, A8 and A15 (MUX5) and the bandgap, by polling and by interrupt', () => {
    const { vm, lines } = boot('adc');
    vm.analog[0] = 2.5;
    vm.analog[1] = 0;
    vm.analog[2] = (cycle) => (cycle > 0 ? 5 : 0);
    vm.analog[8] = 1.0;
    vm.analog[15] = 4.99;
    vm.analog[3] = 3.3;
    vm.serial.write('r');
    vm.runMs(3);
    vm.serial.write('i');
    vm.runMs(2);
    expect(lines[1]!.text).toBe('512 0 1023 204 1021 225');
    expect(lines[2]!.text).toBe('675'); // a fresh conversion, not the stale result (ADIF cleared by writing 1)
  });
});

describe('TWI with an I2C LCD, and the EEPROM', () => {
  it('shows the text, NACKs an absent address, takes the 100 kHz bus time, and keeps EEPROM over a reset', () => {
    const { vm, lines } = boot('twi_lcd');
    vm.runMs(40);
    expect(lines.map((l) => l.text)).toEqual(['ready 255', 'nack 32', expect.stringMatching(/^done \d+$/)]);
    expect(vm.lcd!.text()).toEqual(['Hello, Mega!    ', 'angle 12.34     ']);
    // 60 one-nibble transactions of (start + address + 3 bytes + stop) = 38 bit times at 10 us.
    const ms = Number(lines[2]!.text.split(' ')[1]);
    expect(ms).toBeGreaterThanOrEqual(22);
    expect(ms).toBeLessThanOrEqual(24);
    expect(vm.i2c.statistics.nacks).toBe(1);
    vm.reset();
    vm.runMs(2);
    expect(lines[3]!.text).toBe('ready 0'); // the boot counter in EEPROM byte 0 went 0xFF -> 0x00
    expect(vm.eeprom[0]).toBe(1);
  });
});

describe('reset causes and the receiver', () => {
  it('loses bytes sent before RXEN0, and restarts the whole chip on a watchdog reset (WDRF)', () => {
    const vm = new VirtualMega(buildFixture('wdt'));
    const lines: string[] = [];
    vm.serial.onLine((l) => lines.push(l));
    vm.serial.write('ab'); // arrive at 87 and 174 us, while the fixture still waits 1 ms
    vm.runMs(3);
    expect(vm.serial.stats.droppedReceiverOff).toBe(2);
    expect(lines).toEqual(['boot 1']); // MCUSR = PORF at power-on
    const seen: string[] = [];
    vm.onReset((cause) => seen.push(cause));
    vm.serial.write('w');
    vm.runMs(25); // 15 ms watchdog (avr8js: 128 kHz oscillator, 2048 cycles) + the 1 ms wait
    expect(seen).toEqual(['watchdog']);
    expect(vm.resetCause).toBe('watchdog');
    expect(lines).toEqual(['boot 1', 'wdt', 'boot 8']);
    vm.reset();
    vm.runMs(3);
    expect(lines.at(-1)).toBe('boot 2'); // EXTRF: the reset pin (a host opening the port)
  });

  it('starts from a given EEPROM image', () => {
    const eeprom = new Uint8Array([41]);
    const vm = new VirtualMega(buildFixture('twi_lcd'), { eeprom, lcdAddress: null });
    const lines: string[] = [];
    vm.serial.onLine((l) => lines.push(l));
    vm.runMs(5);
    expect(lines[0]).toBe('ready 41');
    expect(vm.eeprom[0]).toBe(42);
    expect(vm.lcd).toBeNull();
  });
});
