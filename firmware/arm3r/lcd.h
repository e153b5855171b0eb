// LCD: a 16x2 HD44780 behind a PCF8574 I2C backpack (P0 RS, P1 RW, P2 E, P3 backlight,
// P4..P7 D4..D7), our own small driver over Wire. The screen is updated incrementally: lcd_step
// sends at most one character or cursor move (one short I2C transaction, about 0.45 ms at
// 100 kHz), so motion never waits for the display. AVR only.
#ifndef ARM3R_LCD_H
#define ARM3R_LCD_H

#include <stdint.h>

#include "display.h"

bool lcd_init();  // blocks about 60 ms; false when no backpack answers (the LCD is then skipped)
// Bring the screen one step closer to want (32 characters).
bool lcd_step(const char want[DISPLAY_COLS * DISPLAY_ROWS]);  // true when it sent something

#endif
