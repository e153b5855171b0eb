/**
 * A 16x2 character LCD (HD44780) on the common I2C backpack (PCF8574), decoded from the bytes the
 * firmware writes, giving the text the real display would show.
 *
 * Backpack wiring (the usual one): P0 = RS, P1 = RW, P2 = EN, P3 = backlight, P4..P7 = D4..D7.
 * The HD44780 latches a nibble on EN's falling edge, with RS and the data lines as they were
 * while EN was high. It powers up in 8-bit mode: with only D4..D7 wired, each nibble is then a
 * whole instruction (D0..D3 read as 0), until function set with DL = 0 switches it to 4-bit,
 * where an instruction or character is two nibbles, high first. The usual init (0x3, 0x3, 0x3,
 * 0x2) resynchronises from any state. Instructions (HD44780U datasheet, table 6): clear 0x01,
 * home 0x02, entry mode 0x04 | I/D<<1 | S, display 0x08 | D<<2 | C<<1 | B, shift 0x10 | S/C<<3 |
 * R/L<<2, function set 0x20 | DL<<4 | N<<3 | F<<2, CGRAM address 0x40 | a, DDRAM address 0x80 | a.
 * Execution times are not modelled (the busy flag always reads clear).
 *
 * The display keeps its state when the MCU resets (it is powered by the board, not reset by it).
 */
import type { I2cDevice } from './i2c-bus';

const RS = 0x01;
const RW = 0x02;
const EN = 0x04;
const BACKLIGHT = 0x08;

/** Character ROM A00 (the common one) where it differs from ASCII, for the codes we show. */
const ROM_A00: Record<number, string> = {
  0x5c: '¥',
  0x7e: '→',
  0x7f: '←',
  0xa5: '·',
  0xdf: '°',
  0xe4: 'µ',
  0xf4: 'Ω',
};

export interface LcdSnapshot {
  /** The visible text, one string of `columns` characters per row. */
  readonly lines: readonly string[];
  readonly displayOn: boolean;
  readonly backlight: boolean;
  readonly cursor: {
    readonly row: number;
    readonly col: number;
    readonly visible: boolean;
    readonly blink: boolean;
  };
}

/** The HD44780 controller itself: instructions and characters in, display contents out. */
export class Hd44780 {
  /** 80 bytes of display RAM: row 0 at addresses 0x00..0x27, row 1 at 0x40..0x67. */
  readonly ddram = new Uint8Array(80).fill(0x20);
  readonly cgram = new Uint8Array(64);
  private addr = 0; // DDRAM index 0..79, or CGRAM address 0..63
  private toCgram = false;
  private increment = true;
  private shiftOnWrite = false;
  private shift = 0;
  private eightBit = true;
  private pendingHigh: number | null = null;
  twoLines = false;
  displayOn = false;
  cursorOn = false;
  blinkOn = false;
  /** Characters and instructions received, for tests and figures. */
  writes = 0;

  constructor(
    readonly columns = 16,
    readonly rows = 2,
  ) {}

  /** One bus transfer: a nibble (4-bit mode, or an instruction in 8-bit mode with D0..D3 = 0). */
  nibble(rs: boolean, n: number): void {
    if (this.eightBit) {
      this.transfer(rs, (n & 0xf) << 4);
      return;
    }
    if (this.pendingHigh === null) {
      this.pendingHigh = n & 0xf;
      return;
    }
    const v = (this.pendingHigh << 4) | (n & 0xf);
    this.pendingHigh = null;
    this.transfer(rs, v);
  }

  /** A whole byte, as an 8-bit bus or a decoded pair of nibbles delivers it. */
  transfer(rs: boolean, v: number): void {
    this.writes++;
    if (rs) this.data(v);
    else this.instruction(v);
  }

  private ddramIndex(a: number): number {
    // One-line mode: 0x00..0x4F; two-line: 0x00..0x27 and 0x40..0x67.
    if (!this.twoLines) return a % 80;
    return a >= 0x40 ? 40 + ((a - 0x40) % 40) : a % 40;
  }

  /** Moves the address counter one place (DDRAM: row 0 runs on into row 1 and back). */
  private move(forward: boolean): void {
    if (this.toCgram) this.addr = (this.addr + (forward ? 1 : 63)) & 63;
    else this.addr = (this.addr + (forward ? 1 : 79)) % 80;
  }

  private step(): void {
    this.move(this.increment);
    if (this.shiftOnWrite && !this.toCgram) this.shift = (this.shift + (this.increment ? 1 : 39)) % 40;
  }

  private data(v: number): void {
    if (this.toCgram) this.cgram[this.addr] = v & 0x1f;
    else this.ddram[this.addr] = v;
    this.step();
  }

  private instruction(v: number): void {
    if (v & 0x80) {
      this.toCgram = false;
      this.addr = this.ddramIndex(v & 0x7f);
    } else if (v & 0x40) {
      this.toCgram = true;
      this.addr = v & 0x3f;
    } else if (v & 0x20) {
      this.eightBit = (v & 0x10) !== 0;
      this.pendingHigh = null;
      this.twoLines = (v & 0x08) !== 0;
    } else if (v & 0x10) {
      const right = (v & 0x04) !== 0;
      if (v & 0x08) this.shift = (this.shift + (right ? -1 : 1) + 40) % 40;
      else this.move(right);
    } else if (v & 0x08) {
      this.displayOn = (v & 0x04) !== 0;
      this.cursorOn = (v & 0x02) !== 0;
      this.blinkOn = (v & 0x01) !== 0;
    } else if (v & 0x04) {
      this.increment = (v & 0x02) !== 0;
      this.shiftOnWrite = (v & 0x01) !== 0;
    } else if (v & 0x02) {
      this.toCgram = false;
      this.addr = 0;
      this.shift = 0;
    } else if (v & 0x01) {
      this.ddram.fill(0x20);
      this.toCgram = false;
      this.addr = 0;
      this.shift = 0;
      this.increment = true;
    }
  }

  /** The character a display code shows: ASCII, a few ROM A00 symbols, '□' for the rest. */
  static glyph(code: number): string {
    const rom = ROM_A00[code];
    if (rom) return rom;
    if (code >= 0x20 && code < 0x7e) return String.fromCharCode(code);
    return '□';
  }

  /** The visible rows (display shift applied), whether or not the display is switched on. */
  lines(): string[] {
    const out: string[] = [];
    for (let r = 0; r < this.rows; r++) {
      let s = '';
      for (let c = 0; c < this.columns; c++) {
        const i = this.twoLines ? r * 40 + ((c + this.shift) % 40) : r === 0 ? (c + this.shift) % 80 : -1;
        s += i < 0 ? ' ' : Hd44780.glyph(this.ddram[i]!);
      }
      out.push(s);
    }
    return out;
  }

  get cursor(): { row: number; col: number } {
    if (this.toCgram) return { row: 0, col: 0 };
    const row = this.twoLines && this.addr >= 40 ? 1 : 0;
    return { row, col: (this.addr - row * 40 - this.shift + 40) % 40 };
  }
}

/** The PCF8574 backpack: an I2C device whose port pins drive the HD44780's RS, RW, EN, D4..D7. */
export class I2cLcd implements I2cDevice {
  readonly controller: Hd44780;
  private pins = 0xff; // the PCF8574 powers up with its pins high (weak pull-ups)

  constructor(columns = 16, rows = 2) {
    this.controller = new Hd44780(columns, rows);
  }

  write(byte: number): boolean {
    const prev = this.pins;
    this.pins = byte & 0xff;
    if (prev & EN && !(byte & EN) && !(prev & RW)) {
      this.controller.nibble((prev & RS) !== 0, prev >> 4);
    }
    return true;
  }

  read(): number {
    // Reading the port returns the pins; D7 (busy flag) reads clear because the latch drives it.
    return this.pins & 0x7f;
  }

  get backlight(): boolean {
    return (this.pins & BACKLIGHT) !== 0;
  }

  snapshot(): LcdSnapshot {
    const c = this.controller;
    return {
      lines: c.lines(),
      displayOn: c.displayOn,
      backlight: this.backlight,
      cursor: { ...c.cursor, visible: c.cursorOn, blink: c.blinkOn },
    };
  }

  /** The text as it reads on the glass: the visible rows when the display is on, blank when off. */
  text(): string[] {
    const c = this.controller;
    return c.displayOn ? c.lines() : c.lines().map((l) => ' '.repeat(l.length));
  }
}
