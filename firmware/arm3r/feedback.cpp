#ifdef __AVR__
#include "feedback.h"

#include <avr/io.h>

#include "config.h"

static int32_t filt[ARM3R_JOINTS];
static uint8_t channel;
static bool converting;
static uint32_t last_ms;

static void start(uint8_t ch) {
  ADMUX = _BV(REFS0) | (ch & 0x07);  // AVCC reference, channel 0..7
  ADCSRB &= (uint8_t)~_BV(MUX5);
  ADCSRA = _BV(ADEN) | _BV(ADSC) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);  // 125 kHz ADC clock
  converting = true;
}

static uint16_t read_result() {
  uint16_t lo = ADCL;  // ADCL first: it locks ADCH until read
  uint16_t hi = ADCH;
  return (uint16_t)((hi << 8) | lo);
}

void feedback_init() {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    start(j);
    while (ADCSRA & _BV(ADSC)) {
    }
    filt[j] = (int32_t)read_result() * 16;
  }
  converting = false;
  channel = 0;
}

void feedback_poll(uint32_t now_ms) {
  if (converting) {
    if (ADCSRA & _BV(ADSC)) return;
    int32_t v = (int32_t)read_result() * 16;
    filt[channel] += (v - filt[channel]) / 8;
    converting = false;
    channel = (uint8_t)((channel + 1) % ARM3R_JOINTS);
  }
  if (now_ms != last_ms) {
    last_ms = now_ms;
    start(channel);
  }
}

int32_t feedback_adc_x16(uint8_t j) { return filt[j]; }
#endif
