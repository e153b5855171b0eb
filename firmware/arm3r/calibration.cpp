#include "calibration.h"

int32_t div_round(int32_t a, int32_t b) { return a >= 0 ? (a + b / 2) / b : -((-a + b / 2) / b); }

int32_t cal_servo_angle(const JointCal *c, int32_t theta) { return (int32_t)c->dir * (theta - c->offset); }

int32_t cal_correction(const JointCal *c, int32_t u) {
  const int32_t lo = -(CAL_TABLE / 2) * (int32_t)CAL_TABLE_STEP;
  const int32_t hi = (CAL_TABLE / 2) * (int32_t)CAL_TABLE_STEP;
  if (u <= lo) return (int32_t)c->corr[0] * 100;
  if (u >= hi) return (int32_t)c->corr[CAL_TABLE - 1] * 100;
  int32_t k = (u - lo) / CAL_TABLE_STEP;  // 0..CAL_TABLE-2
  int32_t r = (u - lo) - k * CAL_TABLE_STEP;
  int32_t c0 = (int32_t)c->corr[k] * 100, c1 = (int32_t)c->corr[k + 1] * 100;
  return c0 + div_round((c1 - c0) * r, CAL_TABLE_STEP);
}

int32_t cal_pulse_centi_us(const JointCal *c, int32_t theta) {
  int32_t u = cal_servo_angle(c, theta);
  // uspd (0.01 us/deg) * u (0.01 deg) is in 1e-4 us; divide by 100 for 0.01 us.
  return (int32_t)c->center * 100 + div_round((int32_t)c->uspd * u, 100) + cal_correction(c, u);
}

static uint16_t clamp_ticks(int32_t ticks) {
  if (ticks < 2 * ARM3R_PULSE_MIN_US) ticks = 2 * ARM3R_PULSE_MIN_US;
  if (ticks > 2 * ARM3R_PULSE_MAX_US) ticks = 2 * ARM3R_PULSE_MAX_US;
  return (uint16_t)ticks;
}

uint16_t cal_ticks(const JointCal *c, int32_t theta) {
  return clamp_ticks(div_round(cal_pulse_centi_us(c, theta), 50));  // 0.5 us = 50 centi-us
}

uint16_t cal_ticks_us(uint16_t us) { return clamp_ticks(2 * (int32_t)us); }

int32_t cal_feedback_angle(const JointCal *c, int32_t adc_x16) {
  int32_t lo = (int32_t)c->fb_lo * 16, span = ((int32_t)c->fb_hi - (int32_t)c->fb_lo) * 16;
  if (span == 0) return c->offset;
  // u = -90 + 180 * (adc - lo) / (hi - lo), in 0.01 deg; span may be negative (reversed pot).
  int32_t num = 18000 * (adc_x16 - lo);
  int32_t u = span > 0 ? div_round(num, span) : div_round(-num, -span);
  u -= 9000;
  return (int32_t)c->offset + (int32_t)c->dir * u;
}
