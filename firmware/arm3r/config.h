// Arm3R firmware: every compile-time option, documented where it is defined.
#ifndef ARM3R_CONFIG_H
#define ARM3R_CONFIG_H

#define ARM3R_NAME "Arm3R"
#define ARM3R_VERSION "0.1.0"
#define ARM3R_PROTOCOL 1

#define ARM3R_JOINTS 3          // joints driven (the pen servo is extra)
#define ARM3R_QUEUE 32          // setpoint queue slots
#define ARM3R_RX_SIZE 128       // UART receive ring, bytes (the host counts against this)
#define ARM3R_TX_SIZE 256       // UART transmit ring, bytes
#define ARM3R_LINE_MAX 80       // longest accepted line, without its line end
#define ARM3R_FRAME_MS 20       // servo frame: 50 Hz, one interpolation step per frame
#define ARM3R_WATCHDOG_MS 1000  // host silence during a stream that latches ALARM:1
#define ARM3R_BAUD 115200

#define ARM3R_MOVE_SPEED 6000   // default M speed, 0.01 deg/s
#define ARM3R_MIN_SPEED 1000    // slowest M speed, 0.01 deg/s
#define ARM3R_MAX_MS 60000      // longest setpoint duration, ms
#define ARM3R_START_MARGIN 1000 // feedback within limits +- this (0.01 deg) is trusted at boot

#define ARM3R_PULSE_MIN_US 500  // absolute pulse clamp, whatever the calibration says
#define ARM3R_PULSE_MAX_US 2500

#define ARM3R_LCD_ADDR 0x27     // PCF8574 backpack I2C address (0x3F on some boards)
#define ARM3R_LCD_STEP_US 1000  // at most one LCD transaction per this many microseconds

#endif
