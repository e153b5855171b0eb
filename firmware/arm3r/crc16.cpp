#include "crc16.h"

#ifdef __AVR__
#include <util/crc16.h>
#endif

uint16_t crc16_update(uint16_t crc, uint8_t byte) {
#ifdef __AVR__
  // avr-libc's hand-written XMODEM update: the same polynomial and bit order (CCITT-FALSE is
  // XMODEM's update with initial value 0xFFFF), a few dozen cycles instead of a loop.
  return _crc_xmodem_update(crc, byte);
#endif
  crc ^= (uint16_t)byte << 8;
  for (uint8_t i = 0; i < 8; i++) crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
  return crc;
}

uint16_t crc16(const void *data, size_t len) {
  const uint8_t *p = (const uint8_t *)data;
  uint16_t crc = CRC16_INIT;
  while (len--) crc = crc16_update(crc, *p++);
  return crc;
}
