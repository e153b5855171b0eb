#ifdef __AVR__
#include "servo.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "servo_timing.h"

static volatile uint8_t frames;
static volatile bool enabled, apply_pending;

static void apply_outputs() {
  if (enabled) {
    TCCR1A |= _BV(COM1A1) | _BV(COM1B1);  // non-inverting: high from BOTTOM to the compare match
    TCCR3A |= _BV(COM3A1) | _BV(COM3B1);
  } else {
    TCCR1A &= (uint8_t)~(_BV(COM1A1) | _BV(COM1B1));
    TCCR3A &= (uint8_t)~(_BV(COM3A1) | _BV(COM3B1));
  }
}

// At TOP, once per 20 ms frame: the motion clock. (Not where the outputs are switched: by the
// time a handler runs the pins have gone high at BOTTOM; see servo_timing.h.)
ISR(TIMER1_OVF_vect) { frames++; }

// With interrupts off: switch the outputs if every pin is low now (servo_timing.h).
static void try_apply() {
  if (apply_pending && servo_can_switch(TCNT1)) {
    apply_outputs();
    apply_pending = false;
  }
}

void servo_init() {
  // Pins low and outputs, so a disconnected compare output leaves the signal line low.
  PORTB &= (uint8_t)~(_BV(PB5) | _BV(PB6));
  DDRB |= _BV(PB5) | _BV(PB6);
  PORTE &= (uint8_t)~(_BV(PE3) | _BV(PE4));
  DDRE |= _BV(PE3) | _BV(PE4);

  // Stop both timers' prescaler while setting up, so they start in step.
  GTCCR = _BV(TSM) | _BV(PSRSYNC);
  TCCR1A = _BV(WGM11);  // mode 14: WGM13..0 = 1110, compare outputs off for now
  TCCR1B = _BV(WGM13) | _BV(WGM12) | _BV(CS11);
  ICR1 = SERVO_TOP;
  OCR1A = 3000;  // 1500 us until told otherwise
  OCR1B = 3000;
  TCNT1 = 0;
  TCCR3A = _BV(WGM31);
  TCCR3B = _BV(WGM33) | _BV(WGM32) | _BV(CS31);
  ICR3 = SERVO_TOP;
  OCR3A = 3000;
  OCR3B = 3000;
  TCNT3 = 0;
  TIFR1 = _BV(TOV1);
  TIMSK1 = _BV(TOIE1);
  GTCCR = 0;  // release the prescaler: both timers count from 0 together
}

void servo_set_ticks(uint8_t channel, uint16_t ticks) {
  // OCRn is double-buffered in mode 14 (updated at BOTTOM): no glitch mid-pulse. The 16-bit
  // write uses the shared TEMP register, so keep interrupts out of it.
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    switch (channel) {
      case 0: OCR1A = ticks; break;
      case 1: OCR1B = ticks; break;
      case 2: OCR3A = ticks; break;
      default: OCR3B = ticks; break;
    }
  }
}

void servo_enable(bool on) {
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    enabled = on;
    apply_pending = true;
    try_apply();
  }
}

void servo_poll() {
  if (!apply_pending) return;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { try_apply(); }
}

bool servo_enabled() { return enabled; }

// Frames are computed late in the period, in the last SERVO_WINDOW counts before TOP, so that
// the compare registers are written just before the BOTTOM that loads them: a command reaches
// the pins at the next pulse, not one frame later.
#define SERVO_WINDOW 6000u  // 3 ms
static uint8_t computed;     // frames handed out (wraps with frames)

// Frames begun (TOPs passed), counting one whose interrupt has not run yet; and the count then.
static uint8_t frames_begun(uint16_t *tcnt) {
  uint8_t total;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    total = frames;
    *tcnt = TCNT1;
    if (TIFR1 & _BV(TOV1)) {  // TOP passed, its interrupt not yet run
      total++;
      *tcnt = 0;
    }
  }
  return total;
}

uint8_t servo_take_frames() {
  uint16_t t;
  uint8_t total = frames_begun(&t);
  uint8_t target = (uint8_t)(total + (t >= SERVO_TOP + 1 - SERVO_WINDOW ? 1 : 0));
  uint8_t due = (uint8_t)(target - computed);
  if (due > 0x80) due = 0;  // never negative
  computed = (uint8_t)(computed + due);
  return due;
}

// A frame handed out in the window before TOP is for the pulse that begins at the BOTTOM after
// it: until that TOP, `computed` is one ahead of the frames begun. Wait for it (the counters
// wrap together; a difference above 0x80 is not ahead). The BOTTOM that loads the compare
// registers is one timer count (8 cycles) after TOP, so once TOP has passed, the pulse has begun
// before anything the caller does next reaches a pin or the UART. The bound (10,000 polls of a
// few dozen cycles each, well over the 3 ms) only guards against a stopped timer.
void servo_settle() {
  for (uint16_t i = 0; i < 10000; i++) {
    uint16_t t;
    uint8_t ahead = (uint8_t)(computed - frames_begun(&t));
    if (ahead == 0 || ahead > 0x80) return;
  }
}
#endif
