#include "lineio.h"
#include "error.h"

void RxRing::put(uint8_t b, bool lost) {
  uint8_t bit = (uint8_t)(1u << (head & 7));
  if (lost) lost_end[head >> 3] |= bit;
  else lost_end[head >> 3] &= (uint8_t)~bit;
  buf[head] = b;
  head = (uint8_t)((head + 1) % ARM3R_RX_SIZE);
  count++;
}

void RxRing::receive(uint8_t b, bool overrun) {
  if (overrun) losing = true;
  uint8_t free = free_bytes();
  if (b != '\n' && b != '\r') {
    // The last slot is kept for a line end, so a line that lost bytes always ends, flagged;
    // once a byte of a line is dropped, the rest of it is too (the line is refused anyway).
    if (free > 1 && !losing) put(b, false);
    else losing = true;
    return;
  }
  if (free == 0) {
    losing = true;  // no room for the line end: the next one carries the flag
    return;
  }
  put(b, losing);
  losing = false;
}

int16_t RxRing::take(bool *lost) {
  *lost = false;
  if (count == 0) return -1;
  uint8_t b = buf[tail];
  *lost = (lost_end[tail >> 3] >> (tail & 7)) & 1;
  tail = (uint8_t)((tail + 1) % ARM3R_RX_SIZE);
  count--;
  return b;
}

bool LineAssembler::feed(uint8_t b, bool lost) {
  if (b == '\n' || b == '\r') {
    if (lost) err = ERR_OVERFLOW;  // the most important: lost bytes
    if (len == 0 && err == ERR_NONE) return false;  // empty line: ignored, no reply
    buf[len] = 0;
    return true;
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
