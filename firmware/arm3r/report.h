// Report: every line the firmware sends, in one place (docs/protocol.md section 3). Each line is
// written through a Writer, which appends "*<crc16>\n".
#ifndef ARM3R_REPORT_H
#define ARM3R_REPORT_H

#include "error.h"
#include "motion.h"
#include "platform.h"
#include "settings.h"

class Writer {
 public:
  explicit Writer(void (*sink)(uint8_t)) : sink_(sink), crc_(0xFFFF) {}
  void ch(char c);
  void str_P(const char *pgm);  // a PROGMEM string
  void num(int32_t v);
  void end();  // "*XXXX\n", and start a new line

 private:
  void (*sink_)(uint8_t);
  uint16_t crc_;
};

enum Msg : uint8_t {
  MSG_SETTINGS_LOADED,
  MSG_SETTINGS_DEFAULTS,
  MSG_SETTINGS_SAVED,
  MSG_DEFAULTS_RESTORED,
  MSG_STOPPED,
  MSG_CLEARED,
  MSG_SERVOS_ON,
  MSG_SERVOS_OFF,
  MSG_HOLD,
  MSG_RESUME,
  MSG_CANCELLED,
};

struct StatusData {
  uint8_t state;  // MotionState
  const int32_t *commanded;
  const int32_t *measured;
  bool pen;
  uint8_t queue_free;
  uint8_t rx_free;
  uint32_t next_line;
  bool enabled;
  uint8_t alarm;
};

void report_banner(Writer &w);
void report_info(Writer &w);  // [INFO:<banner>]
void report_loop(Writer &w, uint16_t avg_us, uint16_t max_us, uint16_t load_permille);
void report_help(Writer &w);
void report_ok(Writer &w, bool numbered, uint32_t n, uint8_t queue_free, uint8_t rx_free);
// numbered: whether to write N<n>.
void report_error(Writer &w, const Error &e, bool numbered, uint32_t n);
void report_status(Writer &w, const StatusData &s);
void report_alarm(Writer &w, uint8_t code);
void report_msg(Writer &w, uint8_t msg);
void report_period(Writer &w, uint16_t ms);
void report_calibration(Writer &w, const Settings &s);
void report_limits(Writer &w, const Settings &s);

// The short state name ("Idle", "Run", ...), PROGMEM.
const char *state_name(uint8_t state);

#endif
