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

// What the UART interrupt stores for a byte that arrived with a framing error: its value is
// garbage, and 0x02, like any byte outside 0x20..0x7E, makes the line a bad character (error 6).
// (Lost bytes are not marked in the byte stream: RxRing flags them out of band.)
#define RX_FRAMING_BYTE 0x02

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

// The receive ring between the UART interrupt (receive) and the main loop (take). Bytes dropped
// because the ring was full, or lost by the hardware (overrun), are flagged out of band: the line
// end of a line that lost bytes carries a flag, one bit per slot beside the ring, so every byte
// value keeps its own meaning (a 0x01 in a line is a bad character, error 6, not an overflow).
// Concurrency: receive() runs in the interrupt; take() and free_bytes() run with interrupts off
// (ATOMIC_BLOCK, a compiler memory barrier too), so the members need not be volatile.
struct RxRing {
  uint8_t buf[ARM3R_RX_SIZE];
  uint8_t lost_end[(ARM3R_RX_SIZE + 7) / 8];  // bit i: the line end in slot i ends a line that lost bytes
  uint8_t head, tail, count;
  bool losing;  // bytes of the line being received were dropped

  void init() {
    head = tail = count = 0;
    losing = false;
  }
  // One received byte that is not a real-time command. overrun: the hardware lost bytes before it.
  void receive(uint8_t b, bool overrun);
  // The next byte, or -1 when empty. *lost: it is a line end and its line lost bytes.
  int16_t take(bool *lost);
  uint8_t free_bytes() const { return (uint8_t)(ARM3R_RX_SIZE - count); }

 private:
  void put(uint8_t b, bool lost);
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
  // lost: with a line end, bytes of this line were lost on the way (error 5, RxRing::take).
  // After using it, call init().
  bool feed(uint8_t b, bool lost = false);
};

#endif
