#ifdef __AVR__
#include "storage.h"

#include <avr/eeprom.h>
#include <string.h>

static bool write_verify(uint16_t addr, const uint8_t *data, uint8_t len) {
  // eeprom_update_block writes only the bytes that changed (3.4 ms each), sparing the cells.
  eeprom_update_block(data, (void *)addr, len);
  for (uint8_t i = 0; i < len; i++)
    if (eeprom_read_byte((const uint8_t *)(addr + i)) != data[i]) return false;
  return true;
}

bool storage_load_settings(Settings *s) {
  uint8_t rec[SETTINGS_RECORD];
  eeprom_read_block(rec, (const void *)STORAGE_SETTINGS_ADDR, sizeof rec);
  return settings_unpack(rec, s);
}

bool storage_save_settings(const Settings &s) {
  uint8_t rec[SETTINGS_RECORD];
  settings_pack(&s, rec);
  return write_verify(STORAGE_SETTINGS_ADDR, rec, sizeof rec);
}

bool storage_load_pose(int16_t pose[ARM3R_JOINTS]) {
  uint8_t rec[POSE_RECORD];
  eeprom_read_block(rec, (const void *)STORAGE_POSE_ADDR, sizeof rec);
  return pose_unpack(rec, pose);
}

bool storage_save_pose(const int16_t pose[ARM3R_JOINTS]) {
  uint8_t rec[POSE_RECORD];
  pose_pack(pose, rec);
  return write_verify(STORAGE_POSE_ADDR, rec, sizeof rec);
}
#endif
