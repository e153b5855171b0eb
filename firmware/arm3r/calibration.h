// Calibration maths (docs/protocol.md section 5.4): joint angle to servo pulse, potentiometer
// ADC counts to joint angle. Pure integer arithmetic, identical on the AVR and the host.
#ifndef ARM3R_CALIBRATION_H
#define ARM3R_CALIBRATION_H

#include "settings.h"

// Servo angle u (0.01 deg) of joint angle theta (0.01 deg): u = dir * (theta - offset).
int32_t cal_servo_angle(const JointCal *c, int32_t theta);
// Correction (0.01 us) at servo angle u (0.01 deg): linear between the table points.
int32_t cal_correction(const JointCal *c, int32_t u);
// Pulse width in 0.01 us before the absolute clamp.
int32_t cal_pulse_centi_us(const JointCal *c, int32_t theta);
// Timer ticks (0.5 us) for joint angle theta, clamped to the absolute pulse range.
uint16_t cal_ticks(const JointCal *c, int32_t theta);
// Timer ticks for a pulse in us, clamped to the absolute pulse range.
uint16_t cal_ticks_us(uint16_t us);
// Joint angle (0.01 deg) from a filtered ADC value scaled by 16 (0..16368).
int32_t cal_feedback_angle(const JointCal *c, int32_t adc_x16);

// Rounded a / b for b > 0, halves away from zero.
int32_t div_round(int32_t a, int32_t b);

#endif
