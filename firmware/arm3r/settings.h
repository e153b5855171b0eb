// Settings: per-servo calibration, joint limits, pen, stream period. Defaults (MG995, the paper's
// arm), validation with the allowed ranges, and the EEPROM record format (version, length, CRC).
// Pure: storage.cpp moves the bytes to and from the EEPROM.
#ifndef ARM3R_SETTINGS_H
#define ARM3R_SETTINGS_H

#include "config.h"
#include "error.h"
#include "platform.h"

#define CAL_TABLE 7  // correction points at servo angles -90, -60, ..., 90 degrees
#define CAL_TABLE_STEP 3000

struct JointCal {
  int16_t offset;   // joint angle (0.01 deg) at which the servo is at its centre
  int8_t dir;       // +1 or -1: servo angle u = dir * (theta - offset)
  uint16_t uspd;    // 0.01 us per degree of servo angle
  uint16_t center;  // pulse at u = 0, us
  int16_t corr[CAL_TABLE];  // us, added at u = -90, -60, ..., 90 deg, linear between
  uint16_t fb_lo, fb_hi;    // ADC counts at u = -90 and u = +90
  int16_t min, max;         // joint limits, 0.01 deg
  uint16_t vmax;            // slew limit, 0.01 deg/s
};

struct PenCal {
  uint16_t up, down;  // pulses, us
  uint16_t settle;    // ms a pen move takes
};

struct Settings {
  JointCal joint[ARM3R_JOINTS];
  PenCal pen;
  uint16_t period;  // default setpoint duration, ms
};

void settings_defaults(Settings *s);
// The start pose used when the feedback is not trusted.
void settings_default_pose(int16_t pose[ARM3R_JOINTS]);

// Validation: ERR_NONE, or ERR_RANGE with the field and the allowed range.
Error validate_joint_cal(int32_t offset, int32_t dir, int32_t uspd, int32_t center);
Error validate_pen_cal(int32_t up, int32_t down, int32_t settle);
Error validate_corr(const int32_t c[CAL_TABLE]);
Error validate_feedback(int32_t lo, int32_t hi);
Error validate_limits(int32_t min, int32_t max, int32_t vmax);
Error validate_period(int32_t ms);
Error validate_settings(const Settings *s);

// EEPROM records. Settings: 'A' '3' version length payload crc16. Pose: 'P' version 3 x int16 crc.
#define SETTINGS_VERSION 1
#define SETTINGS_PAYLOAD (ARM3R_JOINTS * 31 + 6 + 2)
#define SETTINGS_RECORD (4 + SETTINGS_PAYLOAD + 2)
#define POSE_RECORD (2 + 2 * ARM3R_JOINTS + 2)

void settings_pack(const Settings *s, uint8_t out[SETTINGS_RECORD]);
// True when the record has the right magic, version, length and CRC and valid values.
bool settings_unpack(const uint8_t in[SETTINGS_RECORD], Settings *s);
void pose_pack(const int16_t pose[ARM3R_JOINTS], uint8_t out[POSE_RECORD]);
bool pose_unpack(const uint8_t in[POSE_RECORD], int16_t pose[ARM3R_JOINTS]);

#endif
