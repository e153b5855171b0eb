// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final XOR): the checksum of
// every protocol line, both directions, and of the EEPROM records. crc16("123456789") = 0x29B1.
#ifndef ARM3R_CRC16_H
#define ARM3R_CRC16_H

#include "platform.h"

#define CRC16_INIT 0xFFFFu

uint16_t crc16_update(uint16_t crc, uint8_t byte);
uint16_t crc16(const void *data, size_t len);

#endif
