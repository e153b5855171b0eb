// Error and alarm codes of the protocol (docs/protocol.md section 3). Texts live in report.cpp.
#ifndef ARM3R_ERROR_H
#define ARM3R_ERROR_H

#include "platform.h"

enum ErrorCode : uint8_t {
  ERR_NONE = 0,
  // Transmission errors, 1..9: the line was not executed; resend from the expected number.
  ERR_CHECKSUM = 1,
  ERR_NO_CHECKSUM = 2,
  ERR_SEQUENCE = 3,
  ERR_TOO_LONG = 4,
  ERR_OVERFLOW = 5,
  ERR_BAD_CHAR = 6,
  ERR_NUMBER_REQUIRED = 7,  // an unnumbered line after N0 (a fragment of a damaged line)
  // Command errors, 20 and up: the line arrived intact and is consumed.
  ERR_UNKNOWN = 20,
  ERR_NUMBER = 21,
  ERR_FIELDS = 22,
  ERR_RANGE = 23,
  ERR_LIMIT = 24,
  ERR_STOPPED = 25,
  ERR_ALARM = 26,
  ERR_BUSY = 27,
  ERR_SERVOS_OFF = 28,
  ERR_EEPROM = 29,
  ERR_CANCELLED = 30,  // a motion line received before a cancel byte: not queued
};

inline bool error_is_transmission(uint8_t code) { return code >= 1 && code <= 9; }

enum AlarmCode : uint8_t {
  ALARM_NONE = 0,
  ALARM_HOST_SILENT = 1,
};

// Names of fields in range errors ("<field> <value> outside <lo>..<hi>").
enum Field : uint8_t {
  F_NONE, F_PEN, F_MS, F_SPEED, F_PERIOD, F_JOINT, F_ON, F_OFFSET, F_DIR, F_USPD, F_CENTER,
  F_UP, F_DOWN, F_SETTLE, F_CORR, F_LO, F_HI, F_MIN, F_MAX, F_VMAX, F_LOHI,
};

// One error with what it needs for its text. For ERR_SEQUENCE: v = received, lo = expected.
// For ERR_RANGE: field, v, lo, hi. For ERR_LIMIT: field = joint (1..3), v, lo, hi.
// For ERR_ALARM: v = alarm code.
struct Error {
  uint8_t code;
  uint8_t field;
  int32_t v, lo, hi;
};

inline Error make_error(uint8_t code, uint8_t field = F_NONE, int32_t v = 0, int32_t lo = 0, int32_t hi = 0) {
  Error e;
  e.code = code;
  e.field = field;
  e.v = v;
  e.lo = lo;
  e.hi = hi;
  return e;
}

#endif
