// Storage: the settings and start-pose records in the EEPROM (formats in settings.h). AVR only.
#ifndef ARM3R_STORAGE_H
#define ARM3R_STORAGE_H

#include "settings.h"

#define STORAGE_SETTINGS_ADDR 0
#define STORAGE_POSE_ADDR 256

bool storage_load_settings(Settings *s);  // false: invalid or missing (s untouched)
bool storage_save_settings(const Settings &s);  // false: did not read back equal
bool storage_load_pose(int16_t pose[ARM3R_JOINTS]);
bool storage_save_pose(const int16_t pose[ARM3R_JOINTS]);

#endif
