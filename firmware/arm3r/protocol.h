// Protocol: executes received lines and real-time bytes against the motion and the settings and
// writes exactly one reply per line (docs/protocol.md). Pure: the hardware is reached through Hal.
#ifndef ARM3R_PROTOCOL_H
#define ARM3R_PROTOCOL_H

#include "command.h"
#include "frame.h"
#include "motion.h"
#include "report.h"
#include "settings.h"

// What the protocol needs from the board (or from a test double).
class Hal {
 public:
  virtual uint8_t rx_free() = 0;
  // Measured joint angles (0.01 deg) from the potentiometers.
  virtual void measured(int32_t out[ARM3R_JOINTS]) = 0;
  virtual void servos_enable(bool on) = 0;
  virtual bool servos_enabled() = 0;
  // Returns once every command written to the servo outputs is on the pins. The board computes
  // each servo frame in the 3 ms before the pulse it is for and writes it to double-buffered
  // compare registers, which load when that pulse begins; until then the pins still give the
  // previous frame's pulse. So this waits (at most those 3 ms) for a written frame's pulse to
  // begin. A fault that freezes the arm calls it first: what the servos get when it is
  // reported is what they keep.
  virtual void servos_settle() = 0;
  // Store to EEPROM; false when it did not read back equal.
  virtual bool save_settings(const Settings &s) = 0;
  virtual bool save_pose(const int16_t pose[ARM3R_JOINTS]) = 0;
  // Main-loop time: average and longest loop (us), and the share of time spent working (0.1 %),
  // since the last call.
  virtual void loop_stats(uint16_t *avg_us, uint16_t *max_us, uint16_t *load_permille) = 0;
  virtual void last_error(uint8_t code) = 0;  // for the LCD
};

enum LineResult : uint8_t { LINE_DONE, LINE_WAIT };

class Protocol {
 public:
  Protocol(Motion &m, Settings &s, Hal &hal, Writer &w) : m_(m), s_(s), hal_(hal), w_(w) {}
  void init();

  // One received line (len bytes, no line end) with the receive error found while assembling it.
  // LINE_WAIT: a motion command found the queue full; nothing was done, call again later with
  // the same line. before_cancel: the line was received before a cancel byte that has since
  // been acted on (it waited in the receive buffer or for a queue slot): a motion command in it
  // is refused with error:30 instead of being queued, so a cancel stops everything sent before it.
  LineResult line(const char *buf, uint8_t len, uint8_t rx_err, bool before_cancel = false);

  void realtime(uint8_t rt);

  // Call every loop with the time and whether any byte arrived since the last call: the host
  // watchdog (ALARM:1).
  void tick(uint32_t now_ms, bool rx_seen);

  uint32_t next_line() const { return expected_; }
  void status(StatusData *out);

 private:
  void reply_error(const Error &e, bool numbered, uint32_t n);
  uint8_t exec(const Command &c, Error *e, bool before_cancel);  // 0 ok, 1 error, 2 wait
  uint8_t exec_motion(const Command &c, Error *e, bool before_cancel);
  uint8_t exec_setting(const Command &c, Error *e);
  Error check_angles(const int32_t *a);

  Motion &m_;
  Settings &s_;
  Hal &hal_;
  Writer &w_;
  uint32_t expected_;
  bool numbering_;  // a numbered line has been seen since boot
  bool synced_;     // N0 accepted since boot: every line must be numbered
  uint32_t last_rx_ms_;
};

#endif
