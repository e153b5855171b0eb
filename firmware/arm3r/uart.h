// Serial: our own USART0 driver (instead of the core's HardwareSerial, whose receive buffer is 64
// bytes and which cannot pick out real-time bytes in its interrupt). AVR only.
#ifndef ARM3R_UART_H
#define ARM3R_UART_H

#include <stdint.h>

void uart_init();
// Next received byte, or -1 when the ring is empty. *before_cancel: the byte arrived before the
// last cancel byte (a line ending in such a byte was sent before the cancel). *lost: the byte is
// a line end and bytes of its line were lost (ring full or hardware overrun).
int16_t uart_read(bool *before_cancel, bool *lost);
uint8_t uart_rx_free();
// Queue a byte for sending; waits while the transmit ring is full.
void uart_write(uint8_t b);
// Next real-time byte picked out by the interrupt (RT_NONE if none): a stop first, then a cancel,
// then the others in the order they arrived. A stop or a cancel is a flag and is never lost.
uint8_t uart_take_realtime();
// Whether any byte (line or real-time) arrived since the last call.
bool uart_take_activity();

#endif
