// Servo output: hardware PWM on Timer1 and Timer3, mode 14 (fast PWM, TOP = ICR = 39999),
// prescaler 8: 0.5 us per count, one 20 ms frame, no interrupt jitter. AVR only.
//   joint 1: D11 (OC1A, PB5)   joint 2: D12 (OC1B, PB6)
//   joint 3: D5  (OC3A, PE3)   pen:     D2  (OC3B, PE4)
// Timer1's overflow interrupt counts frames: the motion clock.
#ifndef ARM3R_SERVO_H
#define ARM3R_SERVO_H

#include <stdint.h>

#define SERVO_PEN 3

void servo_init();  // timers running, outputs off (pins low)
// Pulse of channel 0..3 in timer ticks (0.5 us); takes effect at the next frame.
void servo_set_ticks(uint8_t channel, uint16_t ticks);
// Connect / disconnect the compare outputs to the pins: at once if every pin is low now, else at
// the next servo_poll() that finds them so (within the same 20 ms period; servo_timing.h).
void servo_enable(bool on);
void servo_poll();  // every pass of the main loop: a pending switch
bool servo_enabled();
// Servo frames to compute now: one per 20 ms, due in the last 3 ms before the period ends (the
// compare registers written then drive the next pulse), more if the loop was late.
uint8_t servo_take_frames();
// Returns once the pulse of the last frame handed out by servo_take_frames has begun (its compare
// values loaded at BOTTOM), at once if it has: at most the 3 ms a frame is computed ahead.
void servo_settle();

#endif
