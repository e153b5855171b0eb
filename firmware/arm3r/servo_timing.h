// Servo PWM timing, pure so the host tests can check it: the timers' period and when the compare
// outputs may be connected to or disconnected from the pins (servo.cpp does the switching).
//
// The timers run in fast PWM mode 14 (TOP = ICR): an output, while connected, is set at BOTTOM
// and cleared on the compare match at count OCR, so the pin is high for OCR + 1 counts. The
// overflow flag is set at TOP and the counter reaches BOTTOM (the pin goes high) one timer count,
// 8 CPU cycles, later, sooner than any interrupt handler can run. A disconnected output keeps its
// internal OCnx state, and connecting it shows that state on the pin at once. So switching in the
// overflow interrupt cut a pulse just begun into a runt of about 2 us when disconnecting, and
// when connecting showed the state left high by the last disconnection, starting a pulse late.
// Switched only while every pin is low, after the longest pulse's compare match and well before
// TOP, neither happens: off means no pulse, and on starts with a whole one at the next BOTTOM.
#ifndef ARM3R_SERVO_TIMING_H
#define ARM3R_SERVO_TIMING_H

#include "config.h"
#include "platform.h"

#define SERVO_TOP 39999u                              // 40000 counts of 0.5 us = 20 ms
#define SERVO_MAX_TICKS (2u * ARM3R_PULSE_MAX_US)     // the largest OCR the firmware writes
#define SERVO_SWITCH_FROM (SERVO_MAX_TICKS + 200u)    // every pulse has ended (100 us margin)
#define SERVO_SWITCH_UNTIL (SERVO_TOP - 200u)         // and TOP is at least 100 us away

// Whether the compare outputs may be switched with the counter at `tcnt` (both timers count in
// step). The window is 17.3 ms of each 20 ms period, so a main loop that checks on every pass
// switches within the period it was asked in.
inline bool servo_can_switch(uint16_t tcnt) { return tcnt >= SERVO_SWITCH_FROM && tcnt <= SERVO_SWITCH_UNTIL; }

#endif
