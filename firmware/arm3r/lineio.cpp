#include "lineio.h"
#include "error.h"

bool LineAssembler::feed(uint8_t b) {
  if (b == '\n' || b == '\r') {
    if (len == 0 && err == ERR_NONE) return false;  // empty line: ignored, no reply
    buf[len] = 0;
    return true;
  }
  if (b == RX_MARK_OVERFLOW) {
    err = ERR_OVERFLOW;  // the most important: lost bytes
    return false;
  }
  if (b < 0x20 || b > 0x7E) {
    if (err == ERR_NONE) err = ERR_BAD_CHAR;
    return false;
  }
  if (len >= ARM3R_LINE_MAX) {
    if (err == ERR_NONE) err = ERR_TOO_LONG;
    return false;
  }
  buf[len++] = (char)b;
  return false;
}
