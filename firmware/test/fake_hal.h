// A test double for the board: what the protocol layer sees of the hardware.
#ifndef ARM3R_FAKE_HAL_H
#define ARM3R_FAKE_HAL_H

#include "protocol.h"

struct FakeHal : Hal {
  uint8_t rx = ARM3R_RX_SIZE;
  int32_t meas[ARM3R_JOINTS] = {9000, -9000, 9000};
  bool enabled = true;
  bool save_ok = true;
  int settings_saves = 0, pose_saves = 0;
  Settings saved{};
  int16_t saved_pose[ARM3R_JOINTS] = {0, 0, 0};
  uint8_t last = 0;
  // The servo outputs as the board has them: `written` is what the firmware wrote to the
  // double-buffered compare registers, `pins` what the servos get (loaded at each pulse's start:
  // bottom()). servos_settle() waits for that start.
  int32_t written[ARM3R_JOINTS] = {0, 0, 0};
  int32_t pins[ARM3R_JOINTS] = {0, 0, 0};
  int settles = 0;
  void write(const int32_t *cmd) {
    for (int j = 0; j < ARM3R_JOINTS; j++) written[j] = cmd[j];
  }
  void bottom() {
    for (int j = 0; j < ARM3R_JOINTS; j++) pins[j] = written[j];
  }

  uint8_t rx_free() override { return rx; }
  void measured(int32_t out[ARM3R_JOINTS]) override {
    for (int j = 0; j < ARM3R_JOINTS; j++) out[j] = meas[j];
  }
  void servos_enable(bool on) override { enabled = on; }
  bool servos_enabled() override { return enabled; }
  void servos_settle() override {
    settles++;
    bottom();
  }
  bool save_settings(const Settings &s) override {
    settings_saves++;
    saved = s;
    return save_ok;
  }
  bool save_pose(const int16_t pose[ARM3R_JOINTS]) override {
    pose_saves++;
    for (int j = 0; j < ARM3R_JOINTS; j++) saved_pose[j] = pose[j];
    return save_ok;
  }
  void loop_stats(uint16_t *avg_us, uint16_t *max_us, uint16_t *load_permille) override {
    *avg_us = 0;
    *max_us = 0;
    *load_permille = 0;
  }
  void last_error(uint8_t code) override { last = code; }
};

#endif
