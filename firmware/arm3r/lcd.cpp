#ifdef __AVR__
#include "lcd.h"

#include <Arduino.h>
#include <Wire.h>

#include "config.h"

#define LCD_RS 0x01
#define LCD_E 0x04
#define LCD_BL 0x08

static bool present;
static char shown[DISPLAY_COLS * DISPLAY_ROWS];
static uint8_t cursor;  // DDRAM position we believe the LCD is at (index 0..31), 0xFF unknown
static uint8_t scan;

// One byte to the HD44780 as two nibbles, each latched by an E pulse: one I2C transaction.
static bool send(uint8_t value, uint8_t rs) {
  uint8_t hi = (uint8_t)((value & 0xF0) | LCD_BL | rs), lo = (uint8_t)((value << 4) | LCD_BL | rs);
  Wire.beginTransmission(ARM3R_LCD_ADDR);
  Wire.write(hi | LCD_E);
  Wire.write(hi);
  Wire.write(lo | LCD_E);
  Wire.write(lo);
  return Wire.endTransmission() == 0;
}

static void nibble(uint8_t n) {
  uint8_t v = (uint8_t)((n << 4) | LCD_BL);
  Wire.beginTransmission(ARM3R_LCD_ADDR);
  Wire.write(v | LCD_E);
  Wire.write(v);
  Wire.endTransmission();
}

bool lcd_init() {
  Wire.begin();
  Wire.setClock(100000);
  Wire.setWireTimeout(3000, true);  // a stuck bus must never hang the firmware
  Wire.beginTransmission(ARM3R_LCD_ADDR);
  present = Wire.endTransmission() == 0;
  if (!present) return false;
  delay(50);  // HD44780: more than 40 ms after power-up
  nibble(0x3);
  delay(5);
  nibble(0x3);
  delay(5);
  nibble(0x3);
  delayMicroseconds(150);
  nibble(0x2);        // 4-bit interface
  send(0x28, 0);      // 2 lines, 5x8 font
  send(0x0C, 0);      // display on, no cursor
  send(0x06, 0);      // entry mode: increment
  send(0x01, 0);      // clear
  delay(2);
  for (uint8_t i = 0; i < DISPLAY_COLS * DISPLAY_ROWS; i++) shown[i] = ' ';
  cursor = 0;
  scan = 0;
  return true;
}

bool lcd_step(const char want[DISPLAY_COLS * DISPLAY_ROWS]) {
  if (!present) return false;
  for (uint8_t k = 0; k < DISPLAY_COLS * DISPLAY_ROWS; k++) {
    uint8_t i = (uint8_t)((scan + k) % (DISPLAY_COLS * DISPLAY_ROWS));
    if (shown[i] == want[i]) continue;
    scan = i;
    if (cursor != i) {
      uint8_t addr = (uint8_t)((i < DISPLAY_COLS ? 0x00 : 0x40) + i % DISPLAY_COLS);
      cursor = send((uint8_t)(0x80 | addr), 0) ? i : 0xFF;
      return true;
    }
    if (send((uint8_t)want[i], LCD_RS)) {
      shown[i] = want[i];
      // The HD44780 moves on by itself, but not from the end of line 1 to line 2.
      cursor = (i + 1) % DISPLAY_COLS == 0 ? 0xFF : (uint8_t)(i + 1);
    } else {
      cursor = 0xFF;
    }
    return true;
  }
  return false;
}
#endif
