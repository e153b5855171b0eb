// Arm3R firmware for the Arduino Mega 2560: three joint servos and a pen servo on hardware PWM,
// potentiometer feedback, a 16x2 I2C LCD, and the line protocol of docs/protocol.md at 115200 baud.
// Open this folder in the Arduino IDE (board: Arduino Mega or Mega 2560) or build it with
// `make -C firmware`. Wiring: see firmware/README.md.
#include <Wire.h>

#include "app.h"

void setup() { app_setup(); }

void loop() { app_loop(); }
