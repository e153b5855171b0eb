// The firmware's composition root: wires serial, protocol, motion, servo output, feedback,
// display and settings together. AVR only; arm3r.ino calls these.
#ifndef ARM3R_APP_H
#define ARM3R_APP_H

void app_setup();
void app_loop();

#endif
