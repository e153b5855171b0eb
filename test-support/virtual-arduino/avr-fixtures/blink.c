/* Fixture: the Arduino IDE's Blink on a Mega, in avr-libc: the "L" LED (pin 13, PB7) on for
 * 250 ms, off for 250 ms, for ever. A student's own program, for the flashing tests. */
#define F_CPU 16000000UL
#include <avr/io.h>
#include <util/delay.h>

int main(void) {
  DDRB |= _BV(PB7);
  for (;;) {
    PORTB ^= _BV(PB7);
    _delay_ms(250);
  }
}
