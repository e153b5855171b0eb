import { describe, expect, it } from 'vitest';
import { Hd44780, I2cLcd } from './lcd';

/** Writes a byte to the backpack as a driver does: data nibble with EN high, then EN low. */
function send(lcd: I2cLcd, v: number, rs: boolean, nibbleOnly = false): void {
  const ctl = 0x08 | (rs ? 0x01 : 0);
  const nib = (n: number) => {
    lcd.write((n << 4) | ctl);
    lcd.write((n << 4) | ctl | 0x04);
    lcd.write((n << 4) | ctl);
  };
  nib(v >> 4);
  if (!nibbleOnly) nib(v & 0xf);
}

function init(lcd: I2cLcd): void {
  for (const n of [0x30, 0x30, 0x30, 0x20]) send(lcd, n, false, true);
  for (const c of [0x28, 0x0c, 0x01, 0x06]) send(lcd, c, false);
}

const print = (lcd: I2cLcd, s: string) => [...s].forEach((ch) => send(lcd, ch.charCodeAt(0), true));

describe('I2cLcd (PCF8574 + HD44780)', () => {
  it('decodes the 4-bit init sequence and text on both rows', () => {
    const lcd = new I2cLcd();
    init(lcd);
    print(lcd, 'Idle J1 90.00');
    send(lcd, 0xc0, false);
    print(lcd, 'err 24');
    expect(lcd.text()).toEqual(['Idle J1 90.00   ', 'err 24          ']);
    expect(lcd.snapshot().backlight).toBe(true);
    expect(lcd.snapshot().cursor).toEqual({ row: 1, col: 6, visible: false, blink: false });
  });

  it('shows nothing while the display is off, and keeps the text', () => {
    const lcd = new I2cLcd();
    init(lcd);
    print(lcd, 'hi');
    send(lcd, 0x08, false);
    expect(lcd.text()[0]).toBe(' '.repeat(16));
    send(lcd, 0x0c, false);
    expect(lcd.text()[0]).toBe('hi' + ' '.repeat(14));
  });

  it('resynchronises when the MCU restarts mid-byte (the LCD keeps power)', () => {
    const lcd = new I2cLcd();
    init(lcd);
    send(lcd, 0x48, true, true); // half of an 'H': the MCU resets here
    init(lcd);
    print(lcd, 'ok');
    expect(lcd.text()[0]).toBe('ok' + ' '.repeat(14));
  });

  it('clear, home, addressing past column 16, display shift and custom characters', () => {
    const c = new Hd44780();
    const cmd = (v: number) => c.transfer(false, v);
    const put = (s: string) => [...s].forEach((ch) => c.transfer(true, ch.charCodeAt(0)));
    cmd(0x38); // 8-bit, 2 lines
    cmd(0x0c);
    put('0123456789ABCDEFGHIJ');
    expect(c.lines()[0]).toBe('0123456789ABCDEF');
    cmd(0x18); // shift display left
    expect(c.lines()[0]).toBe('123456789ABCDEFG');
    cmd(0x02); // home: shift back to 0
    expect(c.lines()[0]).toBe('0123456789ABCDEF');
    cmd(0x40); // CGRAM 0
    for (let i = 0; i < 8; i++) c.transfer(true, 0x1f);
    cmd(0x80 | 0x45);
    c.transfer(true, 0);
    c.transfer(true, 0xdf);
    expect(c.lines()[1]).toBe('     □°         ');
    expect(Array.from(c.cgram.subarray(0, 8))).toEqual(new Array(8).fill(0x1f));
    cmd(0x01);
    expect(c.lines()).toEqual([' '.repeat(16), ' '.repeat(16)]);
  });

  it('ignores reads (RW high) and bytes without an EN falling edge', () => {
    const lcd = new I2cLcd();
    init(lcd);
    lcd.write(0x4a | 0x04); // EN high with RW high
    lcd.write(0x4a);
    lcd.write(0x49); // no EN
    expect(lcd.text()[0]).toBe(' '.repeat(16));
  });
});
