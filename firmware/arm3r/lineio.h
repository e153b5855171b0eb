// Receive-side byte handling, pure so it can be tested: picking out real-time bytes (done in the
// UART receive interrupt) and assembling lines (done in the main loop).
#ifndef ARM3R_LINEIO_H
#define ARM3R_LINEIO_H

#include "config.h"
#include "platform.h"

// RT_CANCEL is ASCII CAN (0x18, Ctrl-X): a control byte, so nobody types it in a line and it is
// not one of the in-ring marks below; no single bit flip turns it into another real-time byte or
// any of them into it (docs/protocol.md section 4).
enum Realtime : uint8_t {
  RT_NONE = 0,
  RT_STATUS = '?',
  RT_HOLD = '!',
  RT_RESUME = '~',
  RT_STOP = '^',
  RT_CANCEL = 0x18,
};

// Bytes the UART interrupt puts in the ring in place of what it could not receive.
#define RX_MARK_OVERFLOW 0x01  // bytes were lost before this point in the line
#define RX_MARK_FRAMING 0x02   // a byte arrived with a framing error

// Real-time bytes count only at the start of a line (after power-up, a line end or another
// real-time byte); inside a line they are ordinary characters.
struct RxFilter {
  bool at_line_start;
  void init() { at_line_start = true; }
  // RT_NONE: store the byte in the ring. Otherwise the real-time command (do not store it).
  uint8_t feed(uint8_t b) {
    if (at_line_start && (b == RT_STATUS || b == RT_HOLD || b == RT_RESUME || b == RT_STOP || b == RT_CANCEL)) return b;
    at_line_start = (b == '\n' || b == '\r');
    return RT_NONE;
  }
};

struct LineAssembler {
  char buf[ARM3R_LINE_MAX + 1];
  uint8_t len;
  uint8_t err;  // ERR_NONE or a transmission error found while receiving (4, 5, 6)

  void init() {
    len = 0;
    err = 0;
  }
  // Feed one byte; true when a non-empty line (or a damaged one) is complete in buf/len/err.
  // After using it, call init().
  bool feed(uint8_t b);
};

#endif
