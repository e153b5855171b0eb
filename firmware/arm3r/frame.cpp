#include "frame.h"
#include "crc16.h"
#include "error.h"

static int8_t hex_value(char c) {
  if (c >= '0' && c <= '9') return (int8_t)(c - '0');
  if (c >= 'A' && c <= 'F') return (int8_t)(c - 'A' + 10);
  return -1;  // lower case is not allowed: the CRC is written upper case
}

uint8_t frame_parse(const char *line, uint8_t len, Frame *out) {
  out->numbered = false;
  out->n = 0;
  out->checked = false;
  out->body = line;
  out->body_len = len;

  bool numbered = len >= 2 && (line[0] == 'N' || line[0] == 'n') && line[1] >= '0' && line[1] <= '9';

  uint8_t star = len;
  for (uint8_t i = 0; i < len; i++) {
    if (line[i] == '*') {
      star = i;
      break;
    }
  }
  if (star < len) {
    if (len - star != 5) return ERR_NO_CHECKSUM;  // exactly four hex digits, nothing after
    uint16_t want = 0;
    for (uint8_t i = star + 1; i < len; i++) {
      int8_t h = hex_value(line[i]);
      if (h < 0) return ERR_NO_CHECKSUM;
      want = (uint16_t)((want << 4) | (uint8_t)h);
    }
    if (crc16(line, star) != want) return ERR_CHECKSUM;
    out->checked = true;
    len = star;
  } else if (numbered) {
    return ERR_NO_CHECKSUM;
  }

  uint8_t i = 0;
  if (numbered) {
    uint32_t n = 0;
    uint8_t digits = 0;
    i = 1;
    while (i < len && line[i] >= '0' && line[i] <= '9') {
      if (++digits > 9) return ERR_NUMBER;
      n = n * 10 + (uint32_t)(line[i] - '0');
      i++;
    }
    if (i >= len || line[i] != ' ') return ERR_NUMBER;
    while (i < len && line[i] == ' ') i++;
    out->numbered = true;
    out->n = n;
  }
  out->body = line + i;
  out->body_len = (uint8_t)(len - i);
  return ERR_NONE;
}
