// Feedback: the joints' potentiometers on A0..A2, read by the ADC without waiting (one
// conversion started per millisecond, round robin) and averaged (1/8 per sample). AVR only.
#ifndef ARM3R_FEEDBACK_H
#define ARM3R_FEEDBACK_H

#include <stdint.h>

void feedback_init();  // blocks about 3 ms, filling the filters with first readings
// Call every loop with the time in ms.
void feedback_poll(uint32_t now_ms);
// Filtered ADC value of joint j, scaled by 16 (0..16368).
int32_t feedback_adc_x16(uint8_t j);

#endif
